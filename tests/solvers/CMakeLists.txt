handeye_add_test(NAME solvers/baselines SOURCES baselines_test.cpp
                 DEPS handeye::solvers handeye::sim)
handeye_add_test(NAME solvers/validate SOURCES validate_test.cpp
                 DEPS handeye::solvers handeye::sim)
