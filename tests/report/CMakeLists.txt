handeye_add_test(NAME report/compare_report TIER fast SOURCES compare_report_test.cpp report_fixture.cpp
                 DEPS handeye::report)
handeye_add_test(NAME report/browser TIER fast SOURCES browser_test.cpp report_fixture.cpp
                 DEPS handeye::report)
handeye_add_test(NAME report/repeatability_tables TIER fast SOURCES repeatability_tables_test.cpp
                 DEPS handeye::report)
handeye_add_test(NAME report/screened_points TIER fast SOURCES screened_points_test.cpp
                 DEPS handeye::report handeye::sim)
handeye_add_test(NAME report/exports TIER fast SOURCES exports_test.cpp DEPS handeye::report)
