// The reprojection method's own options and diagnostics (docs/METHOD_REPROJECTION.md):
// ReprojectionOptions (SolverOptions::reprojection) and ReprojectionDiagnostics
// (HandEyeResult::reprojection).
#pragma once

#include <string>

namespace handeye {

// Robust loss of the reprojection method on each corner's pixel error e (a 2-vector):
// kNone rho = |e|^2, kHuber rho = |e|^2 for |e| <= s else 2 s |e| - s^2, kCauchy rho = s^2
// log(1 + |e|^2 / s^2), s = loss_scale_px.
enum class RobustLoss { kNone, kHuber, kCauchy };
const char* ToString(RobustLoss loss);
bool ParseRobustLoss(const std::string& name, RobustLoss* loss);

// The covariance of the robot's pose error in the reprojection method (docs/METHOD_REPROJECTION.md,
// "Robot pose noise"): one rotation and one translation level (isotropic), one level per axis,
// or a full 6x6 covariance (rotation-translation correlations included).
enum class RobotNoiseModel { kIsotropic, kPerAxis, kFullCovariance };
// The frame of the correction of a robot pose: the hand (world_from_hand * D: an error of the
// flange pose about the flange) or the world (D * world_from_hand: about the world origin).
enum class RobotNoiseFrame { kHand, kWorld };
const char* ToString(RobotNoiseModel model);
const char* ToString(RobotNoiseFrame frame);

struct ReprojectionOptions {
  // Maximum likelihood under Gaussian pixel noise (no robust loss) by default: the Cramer-Rao
  // bound holds for it.
  RobustLoss loss = RobustLoss::kNone;
  // Scale of the robust loss, pixels. 1 px is about 3 sigma of a subpixel corner detector.
  double loss_scale_px = 1.0;
  // Also refine fx, fy, cx, cy, k1, k2 (the robot poses make them observable); the others are held.
  bool refine_intrinsics = false;
  // Model the robot's pose error too (docs/METHOD_REPROJECTION.md, "Robot pose noise"): every
  // station's pose gets a small correction with a zero-mean Gaussian prior, isotropic in rotation
  // (sigma_r) and in translation (sigma_t); sigma_r, sigma_t and the pixel sigma are estimated
  // from the data. Off: the robot poses are taken as exact (pixel noise only).
  bool robot_noise = true;
  RobotNoiseModel robot_noise_model = RobotNoiseModel::kIsotropic;
  RobotNoiseFrame robot_noise_frame = RobotNoiseFrame::kHand;
  // A known robot accuracy (1-sigma per axis, rotation in rad, translation in m) instead of the
  // estimated level; 0 = estimated from the data. Isotropic and per-axis models only.
  double robot_rotation_sigma_rad = 0.0;
  double robot_translation_sigma_m = 0.0;
  // The refits also stop once X moved by less than this fraction of its 1-sigma (Mahalanobis)
  // between two refits; 0: only the variance tolerance below stops them.
  double settle_fraction = 1e-2;
  // Estimation of the three noise levels: at most this many refits, stopped when none of the
  // three variances changes by more than the relative tolerance.
  int max_noise_iterations = 30;
  double noise_tolerance = 1e-3;
  // Levenberg-Marquardt: iteration limit, and the relative step below which it has converged.
  int max_iterations = 100;
  double step_tolerance = 1e-12;
  bool IsValid(std::string* why) const;
};

// HandEyeResult::reprojection: what the reprojection method reports beyond the common core.
struct ReprojectionDiagnostics {
  // RMS reprojection error over every corner at the optimum, pixels.
  double rms_px = 0.0;
  int corners = 0;
  // With the robot pose noise modelled: the estimated levels (pixel 1-sigma; the robot's per-axis
  // RMS rotation and translation), the refits of the empirical-Bayes loop and whether it settled.
  bool robot_noise = false;
  double pixel_sigma_px = 0.0;
  double robot_rotation_sigma_rad = 0.0;
  double robot_translation_sigma_m = 0.0;
  int noise_refits = 0;
  bool noise_converged = false;
};

}  // namespace handeye
