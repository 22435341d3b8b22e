handeye_add_test(NAME evaluation/crb SOURCES crb_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/crossval SOURCES crossval_test.cpp
                 DEPS handeye::evaluation handeye::solvers handeye::sim)
handeye_add_test(NAME evaluation/reprojection_real SOURCES reprojection_real_test.cpp
                 DEPS handeye::evaluation handeye::solvers)
