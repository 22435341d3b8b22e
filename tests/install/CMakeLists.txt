# Installs this build into a scratch prefix, then builds and runs a tiny consumer project that
# uses find_package(handeye): proves the exported targets work from an installed tree. The consumer
# is built with this build's compiler and linker flags: an installed sanitizer build (scripts/
# sanitize.sh) needs the sanitizer runtime at link time, as any user of such a build would.
add_test(NAME install/find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    "-DCONSUMER_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCONSUMER_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install/find_package_consumer PROPERTIES LABELS fast TIMEOUT 600)
