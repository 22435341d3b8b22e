# The `handeye` command: a small CLI library (testable, one Run* function per subcommand) and main.
find_package(CLI11 REQUIRED)

add_library(handeye_cli STATIC
  cli/src/cli.cpp cli/src/common.cpp cli/src/calibrate.cpp cli/src/simulate.cpp
  cli/src/methods.cpp cli/src/intrinsics.cpp cli/src/evaluate.cpp
  cli/src/tcp.cpp cli/src/grid.cpp cli/src/detect.cpp cli/src/output.cpp cli/src/output_marker.cpp)
add_library(handeye::cli ALIAS handeye_cli)
# Position-independent: the Python module (a shared object) links it too.
set_target_properties(handeye_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_sources(handeye_cli PRIVATE cli/src/compare.cpp cli/src/check.cpp cli/src/export.cpp
                   cli/src/plan_next.cpp)
target_include_directories(handeye_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
target_link_libraries(handeye_cli PUBLIC handeye::report handeye::detection handeye::sim
                      PRIVATE CLI11::CLI11)
target_compile_definitions(handeye_cli PRIVATE HANDEYE_VERSION="${PROJECT_VERSION}")
handeye_set_warnings(handeye_cli)

add_executable(handeye main.cpp)
target_link_libraries(handeye PRIVATE handeye::cli)
handeye_set_warnings(handeye)
install(TARGETS handeye RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(bench)
add_subdirectory(python)
