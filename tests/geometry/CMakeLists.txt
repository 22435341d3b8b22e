handeye_add_test(NAME geometry/pose SOURCES pose_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/convert SOURCES convert_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/euler SOURCES euler_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/pose_reading SOURCES pose_reading_test.cpp DEPS handeye::geometry)
