// Input of the reprojection method (docs/METHOD_REPROJECTION.md): per image, the robot pose, the
// detected pixels of the target's model points, and the PnP pose of the target (used only to
// initialise); for the whole session, the camera intrinsics and the model points. A plain data type
// in geometry so that sim (synthetic scenes), detection results (lib/evaluation/observations.h) and
// the solvers share it without depending on each other. Frames: docs/FRAMES.md; metres, pixels.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"

namespace handeye {

struct CornerSample {
  std::string id;                             // pairs image and robot pose; never by index
  Pose base_from_flange = Pose::Identity();   // robot pose
  Pose cam_from_target = Pose::Identity();    // PnP pose of this image (initialisation only)
  // Measured (distorted) pixel of every model point, in CornerDataset::points_in_target order.
  std::vector<Eigen::Vector2d> corners_px;
};

struct CornerDataset {
  CameraIntrinsics camera;                        // what the pixels refer to
  std::vector<Eigen::Vector3d> points_in_target;  // model points (BoardSpec::CornersInTarget), m
  std::vector<CornerSample> samples;
};

}  // namespace handeye
