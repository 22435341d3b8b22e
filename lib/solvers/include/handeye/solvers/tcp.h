// Four-point TCP calibration (seed 000 section 5.2; the usual "four-point method"): the tool tip
// touches one fixed point from N >= 4 flange orientations, so for every pose i
//   base_from_flange_i * p_in_flange = p_in_base.
// Linear least squares for both unknowns: sum_i (R_i - R_mean) p_in_flange = -(t_i - t_mean), then
// p_in_base = mean_i (R_i p_in_flange + t_i). Frames: docs/FRAMES.md; metres.
// Degenerate (kDegenerate) when the rotations do not span: if every R_i turns about one axis a, the
// tool offset along a is not observable. Measured by the rotation spread: with
// M = mean_i (R_i - R_mean)^T (R_i - R_mean) and lambda_min its smallest eigenvalue,
// spread = 2 asin(sqrt(lambda_min)), which for two poses is the angle between them when the axis is
// perpendicular to the least-excited direction and 0 when all rotations share an axis.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/solvers/types.h"

namespace handeye {

struct TcpOptions {
  // Three poses in general position determine the 6 unknowns (9 equations); the four-point method
  // takes four so that the residual checks the touches.
  int min_poses = 4;
  // Below this spread the offset along the least-excited direction is ill-determined: the error
  // along it grows like touch error / (2 sin(spread / 2)), about 11 times the touch error at 5 deg.
  double min_rotation_spread_deg = 5.0;
  // As SolverOptions::rotation_tolerance.
  double rotation_tolerance = 1e-5;
  bool IsValid(std::string* why) const;
};

struct TcpResult {
  // kConverged, kDegenerate, kInvalidInput (message names the pose index) or kNumericalFailure.
  SolveStatus status = SolveStatus::kInvalidInput;
  std::string message = "solver not run";
  Eigen::Vector3d p_in_flange = Eigen::Vector3d::Zero();  // tool tip in the flange frame, metres
  Eigen::Vector3d p_in_base = Eigen::Vector3d::Zero();    // the touched point in the base frame
  // Per pose (input order): |base_from_flange_i * p_in_flange - p_in_base|, metres.
  std::vector<double> residuals_m;
  double rms_m = 0.0;
  // Largest distance between two per-pose tip positions base_from_flange_i * p_in_flange, metres
  // (the paper's "error range", max - min).
  double spread_m = 0.0;
  double rotation_spread_deg = 0.0;  // see the header comment
  bool usable() const { return status == SolveStatus::kConverged; }
};

TcpResult SolveTcp(const std::vector<Pose>& base_from_flange, const TcpOptions& options = {});

}  // namespace handeye
