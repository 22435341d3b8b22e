# Benchmarks (docs/benchmarks.md): Google Benchmark (libbenchmark-dev). Built by default; ctest
# runs one tiny smoke case only (registered in tests/CMakeLists.txt, after enable_testing()).
find_package(benchmark REQUIRED)
add_executable(handeye_bench bench_main.cpp)
target_link_libraries(handeye_bench PRIVATE handeye::solvers handeye::sim benchmark::benchmark)
handeye_set_warnings(handeye_bench)
