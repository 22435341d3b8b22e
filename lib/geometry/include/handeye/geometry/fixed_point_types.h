// Input of the fixed-point methods (seed 000, Yang et al. 2025): per sample, the robot pose and the
// 3D position in the camera frame of one or more target points, each point id fixed in the base
// frame: p_in_base(id) = base_from_flange_i * flange_from_cam * p_in_cam_i(id) for every sample i.
// Frames and units: docs/FRAMES.md (metres). A plain data type in geometry so that sim (its
// yang2025 scenario) and io can produce it without depending on the solvers.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"

namespace handeye {

struct PointObservation {
  int point_id = 0;                                   // e.g. chessboard corner index
  Eigen::Vector3d p_in_cam = Eigen::Vector3d::Zero();  // metres, camera frame
};

struct FixedPointSample {
  std::string id;                              // pairs robot pose and observation; never by index
  Pose base_from_flange = Pose::Identity();    // robot pose
  std::vector<PointObservation> points;        // at least one
  std::optional<Pose> cam_from_target;         // when known (Method A needs it)
};

}  // namespace handeye
