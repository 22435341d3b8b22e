// Maximum-likelihood hand-eye calibration by reprojection (docs/METHOD_REPROJECTION.md). Estimates
// the camera mount X = hand_from_cam and the target mount W = world_from_target together (eye-in-
// hand: flange_from_cam and base_from_target; eye-to-hand: base_from_cam and flange_from_target,
// docs/FRAMES.md) by minimising the reprojection error of every corner k of every image i,
//   r_ik = Project(K, X^-1 * world_from_hand_i^-1 * W * q_k) - u_ik,
// with the robot poses taken as exact and the intrinsics fixed (optionally refined). Under iid
// Gaussian pixel noise this is the maximum-likelihood estimate, whose covariance reaches the
// full-board Cramer-Rao bound (lib/evaluation/crb.h, ReprojectionCramerRao).
//
// Initialisation: the better (lower reprojection cost) of the linear tsai and park solutions on the
// PnP poses, with the consensus target pose. Minimisation: Levenberg-Marquardt on the manifold,
// X <- (R Exp(w), t + dt), W <- (R_W Exp(v), t_W + ds), analytic Jacobians, normal equations
// accumulated image by image (time linear in the number of corners, memory independent of it).
// Optional robust loss (Huber, Cauchy) by iteratively reweighted least squares.
// Uncertainty: sigma^2 (J^T J)^-1 at the optimum, sigma^2 = cost / (2 corners - parameters), the X
// block reported in HandEyeResult::uncertainty.
#pragma once

#include <Eigen/Core>

#include "handeye/geometry/corner_types.h"
#include "handeye/solvers/options.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/solvers/result.h"

namespace handeye {

// Parameters of the model, in the order of the normal matrix below: w (3, rad), dt (3, m) of X,
// v (3, rad), ds (3, m) of W, then, when refined, fx, fy, cx, cy (px), k1, k2.
constexpr int kReprojectionPoseParams = 12;
constexpr int kReprojectionIntrinsicParams = 6;

// Sum over every corner of J^T J (12x12: X and W only) at the given X and W, the Fisher information
// times sigma^2 under iid pixel noise of sigma per coordinate. The camera is the dataset's.
Eigen::Matrix<double, 12, 12> ReprojectionNormalMatrix(const CornerDataset& data,
                                                       const Pose& hand_from_cam,
                                                       const Pose& world_from_target, Setup setup);

// Jacobian of one corner's pixel (2 rows) with respect to the 12 pose parameters, and its pixel.
// Exposed for tests (analytic against numeric differences).
Eigen::Matrix<double, 2, 12> ReprojectionJacobian(const CameraIntrinsics& camera,
                                                  const Pose& world_from_hand,
                                                  const Pose& hand_from_cam,
                                                  const Pose& world_from_target,
                                                  const Eigen::Vector3d& point_in_target,
                                                  Eigen::Vector2d* pixel);

// Checks (kInvalidInput, naming the sample): the pose checks of CheckSamples on the robot and PnP
// poses, a valid camera, at least 3 model points, every sample with one finite pixel per model
// point; then the motion checks (kDegenerate). Options: SolverOptions::reprojection.
HandEyeResult SolveReprojection(const CornerDataset& data, const SolverOptions& options = {});

}  // namespace handeye
