# The Python module `handeye` (pybind11, Debian's pybind11-dev and python3-dev; docs/PYTHON.md):
# build/python/handeye.cpython-*.so, installed into lib/python3/dist-packages.
option(HANDEYE_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(NOT HANDEYE_BUILD_PYTHON)
  return()
endif()
# Built with the sanitizers (scripts/sanitize.sh links with -fsanitize), the module cannot be
# imported by Debian's uninstrumented python3 ("undefined symbol: __ubsan_vptr_type_cache": the
# sanitizer runtime is not in the interpreter), so that build leaves it out, and its tests with it
# (tests/python registers them only beside the target).
if(CMAKE_SHARED_LINKER_FLAGS MATCHES "-fsanitize" OR CMAKE_MODULE_LINKER_FLAGS MATCHES "-fsanitize")
  message(STATUS "handeye_python: left out of a sanitizer build (an uninstrumented python3 cannot import it)")
  return()
endif()
# Debian's interpreter, whose headers python3-dev installs (a python3 earlier on PATH, such as
# pyenv's, may have none); Python_EXECUTABLE set by the user wins.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)
pybind11_add_module(handeye_python MODULE handeye_module.cpp python_arrays.cpp python_check.cpp python_corners.cpp
                    python_points.cpp)
set_target_properties(handeye_python PROPERTIES OUTPUT_NAME handeye
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# The tool library, for the convention check exactly as the commands run it (tools/cli/src/check.h).
target_link_libraries(handeye_python PRIVATE handeye::cli)
target_include_directories(handeye_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli/src)
target_compile_definitions(handeye_python PRIVATE HANDEYE_VERSION="${PROJECT_VERSION}")
handeye_set_warnings(handeye_python)
install(TARGETS handeye_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
