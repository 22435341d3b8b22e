# Writes the gtest cases of a test binary, one "Suite.Case" a line, for HandeyeRegisterTests.cmake.
# Run after the binary links (handeye_add_test): cmake -D EXE=<binary> -D OUT=<file> -P <this>.
execute_process(COMMAND "${EXE}" --gtest_list_tests
                WORKING_DIRECTORY "${WORKING_DIR}" TIMEOUT 60
                OUTPUT_VARIABLE output ERROR_VARIABLE errors RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --gtest_list_tests failed (${rc}):\n${output}${errors}")
endif()
# "Suite." or "Suite.  # TypeParam = ..." opens a suite; "  Case" or "  Case  # GetParam() = ..."
# is one of its cases. gtest names hold no ';', '#' or spaces.
string(REPLACE "\n" ";" lines "${output}")
set(cases "")
foreach(line IN LISTS lines)
  string(REGEX REPLACE " *#.*$" "" line "${line}")
  if(line MATCHES "^([^ ].*)\\.$")
    set(suite "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^  +([^ ]+)$")
    string(APPEND cases "${suite}.${CMAKE_MATCH_1}\n")
  endif()
endforeach()
file(WRITE "${OUT}" "${cases}")
