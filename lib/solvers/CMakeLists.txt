handeye_add_library(NAME solvers
  SOURCES src/types.cpp src/validate.cpp src/opencv_baselines.cpp src/visp_baseline.cpp src/registry.cpp
          src/method_a.cpp src/tcp.cpp
          src/grid.cpp src/grid_segments.cpp src/linear_tsai_park.cpp src/reprojection.cpp
          src/statistics.cpp src/fixed_point_options.cpp src/point_problem.cpp src/fixed_point_linear.cpp src/point_noise_model.cpp
          src/shared_error.cpp src/point_uncertainty.cpp src/yang2025.cpp src/closed_loop_diagnostics.cpp
          src/closed_loop.cpp src/point_screening.cpp src/corner_problem.cpp src/robot_noise.cpp
          src/robot_world_fit.cpp src/robot_world.cpp
  PUBLIC_DEPS handeye::geometry
  PRIVATE_DEPS ${OpenCV_LIBS} ${VISP_LIBRARIES} Boost::headers)
