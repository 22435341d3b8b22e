# handeye_add_library(NAME <layer> SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One layer = one folder = one target handeye_<layer>, alias handeye::<layer>, exported.
function(handeye_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target handeye_${ARG_NAME})
  add_library(${target} ${ARG_SOURCES})
  add_library(handeye::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME}
                        POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  handeye_set_warnings(${target})
  install(TARGETS ${target} EXPORT handeyeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Warnings on our own targets only (never global add_compile_options).
function(handeye_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(HANDEYE_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# HANDEYE_TEST_PER_BINARY (scripts/sanitize.sh sets it): one ctest test per test binary, all of
# its cases in one process, instead of one process per case. An instrumented process takes 0.5 s
# to start (AddressSanitizer with the 270 shared libraries that ViSP and OpenCV load), which over
# 600 cases is 5 minutes of CPU; per binary it is 100 starts.
option(HANDEYE_TEST_PER_BINARY "Register each test binary as one ctest test" OFF)

# handeye_add_test(NAME <layer>/<name> SOURCES ... DEPS ...)
# Test binaries get HANDEYE_SHARED_DATASETS (../shared/datasets next to the checkout) and
# HANDEYE_BUNDLED_DATASETS (datasets/ of this repository) as compile definitions.
function(handeye_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  string(REPLACE "/" "_" target "test_${ARG_NAME}")
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} handeye_test_support GTest::gtest)
  handeye_set_warnings(${target})
  if(HANDEYE_TEST_PER_BINARY)
    add_test(NAME ${ARG_NAME} COMMAND ${target})
    set_tests_properties(${ARG_NAME} PROPERTIES LABELS unit)
  else()
    gtest_discover_tests(${target} TEST_PREFIX "${ARG_NAME}." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS unit)
  endif()
endfunction()
