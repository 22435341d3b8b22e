handeye_add_test(NAME solvers/baselines TIER fast SOURCES baselines_test.cpp
                 DEPS handeye::solvers handeye::sim
                 STATISTICAL Baselines/EveryBaseline.ErrorUnderNoiseIsBoundedByTheInjectedSigma/*
                             Baselines/EveryBaseline.ErrorScalesWithNoise/*)
handeye_add_test(NAME solvers/validate TIER fast SOURCES validate_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/fixed_point_noise_free TIER fast SOURCES fixed_point_noise_free_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/fixed_point_errata TIER fast SOURCES fixed_point_errata_test.cpp
                 DEPS handeye::solvers handeye::sim
                 STATISTICAL ClosedLoop.ErrorScalesWithNoise)
handeye_add_test(NAME solvers/fixed_point_monte_carlo TIER fast SOURCES fixed_point_monte_carlo_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::evaluation
                 STATISTICAL FixedPointMonteCarlo.ClosedLoopReachesTheBoundAndCatchesTheOutliers
                             FixedPointMonteCarlo.EveryCornerAtOnceReachesItsBound
                             FixedPointMonteCarlo.OneBadCornerOfEightyEightIsRemovedAlone)
handeye_add_test(NAME solvers/tcp TIER fast SOURCES tcp_test.cpp DEPS handeye::solvers handeye::sim
                 STATISTICAL Tcp.ResidualIsOfTheOrderOfTheTouchError)
handeye_add_test(NAME solvers/grid TIER fast SOURCES grid_test.cpp DEPS handeye::solvers handeye::sim
                 STATISTICAL GridNoisy.*)
handeye_add_test(NAME solvers/reprojection TIER fast SOURCES reprojection_test.cpp
                 DEPS handeye::solvers handeye::sim
                 STATISTICAL Reprojection.RobotPoseNoiseIsEstimatedAndCoveredByTheReportedSigma
                             */RobotNoiseModels.EstimateTheRobotNoiseAndCoverTheError/*)
handeye_add_test(NAME solvers/linear_tsai_park TIER fast SOURCES linear_tsai_park_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/reprojection_monte_carlo TIER fast SOURCES reprojection_monte_carlo_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::evaluation
                 STATISTICAL ReprojectionMonteCarlo.ReachesTheFullBoardBoundAndReportsItsSpread)
handeye_add_test(NAME solvers/guard TIER fast SOURCES guard_test.cpp DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/properties TIER fast SOURCES properties_test.cpp DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/opencv_park_pnp TIER fast SOURCES opencv_park_pnp_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::detection
                 STATISTICAL OpenCvParkPnp.FirstOrderPosesAreThePosesOfOpenCvsDefaultSolvePnP)
handeye_add_test(NAME solvers/fixed_point_uncertainty TIER fast SOURCES fixed_point_uncertainty_test.cpp
                 DEPS handeye::solvers handeye::sim
                 STATISTICAL FixedPointUncertainty.ReportedSigmaMatchesTheEmpiricalSpread)
handeye_add_test(NAME solvers/fixed_point_shared_error TIER fast SOURCES fixed_point_shared_error_test.cpp
                 DEPS handeye::solvers handeye::sim
                 STATISTICAL FixedPointSharedError.SharedOffsetIsCoveredAndTheIidFormulaIsNot
                             FixedPointSharedError.NoSharedOffsetStillMatches)
handeye_add_test(NAME solvers/fixed_point_noise_model TIER statistical SOURCES fixed_point_noise_model_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::evaluation)
handeye_add_test(NAME solvers/closed_loop_points TIER fast SOURCES closed_loop_points_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/robot_world TIER fast SOURCES robot_world_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/robot_world_monte_carlo TIER statistical SOURCES robot_world_monte_carlo_test.cpp
                 DEPS handeye::solvers handeye::sim)
