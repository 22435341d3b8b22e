handeye_add_test(NAME cli/commands TIER fast SOURCES commands_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/bad_input TIER fast SOURCES bad_input_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/real_datasets TIER real-data SOURCES real_datasets_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/fixed_point TIER fast SOURCES fixed_point_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/fixed_point_bad_input TIER fast SOURCES fixed_point_bad_input_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/jin3d TIER real-data SOURCES jin3d_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/compare TIER fast SOURCES compare_test.cpp cli_helpers.cpp DEPS handeye::cli
                 REAL_DATA CompareRealDatasets.*)
handeye_add_test(NAME cli/grid TIER fast SOURCES grid_test.cpp cli_helpers.cpp DEPS handeye::cli
                 REAL_DATA GridCli.RwheKuka1GridAgainstPark)
handeye_add_test(NAME cli/detect TIER fast SOURCES detect_test.cpp cli_helpers.cpp DEPS handeye::cli
                 REAL_DATA DetectRealDatasets.*)
handeye_add_test(NAME cli/reprojection TIER fast SOURCES reprojection_cli_test.cpp cli_helpers.cpp DEPS handeye::cli
                 REAL_DATA ReprojectionCli.PandaResultCarriesItsUncertainty
                           ReprojectionCli.RobotNoiseFlagsChangeTheResultAsTheLibraryOptionsDo)
handeye_add_test(NAME cli/reliability TIER fast SOURCES reliability_test.cpp cli_helpers.cpp DEPS handeye::cli)
target_compile_definitions(test_cli_reliability PRIVATE HANDEYE_CLI_BINARY="$<TARGET_FILE:handeye>")
add_dependencies(test_cli_reliability handeye)
handeye_add_test(NAME cli/output_safety TIER fast SOURCES output_safety_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/output_hostile TIER fast SOURCES output_hostile_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/bad_files TIER fast SOURCES bad_files_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/convention_check_real TIER real-data SOURCES convention_check_real_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/export TIER fast SOURCES export_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/robot_world_real TIER real-data SOURCES robot_world_real_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/targets TIER fast SOURCES targets_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/plan TIER fast SOURCES plan_test.cpp cli_helpers.cpp DEPS handeye::cli)
handeye_add_test(NAME cli/plan_real TIER real-data SOURCES plan_real_test.cpp cli_helpers.cpp DEPS handeye::cli)
