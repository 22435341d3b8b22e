handeye_add_test(NAME report/compare_report SOURCES compare_report_test.cpp report_fixture.cpp
                 DEPS handeye::report)
handeye_add_test(NAME report/browser SOURCES browser_test.cpp report_fixture.cpp
                 DEPS handeye::report)
handeye_add_test(NAME report/repeatability_tables SOURCES repeatability_tables_test.cpp
                 DEPS handeye::report)
