// The robot-world AX = ZB method's own options and diagnostics (docs/METHOD_ROBOT_WORLD.md):
// RobotWorldOptions (SolverOptions::robot_world) and RobotWorldDiagnostics
// (HandEyeResult::robot_world).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace handeye {

struct RobotWorldOptions {
  // Levenberg-Marquardt per weighting: iteration limit; converged when the largest rotation step
  // is below step_tolerance rad and the largest translation step below step_tolerance times the
  // RMS camera-to-target distance, or the cost stops decreasing (relative 1e-15). 50 iterations
  // are several times what the closed-form start needs on every scene of the tests.
  int max_iterations = 50;
  double step_tolerance = 1e-12;
  // Noise estimation: refits under the re-estimated sigma_r, sigma_t until neither variance
  // changes by more than noise_tolerance (relative), at most max_noise_iterations. The levels
  // settle in 3 to 5 refits; 1e-6 is far below their own sampling error.
  int max_noise_iterations = 20;
  double noise_tolerance = 1e-6;
  // Known target-pose noise levels (1-sigma per axis, both > 0, the translation level the same on
  // every camera axis) instead of the estimate; 0: estimated from the residuals.
  double rotation_sigma_rad = 0.0;
  double translation_sigma_m = 0.0;
  bool IsValid(std::string* why) const;
};

// One station's residual under the AX = ZB model at the optimum (the fit's own residual, beside
// the common one of HandEyeResult::residuals): |Log(R_C*^T R_C)| and |t_C - t_C*|.
struct RobotWorldResidual {
  std::string id;
  double rotation_deg = 0.0;
  double translation_m = 0.0;
};

// HandEyeResult::robot_world: what the `robot-world` method reports beyond the common core.
struct RobotWorldDiagnostics {
  // The target-pose noise levels the fit used (estimated, or given), 1-sigma per axis; the
  // translation level per camera axis (x, y, z; all equal when not per axis) and its RMS.
  double rotation_sigma_rad = 0.0;
  double translation_sigma_m = 0.0;
  std::array<double, 3> translation_axis_sigma_m = {0.0, 0.0, 0.0};
  bool translation_per_axis = false;
  bool noise_estimated = true;
  int noise_refits = 0;
  bool converged = false;
  int dof = 0;  // 6 n - 12
  std::vector<RobotWorldResidual> residuals;  // input order
};

}  // namespace handeye
