handeye_add_test(NAME cli/commands SOURCES commands_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/bad_input SOURCES bad_input_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/real_datasets SOURCES real_datasets_test.cpp cli_helpers.cpp DEPS handeye::cli)
