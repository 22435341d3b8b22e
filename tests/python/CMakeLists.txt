# Python tests (pytest) run by ctest: the export files parsed back by python's own parsers.
include(HandeyePython)
handeye_find_python(HANDEYE_TEST_PYTHON MODULES numpy pytest)
if(HANDEYE_TEST_PYTHON)
  add_test(NAME python/exports
           COMMAND ${HANDEYE_TEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_exports.py)
  set_tests_properties(python/exports PROPERTIES LABELS fast ENVIRONMENT
    "HANDEYE_BIN=$<TARGET_FILE:handeye>;HANDEYE_BUNDLED_DATASETS=${CMAKE_SOURCE_DIR}/datasets")
else()
  # Not a skip: the packages are part of scripts/setup.sh, so their absence is a broken set-up.
  add_test(NAME python/exports COMMAND ${CMAKE_COMMAND} -E echo
           "no python3 with numpy and pytest (scripts/setup.sh installs python3-numpy python3-pytest)")
  set_tests_properties(python/exports PROPERTIES WILL_FAIL TRUE LABELS fast)
endif()
