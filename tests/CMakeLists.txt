# Shared matchers and dataset locations (tests/support), then one folder per library layer.
#
# Every test declares its tier (docs/TESTING.md), one word in handeye_add_test
# (cmake/HandeyeHelpers.cmake):
#   handeye_add_test(NAME solvers/park TIER fast SOURCES park_test.cpp DEPS handeye::solvers)
# TIER fast, statistical (Monte Carlo, many trials) or real-data (reads ../shared/datasets) labels
# every case of the binary; cases of another tier are named by gtest pattern:
#   handeye_add_test(NAME io/dataset TIER fast SOURCES dataset_test.cpp DEPS handeye::io
#                    REAL_DATA LoadDataset.VispPanda2022 STATISTICAL "Noisy.*")
# A test without a TIER does not configure; a fast or statistical case that reads
# ../shared/datasets, or a real-data case that does not, fails when ctest runs it.
add_library(handeye_test_support STATIC support/test_main.cpp support/datasets.cpp support/csv.cpp)
target_include_directories(handeye_test_support PUBLIC support/include)
target_link_libraries(handeye_test_support PUBLIC handeye::geometry GTest::gtest)
target_compile_definitions(handeye_test_support PUBLIC
  HANDEYE_SHARED_DATASETS="${CMAKE_SOURCE_DIR}/../shared/datasets"
  HANDEYE_BUNDLED_DATASETS="${CMAKE_SOURCE_DIR}/datasets"
  HANDEYE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

foreach(layer geometry io detection sim solvers evaluation report cli install python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
# One tiny benchmark case (tools/bench, docs/benchmarks.md): the benchmark binary runs.
if(TARGET handeye_bench)
  add_test(NAME bench/smoke
           COMMAND handeye_bench --benchmark_filter=^park/20$ --benchmark_min_time=0.01)
  set_tests_properties(bench/smoke PROPERTIES LABELS fast)
endif()
# Code, tests, docs and scripts describe the project as it is (docs/TESTING.md, "The wording check").
add_test(NAME scripts/check_wording COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-wording.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(scripts/check_wording PROPERTIES LABELS fast)
