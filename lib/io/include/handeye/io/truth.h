// truth.yaml: the ground truth of a simulated dataset (written by `handeye simulate`).
//
//   setup: eye-in-hand
//   flange_from_cam:
//     translation_m: [x, y, z]
//     rotation_vector_rad: [x, y, z]
//     quaternion_xyzw: [x, y, z, w]
//   base_from_target: { ... same three keys ... }
//
//   points_in_base:            # optional: fixed points of the fixed-point experiments
//     - {id: 0, position_m: [x, y, z]}
//
// Eye-to-hand files carry base_from_cam and flange_from_target instead (points_in_base is then
// in the flange frame: the points ride on the flange). On read, a pose needs
// translation_m and at least one of rotation_vector_rad / quaternion_xyzw; when both are given they
// must agree within 1e-9 rad.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"

namespace handeye::io {

struct Truth {
  Setup setup = Setup::kEyeInHand;
  // Eye-in-hand: the two unknowns of AX = XB with a static target.
  Pose flange_from_cam = Pose::Identity();
  Pose base_from_target = Pose::Identity();
  // Eye-to-hand: the camera is static, the target rides on the flange. Unused (identity) otherwise.
  Pose base_from_cam = Pose::Identity();
  Pose flange_from_target = Pose::Identity();
  std::string description;  // optional free text (e.g. the command that made the dataset)
  // True positions of fixed points (point id, position): base frame for eye-in-hand, flange frame
  // for eye-to-hand. Empty when the file has none.
  struct FixedPoint {
    int id = 0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  };
  std::vector<FixedPoint> points_in_base;
};

// IoError when a pose of the file's setup is missing, malformed, non-finite, a quaternion is not
// unit (1e-6), a key is unknown, or points_in_base has a malformed entry or a duplicate id.
Truth ReadTruthYaml(const std::string& path);
std::string FormatTruthYaml(const Truth& truth);  // writes only the poses of truth.setup
void WriteTruthYaml(const std::string& path, const Truth& truth);  // atomic

}  // namespace handeye::io
