# libFuzzer targets, one per file parser and per scanner (docs/reliability.md). Configured only with
# -DHANDEYE_FUZZ=ON and clang (scripts/fuzz.sh); the normal gcc build never sees them.
# To add a parser: write fuzz_<name>.cpp (see fuzz_support.h), add <name> below, and add its seed
# files to scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HANDEYE_FUZZ=ON needs clang (CXX=clang++-14): libFuzzer is part of clang")
endif()

set(HANDEYE_FUZZ_TARGETS
  pose_yaml=io
  camera_xml=io
  camera_yaml=io
  manifest=io
  truth=io
  rwhe_poses=io
  board_txt=io
  jin3d=io
  points=io
  result_json=io
  yaml_checks=io
  text_scan=io
  image_header=io)

foreach(entry ${HANDEYE_FUZZ_TARGETS})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 dep)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE handeye::${dep})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  handeye_set_warnings(fuzz_${name})
endforeach()

# result_json reads with report::ParseResultJson, one file of the report layer that needs only io
# and geometry: compiled in here, so that the fuzz build does not need the whole report layer under
# clang + ASan (solvers, evaluation, detection, sim: 40 more compiles, which kept this target from
# ever being built in time on the shared machine).
target_sources(fuzz_result_json PRIVATE ${PROJECT_SOURCE_DIR}/lib/report/src/result_read.cpp)
target_include_directories(fuzz_result_json PRIVATE ${PROJECT_SOURCE_DIR}/lib/report/include)
