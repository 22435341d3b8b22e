handeye_add_test(NAME evaluation/crb SOURCES crb_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/crossval SOURCES crossval_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/compare SOURCES compare_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/image_vs_pose SOURCES image_vs_pose_test.cpp image_vs_pose_jia2024_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/image_observations SOURCES image_observations_test.cpp
                 DEPS handeye::evaluation handeye::sim)
handeye_add_test(NAME evaluation/reprojection_real SOURCES reprojection_real_test.cpp
                 DEPS handeye::evaluation handeye::solvers)
handeye_add_test(NAME evaluation/target_image_vs_pose SOURCES target_image_vs_pose_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
