handeye_add_library(NAME evaluation
  SOURCES src/metrics.cpp src/observations.cpp src/crossval.cpp src/crb.cpp
          src/point_accuracy.cpp src/compare.cpp src/monte_carlo.cpp src/repeatability.cpp
          src/image_observations.cpp src/convention_check.cpp src/convention_trials.cpp
          src/convention_input.cpp src/target_geometry.cpp src/planner.cpp src/plan_model.cpp src/plan_space.cpp
          src/plan_information.cpp
  PUBLIC_DEPS handeye::solvers handeye::io handeye::detection handeye::sim)
