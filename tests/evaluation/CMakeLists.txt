handeye_add_test(NAME evaluation/crb TIER fast SOURCES crb_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim
                 STATISTICAL FixedPointCrb.WeightedFitReachesTheBoundWithoutOutliers)
handeye_add_test(NAME evaluation/crossval TIER fast SOURCES crossval_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/compare TIER fast SOURCES compare_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/image_vs_pose TIER statistical SOURCES image_vs_pose_test.cpp image_vs_pose_jia2024_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/image_observations TIER fast SOURCES image_observations_test.cpp
                 DEPS handeye::evaluation handeye::sim)
handeye_add_test(NAME evaluation/reprojection_real TIER real-data SOURCES reprojection_real_test.cpp
                 DEPS handeye::evaluation handeye::solvers)
handeye_add_test(NAME evaluation/convention_check TIER fast SOURCES convention_check_test.cpp
                 DEPS handeye::evaluation handeye::sim
                 STATISTICAL ConventionCheckStatistical.MonteCarloRates)
handeye_add_test(NAME evaluation/target_image_vs_pose TIER statistical SOURCES target_image_vs_pose_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/target_geometry TIER fast SOURCES target_geometry_test.cpp
                 DEPS handeye::evaluation
                 STATISTICAL TargetGeometry.NoisyConsistentRecordingsAgreeAtTheRateTheThresholdAllows
                             TargetGeometry.StructuredLightDisagreementIsReportedEveryTime)
handeye_add_test(NAME evaluation/planner_monte_carlo TIER statistical SOURCES planner_monte_carlo_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/planner TIER fast SOURCES planner_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
