// The least-squares problem of the reprojection method (internal to lib/solvers;
// docs/METHOD_REPROJECTION.md): the corner model and its analytic Jacobian, the cost with its
// optional robust loss and robot-station corrections, the normal equations accumulated image by
// image with the stations eliminated (Schur complement), and its Levenberg-Marquardt.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "handeye/geometry/corner_types.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/solvers/types.h"

namespace handeye::corner_problem {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// One corner: pixel and the Jacobian by the 12 pose parameters and the 6 intrinsics.
struct CornerJacobian {
  Eigen::Vector2d px;
  Eigen::Matrix<double, 2, 12> d_pose;
  Eigen::Matrix<double, 2, 6> d_intrinsics;
  Eigen::Matrix<double, 2, 3> d_cam_point;  // d pixel / d p_cam
  Eigen::Vector3d p_cam;
  bool in_front = true;
};

CornerJacobian CornerModel(const CameraIntrinsics& camera, const Pose& world_from_hand,
                           const Pose& hand_from_cam, const Pose& world_from_target,
                           const Eigen::Vector3d& q);

// The unknowns. `station` (robot pose noise model only): per image, the correction
// (a [rad], b [m]) of its robot pose, world_from_hand_i -> world_from_hand_i * (Exp(a), b).
struct State {
  Pose x, w;
  CameraIntrinsics camera;
  std::vector<Vector6d> station;
};

// Gaussian prior on the station corrections d = (a, b) in cost units (px^2): cost += d^T P d with
// P = sigma_px^2 Sigma^-1, Sigma the covariance of the robot's pose error (diagonal for the
// isotropic and per-axis models).
struct StationPrior {
  Matrix6d information = Matrix6d::Zero();
};

// Cost, and (half) gradient and Gauss-Newton matrix of the global parameters (X, W, intrinsics),
// with, when the stations are modelled, the per-image blocks that the Schur complement needs:
// cross = sum w J_g^T J_s, local = sum w J_s^T J_s + prior, local_gradient = sum w J_s^T e + prior.
struct Evaluation {
  bool ok = true;            // every corner in front of the camera
  double cost = 0.0;         // sum of rho, plus the station prior
  double sum_sq = 0.0;       // sum of squared pixel errors (unweighted)
  double weighted_sq = 0.0;  // sum of weight * squared error
  std::size_t corners = 0;
  Eigen::MatrixXd normal;    // sum w J^T J
  Eigen::VectorXd gradient;  // sum w J^T e
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6>> cross;
  std::vector<Matrix6d> local;
  std::vector<Vector6d> local_gradient;
};

Evaluation Evaluate(const CornerDataset& data, const std::vector<Pose>& world_from_hand,
                    const State& s, const ReprojectionOptions& o, const StationPrior& prior,
                    bool jacobians);

// The Gauss-Newton matrix of the global parameters with the stations eliminated (Schur
// complement): normal - sum cross local^-1 cross^T, and the matching gradient. `damping`
// (Marquardt, relative to the diagonal) is applied to both blocks before the elimination.
struct Reduced {
  Eigen::MatrixXd normal;
  Eigen::VectorXd gradient;
  std::vector<Matrix6d> local_inverse;
};
Reduced Reduce(const Evaluation& ev, double lambda);

// Levenberg-Marquardt from `state` (updated) to the minimum of the cost under `prior`; `ev` is
// the evaluation at the returned state. Returns whether it converged (else max_iterations).
bool Fit(const CornerDataset& data, const std::vector<Pose>& world_from_hand,
         const ReprojectionOptions& o, const StationPrior& prior, State* state, Evaluation* ev,
         int* iterations);

// The correction of a robot pose as a pose, and the robot pose with it, in the frame of
// ReprojectionOptions.
Pose StationCorrection(const Vector6d& d);
Pose CorrectedHand(const Pose& world_from_hand, const Vector6d& d, RobotNoiseFrame frame);

}  // namespace handeye::corner_problem
