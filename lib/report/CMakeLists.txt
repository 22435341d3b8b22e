handeye_add_library(NAME report
  SOURCES src/result_json.cpp src/summary_table.cpp src/result_read.cpp
          src/plots.cpp src/rows.cpp src/compare_json.cpp src/compare_tables.cpp src/compare_plots.cpp
          src/html_report.cpp src/compare_report.cpp src/repeatability_tables.cpp src/exports.cpp
  PUBLIC_DEPS handeye::evaluation nlohmann_json::nlohmann_json)
