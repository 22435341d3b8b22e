handeye_add_library(NAME report
  SOURCES src/result_json.cpp src/summary_table.cpp src/result_read.cpp
  PUBLIC_DEPS handeye::evaluation nlohmann_json::nlohmann_json)
