handeye_add_test(NAME detection/target_pose SOURCES target_pose_test.cpp DEPS handeye::detection)
handeye_add_test(NAME detection/synthetic SOURCES synthetic_test.cpp DEPS handeye::detection)
handeye_add_test(NAME detection/bad_input SOURCES bad_input_test.cpp DEPS handeye::detection)
handeye_add_test(NAME detection/real_data SOURCES real_data_test.cpp DEPS handeye::detection)
# Separate executable: calibrates intrinsics from 27 images of 1928x1208 px (the slow one).
handeye_add_test(NAME detection/rwhe_intrinsics SOURCES rwhe_intrinsics_test.cpp
                 DEPS handeye::detection)
handeye_add_test(NAME detection/harris_depth SOURCES harris_depth_test.cpp DEPS handeye::detection handeye::sim)
handeye_add_test(NAME detection/target_views SOURCES target_views_test.cpp DEPS handeye::detection handeye::sim)
handeye_add_test(NAME detection/charuco SOURCES charuco_test.cpp DEPS handeye::detection handeye::sim)
