handeye_add_library(NAME detection
  SOURCES src/chessboard.cpp src/target_pose.cpp src/image.cpp src/targets.cpp
          src/intrinsics.cpp src/harris.cpp src/depth.cpp
  PUBLIC_DEPS handeye::geometry ${OpenCV_LIBS}
  PRIVATE_DEPS handeye::io)
