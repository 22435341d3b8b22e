# Benchmarks (docs/benchmarks.md): Google Benchmark (libbenchmark-dev). Built by default; ctest
# runs one tiny smoke case only (registered in tests/CMakeLists.txt, after enable_testing()).
find_package(benchmark REQUIRED)
add_executable(handeye_bench bench_main.cpp)
target_link_libraries(handeye_bench PRIVATE handeye::solvers handeye::sim benchmark::benchmark)
handeye_set_warnings(handeye_bench)

# The real-data study of the reprojection method's noise models (docs/METHOD_REPROJECTION.md).
add_executable(handeye_reprojection_study reprojection_study.cpp)
target_link_libraries(handeye_reprojection_study PRIVATE handeye::evaluation)
handeye_set_warnings(handeye_reprojection_study)

# The real-data check of the fixed-point methods' 1-sigma against a jackknife over samples
# (docs/METHOD_YANG2025.md section 9).
add_executable(handeye_fixed_point_sigma_study fixed_point_sigma_study.cpp)
target_link_libraries(handeye_fixed_point_sigma_study PRIVATE handeye::evaluation)
handeye_set_warnings(handeye_fixed_point_sigma_study)

# The 1000-trial Monte Carlo of the convention check (docs/BRING_YOUR_OWN_ROBOT.md section 5).
add_executable(handeye_convention_check_bench convention_check_bench.cpp)
target_link_libraries(handeye_convention_check_bench PRIVATE handeye::evaluation)
handeye_set_warnings(handeye_convention_check_bench)

# The accuracy of tsai's and park's pair sets against n, with the AX = ZB maximum likelihood and
# its Cramer-Rao bound (docs/benchmarks.md, "The default pair set").
add_executable(handeye_pairs_study pairs_study.cpp)
target_link_libraries(handeye_pairs_study PRIVATE handeye::solvers handeye::sim)
handeye_set_warnings(handeye_pairs_study)
