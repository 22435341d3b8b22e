handeye_add_library(NAME detection
  SOURCES src/chessboard.cpp src/target_pose.cpp src/image.cpp src/targets.cpp
          src/intrinsics.cpp src/harris.cpp src/depth.cpp
          src/circles.cpp src/grid_labels.cpp src/target_points.cpp src/charuco.cpp src/apriltag.cpp
  PUBLIC_DEPS handeye::geometry ${OpenCV_LIBS}
  PRIVATE_DEPS handeye::io)
