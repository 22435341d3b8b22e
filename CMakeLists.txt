cmake_minimum_required(VERSION 3.21)
project(handeye VERSION 0.1.0 LANGUAGES CXX)

# Options follow the Sophus/Ceres pattern: tests only when this is the top-level project.
option(HANDEYE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(HANDEYE_BUILD_TOOLS "Build the handeye command-line tool" ON)
option(HANDEYE_WARNINGS_AS_ERRORS "Treat warnings in our own code as errors" OFF)
# libFuzzer targets for every file parser (tests/fuzz, scripts/fuzz.sh); needs clang.
option(HANDEYE_FUZZ "Build the libFuzzer targets (clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HandeyeHelpers)

# Third-party dependencies, all from Debian packages (see scripts/setup.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d aruco)
find_package(VISP 3 REQUIRED COMPONENTS core vision)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Math, header-only

add_subdirectory(lib)
if(HANDEYE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(HANDEYE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(HANDEYE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Package export: find_package(handeye) from an installed tree (tests/install proves it).
install(EXPORT handeyeTargets NAMESPACE handeye::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handeye)
configure_package_config_file(cmake/handeyeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/handeyeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handeye)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/handeyeConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/handeyeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/handeyeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handeye)
