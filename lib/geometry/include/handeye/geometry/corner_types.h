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
  // Measured (distorted) pixels of the model points this image saw: corners_px[k] is the pixel of
  // points_in_target[point_ids[k]], or of points_in_target[k] when point_ids is empty (every point
  // seen, in model order: chessboards and circle grids).
  std::vector<Eigen::Vector2d> corners_px;
  std::vector<int> point_ids;
  // The model point of corners_px[k].
  std::size_t ModelIndex(std::size_t k) const {
    return point_ids.empty() ? k : static_cast<std::size_t>(point_ids[k]);
  }
};

struct CornerDataset {
  CameraIntrinsics camera;                        // what the pixels refer to
  std::vector<Eigen::Vector3d> points_in_target;  // model points (TargetSpec::PointsInTarget), m
  std::vector<CornerSample> samples;
};

}  // namespace handeye
