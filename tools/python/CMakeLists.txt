# The Python module `handeye` (pybind11, Debian's pybind11-dev and python3-dev; docs/PYTHON.md):
# build/python/handeye.cpython-*.so, installed into lib/python3/dist-packages.
option(HANDEYE_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(NOT HANDEYE_BUILD_PYTHON)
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
