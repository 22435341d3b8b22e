handeye_add_test(NAME geometry/pose SOURCES pose_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/convert SOURCES convert_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/target_spec SOURCES target_spec_test.cpp DEPS handeye::geometry)
