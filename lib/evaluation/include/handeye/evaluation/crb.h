// Cramer-Rao bound of the hand-eye transform under the fixed-point noise model (seed 000;
// docs/METHOD_YANG2025.md, "Cramer-Rao bound"). Measurement model of one point of one sample:
//   p_in_cam = hand_from_cam^-1 * world_from_hand_i^-1 * p_in_world(k) + n,  n ~ N(0, Sigma),
// Sigma = PointCovarianceInCam (lib/solvers fixed_point.h) at the true point. Unknowns: the 6 pose
// parameters of X (rotation R Exp(w), translation t + dt) and the 3 of every point id seen by at
// least two samples. Fisher information F = sum J^T Sigma^-1 J; the bound on X is the X block of
// F^-1 (a Schur complement), which no unbiased estimator beats.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/corner_types.h"
#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/types.h"

namespace handeye::evaluation {

struct FixedPointCrb {
  bool ok = false;
  std::string message;
  // Covariance bound of (w [rad], dt [m]), w the rotation error vector in the camera frame of X.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // Expected RMS errors: sqrt(trace) of the rotation block (in degrees) and of the translation
  // block.
  double rotation_rms_deg = 0.0;
  double translation_rms_m = 0.0;
};

// `samples` should carry the true points (noise-free p_in_cam): the bound is evaluated at the
// truth. Uses options.setup and options.fixed_point (noise model). ok = false with a message when
// the information matrix is singular (too few samples, too little rotation).
FixedPointCrb FixedPointCramerRao(const std::vector<FixedPointSample>& samples,
                                  const Pose& hand_from_cam, const SolverOptions& options);

// Full-board reprojection bound (docs/METHOD_REPROJECTION.md, "Cramer-Rao bound"). Measurement
// model: every corner k of every image i,
//   u_ik = Project(K, hand_from_cam^-1 * world_from_hand_i^-1 * world_from_target * q_k) + n,
//   n ~ N(0, pixel_sigma_px^2 I2),
// robot poses and intrinsics exact. Unknowns: the 6 parameters of X = hand_from_cam (R Exp(w),
// t + dt) and the 6 of the target mount world_from_target. F = sum J^T J / sigma^2
// (ReprojectionNormalMatrix, lib/solvers/reprojection.h); the bound on X is the X block of F^-1.
// Same result type as the fixed-point bound.
using ReprojectionCrb = FixedPointCrb;

// `data` carries the robot poses and the model points (its pixels are not used); the bound is
// evaluated at the given truth. ok = false when F is singular.
ReprojectionCrb ReprojectionCramerRao(const CornerDataset& data, const Pose& hand_from_cam,
                                      const Pose& world_from_target, double pixel_sigma_px,
                                      Setup setup);

}  // namespace handeye::evaluation
