# Python tests (pytest) run by ctest: the export files parsed back by python's own parsers, and the
# Python module against the command.
include(HandeyePython)
handeye_find_python(HANDEYE_TEST_PYTHON MODULES numpy pytest)
set(env "HANDEYE_BIN=$<TARGET_FILE:handeye>;HANDEYE_BUNDLED_DATASETS=${CMAKE_SOURCE_DIR}/datasets")
# real_data reads ../shared/datasets (skips without them, fails then when CI=true). The tests that
# import the module exist beside it (not with -DHANDEYE_BUILD_PYTHON=OFF, nor in the sanitizer
# build: tools/python/CMakeLists.txt); exports reads the command's files only.
set(names exports)
if(TARGET handeye_python)
  list(APPEND names module arrays real_data)
endif()
foreach(name ${names})
  set(label fast)
  if(name STREQUAL "real_data")
    set(label real-data)
  endif()
  if(HANDEYE_TEST_PYTHON)
    add_test(NAME python/${name}
             COMMAND ${HANDEYE_TEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
    set_tests_properties(python/${name} PROPERTIES LABELS ${label} ENVIRONMENT "${env};PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  else()
    # Not a skip: the packages are part of scripts/setup.sh, so their absence is a broken set-up.
    add_test(NAME python/${name} COMMAND ${CMAKE_COMMAND} -E echo
             "no python3 with numpy and pytest (scripts/setup.sh installs python3-numpy python3-pytest)")
    set_tests_properties(python/${name} PROPERTIES WILL_FAIL TRUE LABELS ${label})
  endif()
endforeach()
