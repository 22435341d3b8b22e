// Robot-world-hand-eye calibration, AX = ZB (docs/METHOD_ROBOT_WORLD.md): the camera mount X and
// the target mount W from every absolute pose once. With H_i = world_from_hand_i (eye-in-hand:
// base_from_flange; eye-to-hand: flange_from_base, WorldFromHand) and C_i = cam_from_target_i,
// every station satisfies H_i X C_i = W (A = H_i, Z = W, B = C_i^-1 in AX = ZB). Frames:
// docs/FRAMES.md; X = hand_from_cam, W = world_from_target as in HandEyeResult.
//
// Measurement model of the maximum-likelihood fit: the camera's target pose is the predicted one
// C_i* = X^-1 H_i^-1 W with an isotropic error in rotation and an error in translation with its
// own level along each camera axis (a PnP pose is less precise in depth than across),
//   R_Ci = R_Ci* Exp(n_r), n_r ~ N(0, sigma_r^2 I3);
//   t_Ci = t_Ci* + n_t,    n_t ~ N(0, diag(sigma_tx^2, sigma_ty^2, sigma_tz^2)) in the camera frame.
// The levels are unknown and estimated from the residuals (one translation level for all three
// axes below 10 stations, or when the levels are given). Everything here is O(n) in time and O(1) in extra memory beyond the
// per-station residuals: the closed form accumulates a 9x9 and a 6x6 system, every Gauss-Newton
// iteration a 12x12 one.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/solvers/robot_world_options.h"
#include "handeye/solvers/types.h"

namespace handeye {

using Matrix12d = Eigen::Matrix<double, 12, 12>;

// Closed-form start (Shah 2013's Kronecker formulation, accumulated instead of stacked): the
// rotations maximise sum_i tr(R_W^T R_Hi R_X R_Ci), i.e. vec(R_X) and vec(R_W) are the top right
// and left singular vectors of S = sum_i R_Ci^T (x) R_Hi (9x9), each projected onto SO(3); then
// R_W = proj(sum_i R_Hi R_X R_Ci) and the translations by linear least squares of
// R_Hi t_X - t_W = -(R_Hi R_X t_Ci + t_Hi) (6x6 normal equations). False with `why` when the top
// singular value of S is not separated from the next (rotations that do not determine X and W).
bool RobotWorldClosedForm(const std::vector<Pose>& world_from_hand,
                          const std::vector<Pose>& cam_from_target, Pose* hand_from_cam,
                          Pose* world_from_target, std::string* why);

struct RobotWorldFit {
  bool ok = false;          // false: the fit failed (`message` says why); the poses are the start
  bool converged = false;   // the last LM converged and the noise levels settled
  std::string message;
  Pose hand_from_cam = Pose::Identity();
  Pose world_from_target = Pose::Identity();
  // Covariance of (w, dt, v, ds): X = (R_X Exp(w), t_X + dt), W = (R_W Exp(v), t_W + ds), the
  // inverse of the Fisher information at the optimum under the estimated noise levels.
  Matrix12d covariance = Matrix12d::Zero();
  double rotation_sigma_rad = 0.0;   // estimated (or given) sigma_r per axis
  double translation_sigma_m = 0.0;  // RMS over the three axes of the translation levels
  // Translation level along the camera x, y, z (all equal when not per axis).
  Eigen::Vector3d translation_axis_sigma_m = Eigen::Vector3d::Zero();
  bool translation_per_axis = false;  // one level per camera axis (n >= 10, levels estimated)
  bool noise_estimated = true;
  int dof = 0;                       // 6 n - 12
  int iterations = 0;                // LM iterations over every refit
  int refits = 0;                    // noise-level refits
  // Per station, in input order: the residual (e_r, e_t) of the model at the optimum.
  std::vector<Eigen::Matrix<double, 6, 1>> residuals;
};

// The noise levels of a fit in words, e.g. "0.05 deg per axis and (0.4, 0.4, 0.9) mm along the
// camera x, y, z (estimated from the residuals)".
std::string RobotWorldNoiseText(const RobotWorldFit& fit);

// Maximum likelihood from (X, W) (the closed form, or any estimate near the optimum): LM on
// SE(3) x SE(3), the noise levels re-estimated between fits with the leverage correction
// sigma_r^2 = sum |e_r|^2 / (3 n - gamma_r), gamma_r = tr(F^-1 F_r) the parameters the rotation
// residuals determine (per camera axis sigma_tk^2 = sum e_tk^2 / (n - gamma_tk) likewise; the
// gammas sum to 12). Needs n >= 3.
RobotWorldFit FitRobotWorld(const std::vector<Pose>& world_from_hand,
                            const std::vector<Pose>& cam_from_target, const Pose& hand_from_cam,
                            const Pose& world_from_target, const RobotWorldOptions& options = {});

// The Fisher information of (w, dt, v, ds) under the model above at (X, W) with known sigma_r,
// sigma_t (the Cramer-Rao bound is its inverse at the truth).
Matrix12d RobotWorldInformation(const std::vector<Pose>& world_from_hand, const Pose& hand_from_cam,
                                const Pose& world_from_target, double rotation_sigma_rad,
                                double translation_sigma_m);

// The method `robot-world`: CheckSamples, the closed form, the maximum-likelihood fit under
// SolverOptions::robot_world; the result carries both mounts (camera mount X, target mount W from
// the fit, not the consensus) with their 1-sigma (uncertainty, target_uncertainty), the common
// per-sample residuals (FinishResult) and the fit's own (HandEyeResult::robot_world).
HandEyeResult SolveRobotWorld(const std::vector<PoseSample>& samples, const SolverOptions& options = {});

// OpenCV 4.6's cv::calibrateRobotWorldHandEye: Shah 2013 (Kronecker, rotation then translation)
// and Li 2010 (Kronecker and dual quaternions, simultaneous). OpenCV solves A X = Z B with
// A = cTw (cam_from_target), X = wTb, Z = cTg, B = gTb: our H_i^-1 for gTb, and X = inverse of
// its cTg (gripper2cam), W = inverse of its wTb (base2world). Both mounts are OpenCV's.
enum class OpenCvRobotWorldMethod { kShah, kLi };
HandEyeResult SolveOpenCvRobotWorld(const std::vector<PoseSample>& samples,
                                    OpenCvRobotWorldMethod method, const SolverOptions& options = {});

}  // namespace handeye
