handeye_add_test(NAME geometry/pose TIER fast SOURCES pose_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/convert TIER fast SOURCES convert_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/euler TIER fast SOURCES euler_test.cpp DEPS handeye::geometry)
handeye_add_test(NAME geometry/pose_reading TIER fast SOURCES pose_reading_test.cpp DEPS handeye::geometry)
