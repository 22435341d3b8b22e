# Registers the cases of one test binary with ctest, by tier (docs/TESTING.md). ctest includes it
# (handeye_add_test writes the include, with the variables below) after the binary's cases were
# listed at link time (HandeyeListCases.cmake):
#   _name     the test's NAME (layer/name), the prefix of every ctest name
#   _exe      the binary;  _dir  its working directory;  _cases  the list of its cases
#   _tier     TIER;  _stat / _real  the regexes of the STATISTICAL and REAL_DATA patterns, with
#             _stat_patterns / _real_patterns as written (for the message when one matches nothing)
#   _cmake    the cmake binary
# fast cases run one process per gtest suite ("<name>.<Suite>"): a test binary that links ViSP and
# OpenCV takes 0.15-0.25 s of CPU to start, more than most of its cases take to run, so one
# process per case would make the starts most of the fast tier. statistical and real-data cases
# run one process per case ("<name>.<Suite>.<Case>"): they are long, and run in parallel.
if(NOT EXISTS "${_cases}")
  add_test("${_name}_NOT_BUILT" "${_name}_NOT_BUILT")
  return()
endif()
file(STRINGS "${_cases}" _all)
set(_suites "")
foreach(_case IN LISTS _all)
  set(_t "${_tier}")
  set(_i 0)
  foreach(_re IN LISTS _stat)
    math(EXPR _i "${_i} + 1")
    if(_case MATCHES "${_re}")
      set(_t statistical)
      set(_hit_${_name}_stat_${_i} 1)
    endif()
  endforeach()
  set(_i 0)
  foreach(_re IN LISTS _real)
    math(EXPR _i "${_i} + 1")
    if(_case MATCHES "${_re}")
      set(_t real-data)
      set(_hit_${_name}_real_${_i} 1)
    endif()
  endforeach()
  string(REGEX MATCH "^[^.]+" _suite "${_case}")
  if(_case MATCHES "DISABLED_")
    add_test("${_name}.${_case}" "${_exe}" "--gtest_filter=${_case}" --gtest_also_run_disabled_tests)
    set_tests_properties("${_name}.${_case}" PROPERTIES DISABLED TRUE LABELS ${_t})
  elseif(_t STREQUAL "fast")
    if(NOT DEFINED _fast_${_suite})
      list(APPEND _suites "${_suite}")
      set(_fast_${_suite} "${_case}")
    else()
      set(_fast_${_suite} "${_fast_${_suite}}:${_case}")
    endif()
  else()
    add_test("${_name}.${_case}" "${_exe}" "--gtest_filter=${_case}")
    set_tests_properties("${_name}.${_case}" PROPERTIES WORKING_DIRECTORY "${_dir}"
      SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" LABELS ${_t} ENVIRONMENT HANDEYE_TEST_TIER=${_t})
  endif()
endforeach()
foreach(_suite IN LISTS _suites)
  add_test("${_name}.${_suite}" "${_exe}" "--gtest_filter=${_fast_${_suite}}")
  set_tests_properties("${_name}.${_suite}" PROPERTIES WORKING_DIRECTORY "${_dir}"
    LABELS fast ENVIRONMENT HANDEYE_TEST_TIER=fast)
  unset(_fast_${_suite})
endforeach()
# A pattern that matches no case (a renamed or deleted test) fails, naming the pattern.
foreach(_kind stat real)
  set(_i 0)
  foreach(_p IN LISTS _${_kind}_patterns)
    math(EXPR _i "${_i} + 1")
    if(NOT _hit_${_name}_${_kind}_${_i})
      add_test("${_name}.tier-pattern-${_kind}-${_i}-matches-no-case" "${_cmake}" -E echo
               "pattern '${_p}' of handeye_add_test(NAME ${_name}) matches no case")
      set_tests_properties("${_name}.tier-pattern-${_kind}-${_i}-matches-no-case" PROPERTIES
        WILL_FAIL TRUE LABELS fast)
    endif()
  endforeach()
endforeach()
