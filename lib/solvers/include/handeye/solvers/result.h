// The result every solver returns: the common core (status, message, the transforms the setup
// defines, per-sample residuals and rejections, uncertainty, timing) and, per method family, its
// own typed diagnostics (declared in that family's header: fixed_point_options.h,
// reprojection_options.h). Frames: docs/FRAMES.md.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"
#include "handeye/solvers/closed_loop_screening.h"
#include "handeye/solvers/per_method.h"

namespace handeye {

// One robot station. `id` pairs the robot pose with its image/observation (from the file names);
// samples are never paired by position in a list.
struct PoseSample {
  std::string id;
  Pose base_from_flange = Pose::Identity();  // robot pose (ViSP fMe / rPe, OpenCV gripper2base)
  Pose cam_from_target = Pose::Identity();   // target pose seen by the camera (ViSP cMo)
};

enum class SolveStatus {
  kConverged,         // an answer that passed every check
  kMaxIterations,     // iterative method stopped at its iteration limit; answer still usable
  kDegenerate,        // input well formed but uninformative (too few / parallel / tiny rotations)
  kInvalidInput,      // NaN, non-orthonormal rotation, duplicate ids, too few samples, bad options
  kNumericalFailure,  // the solver ran but produced no finite rotation
};
const char* ToString(SolveStatus status);

// Residual of one sample under the definition shared by every method (docs/METHODS.md): the
// target pose predicted by this sample, world_from_hand * hand_from_cam * cam_from_target, against
// the consensus target pose of the result (chordal mean over the accepted samples).
struct SampleResidual {
  std::string id;
  double rotation_deg = 0.0;
  double translation_m = 0.0;
};

struct RejectedSample {
  std::string id;
  std::string reason;
};

// 1-sigma uncertainty of a mount (docs/METHOD_REPROJECTION.md, "Uncertainty"): the
// covariance of the estimate from the Jacobian at the optimum, sigma^2 (J^T J)^-1, with the noise
// level sigma estimated from the residuals, sigma^2 = cost / (measurements - parameters). Methods
// that do not compute it leave `available` false.
struct MountUncertainty {
  bool available = false;
  std::string message = "not computed by this method";
  // Covariance of (w [rad], dt [m]), camera mount = (R Exp(w), t + dt): w in the camera frame, dt
  // in the hand frame (flange for eye-in-hand, base for eye-to-hand); the same parametrisation as
  // the Cramer-Rao bounds of lib/evaluation/crb.h.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // Expected RMS errors: sqrt(trace) of the rotation block (degrees) and of the translation block.
  double rotation_sigma_deg = 0.0;
  double translation_sigma_m = 0.0;
  // Per-axis 1-sigma (square roots of the diagonal), degrees and metres.
  Eigen::Vector3d rotation_axis_sigma_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_axis_sigma_m = Eigen::Vector3d::Zero();
  // Noise level estimated from the residuals (pixels for the reprojection method) and the degrees
  // of freedom it rests on (measurements - parameters).
  double noise_sigma = 0.0;
  std::string noise_unit;
  int dof = 0;
};

struct FixedPointDiagnostics;    // fixed_point_options.h
struct ReprojectionDiagnostics;  // reprojection_options.h
struct RobotWorldDiagnostics;    // robot_world_options.h

// What every solver returns. For eye-in-hand, flange_from_cam and base_from_target are the
// answer; for eye-to-hand, base_from_cam and flange_from_target. The pair that does not belong to
// `setup` is left at identity and is never written out.
struct HandEyeResult {
  std::string method;
  Setup setup = Setup::kEyeInHand;
  SolveStatus status = SolveStatus::kInvalidInput;
  std::string message = "solver not run";
  Pose flange_from_cam = Pose::Identity();
  Pose base_from_target = Pose::Identity();
  Pose base_from_cam = Pose::Identity();
  Pose flange_from_target = Pose::Identity();
  std::vector<SampleResidual> residuals;  // one per accepted sample, input order
  std::vector<RejectedSample> rejected;   // samples the solver did not use, with the reason
  // Closed-loop: single observations it did not use in samples it kept (the point-level
  // screening), with the statistic of their last removal.
  std::vector<ScreenedPoint> rejected_points;
  std::vector<std::string> warnings;      // e.g. "Andreff is weak with few poses"
  int iterations = 0;                     // 0 for closed-form methods
  double elapsed_s = 0.0;
  // Covariance of the camera mount (methods that compute one: reprojection, yang2025, method-b,
  // closed-loop, robot-world).
  MountUncertainty uncertainty;
  // Covariance of the target mount, for the methods that estimate it with its own 1-sigma
  // (robot-world).
  MountUncertainty target_uncertainty;
  // Per family: set by the methods of that family (has_value()), empty otherwise.
  PerMethod<FixedPointDiagnostics> fixed_point;  // yang2025, method-b, closed-loop
  PerMethod<ReprojectionDiagnostics> reprojection;
  PerMethod<RobotWorldDiagnostics> robot_world;

  // True when status is kConverged or kMaxIterations; then the transforms are finite rotations.
  bool usable() const;
  // The camera mount for this setup: flange_from_cam (eye-in-hand) or base_from_cam.
  const Pose& camera_mount() const;
  // The target mount for this setup: base_from_target (eye-in-hand) or flange_from_target.
  const Pose& target_mount() const;
};

}  // namespace handeye
