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

# Test tiers (docs/TESTING.md): every ctest test carries exactly one of these labels.
#   fast         the edit-compile-test loop: `ctest --test-dir build -L fast -j2`
#   statistical  Monte Carlo and other many-trial tests: assertions about a distribution
#                (RMS, median, percentile, moments, coverage of a reported sigma, scaling with
#                the noise, ratio to a bound) estimated from many random trials
#   real-data    reads a recording in ../shared/datasets (test::SharedDatasetDir)
set(HANDEYE_TEST_TIERS fast statistical real-data)
set(HANDEYE_CMAKE_DIR "${CMAKE_CURRENT_LIST_DIR}")

# gtest-style pattern ("Suite.Case", "Suite.*", "Prefix/Suite.Case/*") -> CMake regex. gtest names
# hold only letters, digits, '_', '/' and the '.' between suite and case.
function(_handeye_pattern_to_regex out pattern)
  string(REPLACE "." "\\." regex "${pattern}")
  string(REPLACE "*" ".*" regex "${regex}")
  set(${out} "^${regex}$" PARENT_SCOPE)
endfunction()

# handeye_add_test(NAME <layer>/<name> TIER <fast|statistical|real-data> SOURCES ... DEPS ...
#                  [STATISTICAL <pattern>...] [REAL_DATA <pattern>...])
# TIER is the label of every case of the binary; STATISTICAL and REAL_DATA name the cases of
# another tier by gtest pattern ("Suite.Case", "Suite.*"). Each pattern must match a case (a
# pattern that matches none registers a failing test that says so), and every case runs with
# HANDEYE_TEST_TIER set to its tier: a case that reads ../shared/datasets outside the real-data
# tier, or a real-data case that reads none, fails (tests/support/test_main.cpp).
# ctest names: "<NAME>.<Suite>" for the fast cases of a gtest suite (one process), and
# "<NAME>.<Suite>.<Case>" for each statistical and real-data case (cmake/HandeyeRegisterTests.cmake).
# Test binaries get HANDEYE_SHARED_DATASETS (../shared/datasets next to the checkout) and
# HANDEYE_BUNDLED_DATASETS (datasets/ of this repository) as compile definitions.
function(handeye_add_test)
  cmake_parse_arguments(ARG "" "NAME;TIER" "SOURCES;DEPS;STATISTICAL;REAL_DATA" ${ARGN})
  if(NOT ARG_TIER IN_LIST HANDEYE_TEST_TIERS)
    message(FATAL_ERROR "handeye_add_test(NAME ${ARG_NAME}): TIER must be one of "
                        "${HANDEYE_TEST_TIERS} (got '${ARG_TIER}'; docs/TESTING.md says which)")
  endif()
  string(REPLACE "/" "_" target "test_${ARG_NAME}")
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} handeye_test_support GTest::gtest)
  handeye_set_warnings(${target})
  if(HANDEYE_TEST_PER_BINARY)
    # One process runs every case, so the test carries the label of every tier among its cases.
    set(labels ${ARG_TIER})
    if(ARG_STATISTICAL)
      list(APPEND labels statistical)
    endif()
    if(ARG_REAL_DATA)
      list(APPEND labels real-data)
    endif()
    list(REMOVE_DUPLICATES labels)
    add_test(NAME ${ARG_NAME} COMMAND ${target})
    set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${labels}")
    return()
  endif()
  # The binary lists its cases when it links; ctest registers them by tier when it starts
  # (cmake/HandeyeRegisterTests.cmake), so a changed tier or pattern holds at the next configure.
  set(cases_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_cases.txt")
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND "${CMAKE_COMMAND}" -D "EXE=$<TARGET_FILE:${target}>" -D "OUT=${cases_file}"
            -D "WORKING_DIR=${CMAKE_CURRENT_BINARY_DIR}" -P "${HANDEYE_CMAKE_DIR}/HandeyeListCases.cmake"
    BYPRODUCTS "${cases_file}" VERBATIM)
  set(stat "")
  foreach(pattern ${ARG_STATISTICAL})
    _handeye_pattern_to_regex(regex "${pattern}")
    list(APPEND stat "${regex}")
  endforeach()
  set(real "")
  foreach(pattern ${ARG_REAL_DATA})
    _handeye_pattern_to_regex(regex "${pattern}")
    list(APPEND real "${regex}")
  endforeach()
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_register.cmake")
  file(GENERATE OUTPUT "${include_file}" CONTENT
"set(_name [==[${ARG_NAME}]==])
set(_exe [==[$<TARGET_FILE:${target}>]==])
set(_dir [==[${CMAKE_CURRENT_BINARY_DIR}]==])
set(_cases [==[${cases_file}]==])
set(_tier ${ARG_TIER})
set(_stat [==[${stat}]==])
set(_real [==[${real}]==])
set(_stat_patterns [==[${ARG_STATISTICAL}]==])
set(_real_patterns [==[${ARG_REAL_DATA}]==])
set(_cmake [==[${CMAKE_COMMAND}]==])
include([==[${HANDEYE_CMAKE_DIR}/HandeyeRegisterTests.cmake]==])
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()
