# Benchmarks (docs/benchmarks.md): Google Benchmark (libbenchmark-dev). Built by default; ctest
# runs one tiny smoke case only.
find_package(benchmark REQUIRED)
add_executable(handeye_bench bench_main.cpp)
target_link_libraries(handeye_bench PRIVATE handeye::solvers handeye::sim benchmark::benchmark)
handeye_set_warnings(handeye_bench)
if(HANDEYE_BUILD_TESTS)
  add_test(NAME bench/smoke
           COMMAND handeye_bench --benchmark_filter=^park/20$ --benchmark_min_time=0.01)
  set_tests_properties(bench/smoke PROPERTIES LABELS unit)
endif()
