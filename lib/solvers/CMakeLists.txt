handeye_add_library(NAME solvers
  SOURCES src/types.cpp src/validate.cpp src/opencv_baselines.cpp src/visp_baseline.cpp src/registry.cpp
          src/fixed_point.cpp src/method_a.cpp src/tcp.cpp
          src/grid.cpp src/linear_tsai_park.cpp src/reprojection.cpp
  PUBLIC_DEPS handeye::geometry
  PRIVATE_DEPS ${OpenCV_LIBS} ${VISP_LIBRARIES})
