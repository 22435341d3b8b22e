handeye_add_test(NAME solvers/baselines SOURCES baselines_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/validate SOURCES validate_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/fixed_point_noise_free SOURCES fixed_point_noise_free_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/fixed_point_errata SOURCES fixed_point_errata_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/fixed_point_monte_carlo SOURCES fixed_point_monte_carlo_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::evaluation)
handeye_add_test(NAME solvers/tcp SOURCES tcp_test.cpp DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/grid SOURCES grid_test.cpp DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/reprojection SOURCES reprojection_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/linear_tsai_park SOURCES linear_tsai_park_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/reprojection_monte_carlo SOURCES reprojection_monte_carlo_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::evaluation)
handeye_add_test(NAME solvers/guard SOURCES guard_test.cpp DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/properties SOURCES properties_test.cpp DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/opencv_park_pnp SOURCES opencv_park_pnp_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::detection)
handeye_add_test(NAME solvers/fixed_point_uncertainty SOURCES fixed_point_uncertainty_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/fixed_point_shared_error SOURCES fixed_point_shared_error_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/fixed_point_noise_model SOURCES fixed_point_noise_model_test.cpp
                 DEPS handeye::solvers handeye::sim handeye::evaluation)
