handeye_add_library(NAME geometry
  SOURCES src/pose.cpp src/euler.cpp src/pose_reading.cpp src/camera.cpp src/target.cpp src/target_spec.cpp src/setup.cpp
          src/visp_convert.cpp src/opencv_convert.cpp src/grid_types.cpp
  PUBLIC_DEPS Eigen3::Eigen ${OpenCV_LIBS} ${VISP_LIBRARIES})
