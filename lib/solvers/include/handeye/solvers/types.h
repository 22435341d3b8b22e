// Common input and result types of every hand-eye solver. Frames: docs/FRAMES.md.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"
#include "handeye/solvers/closed_loop_screening.h"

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

// One sample as an outlier screening saw it in one iteration (fixed-point methods, seed 000
// section 3 / Fig. 6, docs/METHOD_YANG2025.md).
struct ScreeningSample {
  std::string id;
  // P_B: the sample's first observed point predicted in the world frame (eye-in-hand: base) by the
  // hand-eye estimate this iteration tested, metres.
  Eigen::Vector3d p_in_base = Eigen::Vector3d::Zero();
  // Per-axis Z-scores of P_B (rule "z-score"); zero for other rules.
  Eigen::Vector3d z_score = Eigen::Vector3d::Zero();
  // The rule's test statistic: max |Z| over axes and points ("z-score"), or the noise-weighted
  // predictive chi-square of the sample ("chi-square").
  double statistic = 0.0;
  // Degrees of freedom of the chi-square (3 per point); 0 for "z-score".
  int dof = 0;
  // Threshold the statistic is compared with (3 for the paper's rule; the chi-square quantile).
  double threshold = 0.0;
  bool accepted = true;  // in the fit this iteration tested
};

// One iteration of an outlier screening: every sample's statistic, and what changed.
struct ScreeningIteration {
  std::string rule;  // "z-score" (seed 000 eq. 16-20) or "chi-square" (closed-loop)
  std::vector<ScreeningSample> samples;
  // "z-score": max - min of the z coordinate of P_B over the accepted samples (the paper's 2 mm
  // criterion, largest over point ids), metres. 0 for other rules.
  double z_range_m = 0.0;
  std::vector<RejectedSample> removed;   // removed at this iteration, with why
  std::vector<std::string> readmitted;   // earlier removals accepted again at this iteration
  // "chi-square" with samples of three points or more: the point-level test of this iteration
  // (each sample's statistic above leaves out the points it flags; an iteration that removes a
  // sample changes no observation). The threshold of every observation, how many were tested,
  // and the observations removed and re-admitted.
  double point_threshold = 0.0;
  int points_tested = 0;
  std::vector<ScreenedPoint> removed_points;
  std::vector<ScreenedPoint> readmitted_points;
};

// 1-sigma uncertainty of the camera mount (docs/METHOD_REPROJECTION.md, "Uncertainty"): the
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

// Closed-loop's check of its point noise model against the residuals (docs/METHOD_YANG2025.md
// section 11). The three levels of FixedPointOptions (depth, pixel, isotropic) are fitted by
// maximum likelihood to the residuals of the accepted samples and compared, by a likelihood-ratio
// test, with the configured levels times one common scale. When the configured proportions are
// rejected, closed-loop weights, screens and reports with the fitted levels.
struct PointNoiseModelCheck {
  bool tested = false;     // false: not run (FixedPointOptions::estimate_noise_model off, too few dof)
  bool estimated = false;  // true: the fitted levels replaced the configured ones
  std::string message = "not tested";
  // 2 (log L of the fitted levels - log L of the configured ones, best common scale): chi-square
  // with 2 dof when the configured proportions hold; `threshold` its quantile at
  // FixedPointOptions::noise_model_false_alarm.
  double lr_statistic = 0.0;
  double threshold = 0.0;
  // The configured levels' best common scale (1: the configuration fits), and the fitted levels,
  // corrected for the leverage of the fitted parameters (REML's correction to first order).
  double configured_scale = 0.0;
  double depth_sigma_at_1m_m = 0.0;
  double pixel_sigma_px = 0.0;
  double isotropic_sigma_m = 0.0;
  int residuals = 0;  // 3 per point observation of the accepted samples
  // When the configured proportions are rejected, the weighting closed-loop used: "fitted" (the
  // levels above) or "isotropic" (equal weights, one level), the second only when its 5-fold
  // prediction error on the accepted samples is lower than the fitted levels' by more than two
  // standard errors of the paired per-sample difference (`weighting_z`: that difference over its
  // standard error, positive when the fitted levels predict worse). `candidates`: weighting and
  // 5-fold mean error in metres, in the order tried. "configured" when the test does not reject.
  std::string weighting = "configured";
  double weighting_z = 0.0;
  std::vector<std::pair<std::string, double>> candidates;
  // Whether the sample means of the residuals, at the fitted levels, hold an error shared by a
  // sample's points (one depth frame, one robot pose) that no per-point weighting models: the sum
  // over samples of rbar_i^T V_i^-1 rbar_i, V_i the covariance of the mean residual under the
  // fitted per-point levels (leverage of the fit included), against its chi-square quantile with 3
  // dof per sample at FixedPointOptions::noise_model_false_alarm. When it is detected neither
  // candidate models the data and the lower 5-fold error decides (`weighting_threshold` 0);
  // otherwise the fitted levels are a model of the data and are kept unless equal weights beat
  // them by FixedPointOptions::noise_weighting_z standard errors.
  bool shared_error_tested = false;
  bool shared_error_detected = false;
  double shared_error_statistic = 0.0;
  int shared_error_dof = 0;
  double shared_error_threshold = 0.0;
  double weighting_threshold = 0.0;  // the z above which equal weights were chosen
};

// 1-sigma uncertainty of one fixed point in the world frame (eye-in-hand: base; seed 000's P_B),
// from the same covariance as MountUncertainty (the point block of sigma^2 (J^T J)^-1, the noise
// level estimated from the residuals). Fixed-point methods only.
struct PointUncertainty {
  int point_id = 0;
  Eigen::Vector3d p_in_world_m = Eigen::Vector3d::Zero();  // the estimate
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();    // square metres, world frame
  double sigma_m = 0.0;                                    // sqrt(trace): expected RMS error
  Eigen::Vector3d axis_sigma_m = Eigen::Vector3d::Zero();  // sqrt of the diagonal, per axis
};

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
  // Fixed-point methods with an outlier screening: every iteration, in order (empty otherwise).
  std::vector<ScreeningIteration> screening;
  // Covariance of the camera mount (methods that compute one: reprojection, yang2025, method-b,
  // closed-loop).
  MountUncertainty uncertainty;
  // Closed-loop: the test of its point noise model against the residuals (not tested otherwise).
  PointNoiseModelCheck noise_model;
  // Fixed-point methods (yang2025, method-b, closed-loop): the 1-sigma of every fixed point, by
  // point id (empty when uncertainty.available is false).
  std::vector<PointUncertainty> point_uncertainty;
  // Reprojection method: RMS reprojection error over every corner at the optimum, pixels (0 when
  // not computed).
  double reprojection_rms_px = 0.0;

  // True when status is kConverged or kMaxIterations; then the transforms are finite rotations.
  bool usable() const;
  // The camera mount for this setup: flange_from_cam (eye-in-hand) or base_from_cam.
  const Pose& camera_mount() const;
  // The target mount for this setup: base_from_target (eye-in-hand) or flange_from_target.
  const Pose& target_mount() const;
};

// Options of the fixed-point methods (seed 000; docs/METHOD_YANG2025.md). The noise model of one
// measured point p_in_cam = (x, y, z), deprojected from a pixel (u, v) with a measured depth z
// (seed 000 eq. 2), is, to first order,
//   Sigma = sigma_z^2 d d^T + sigma_l^2 (e_x e_x^T + e_y e_y^T) + floor^2 I,
//   sigma_z = depth_sigma_at_1m_m * z^2 (z in metres), d = p_in_cam / z,
//   sigma_l = pixel_sigma_px * z / focal_px,
// in the camera frame. The closed-loop method weights by Sigma^-1 and tests each sample with it.
struct FixedPointOptions {
  // Depth noise (1 sigma) at 1 m; stereo depth error grows with the range squared. 0.01 m is
  // 2.5 mm at 0.5 m, a D405 after averaging 5 frames (sim::Yang2025Options::depth_noise_fraction).
  double depth_sigma_at_1m_m = 0.01;
  // Corner detection noise (1 sigma per pixel coordinate) and the focal length that turns it into
  // metres at depth z (fx; the D405 colour stream at 1280x720 has about 650 px).
  double pixel_sigma_px = 0.3;
  double focal_px = 650.0;
  // Added isotropically so Sigma stays invertible when a sigma above is zero, metres.
  double sigma_floor_m = 1e-6;

  // Paper's screening (yang2025): |Z| above this is an outlier (seed 000 section 3, step 2).
  double zscore_threshold = 3.0;
  // Paper's stop criterion (step 4): iterate while max - min of z of P_B exceeds this, metres.
  double z_range_m = 0.002;
  // Closed-loop screening: a good sample is removed with this probability (chi-square false alarm
  // rate per sample). 1e-3 over 20 samples removes 0.02 good samples per calibration.
  double outlier_false_alarm = 1e-3;
  // Closed-loop: a sample above its chi-square threshold is removed only when its statistic (per
  // dof) is also this many robust sigmas (1.4826 MAD) above the median of the samples in the fit
  // (Iglewicz and Hoaglin's 3.5), so that a noise the model underestimates for every sample does
  // not remove half of them. 0: the chi-square test alone.
  double sample_robust_z = 3.5;
  // Closed-loop, samples of three points or more: each observation is tested first, by its
  // deletion chi-square (3 dof) against the chi-square quantile at outlier_false_alarm divided by
  // the number of observations (Bonferroni: a calibration removes a good observation with about
  // that probability). An observation above it is removed alone only when its statistic is also
  // this many robust sigmas above the median of its own sample's points (a wrong depth or pixel
  // stands out from the sample's other points; a wrong pose moves them all, and the sample test
  // removes the sample), and only while fewer than half of the sample's points are removed. 0:
  // the chi-square test alone. screen_points false: the sample test alone.
  bool screen_points = true;
  double point_robust_z = 3.5;
  // Upper bound on screening iterations (each removes at most one sample in closed-loop, or
  // observations only).
  int max_screening_iterations = 20;
  // Levenberg-Marquardt refinement: iteration limit and relative step tolerance.
  int max_lm_iterations = 100;
  double lm_step_tolerance = 1e-13;
  // The 1-sigma of the fixed-point methods: true models an error shared by all points of a sample
  // (one PnP pose, one depth frame) on top of the per-point noise, both estimated from the
  // residuals (docs/METHOD_YANG2025.md section 9; closed-loop: the per-point part in units of its
  // noise model); false treats every point as independent (sigma^2 (J^T J)^-1, which overstates
  // the information up to the points per sample when their errors are shared; kept to compare).
  bool shared_sample_error = true;
  // Closed-loop: fit the three noise levels above to the residuals of the accepted samples (maximum
  // likelihood) and use them instead when a likelihood-ratio test rejects the configured
  // proportions at this false-alarm rate (docs/METHOD_YANG2025.md section 11). Off: the configured
  // levels are used as given (only their common scale is estimated, as before).
  bool estimate_noise_model = true;
  double noise_model_false_alarm = 1e-3;
  // When the configured proportions are rejected and the residuals hold no detectable error shared
  // by a sample's points, equal weights replace the fitted levels only when they predict held-out
  // samples better by more than this many standard errors (paired 5-fold comparison; 0: whichever
  // is lower). With a shared error detected the lower one is taken (PointNoiseModelCheck).
  double noise_weighting_z = 2.0;
  bool IsValid(std::string* why) const;
};

// Which pairs of stations the motion-based linear solvers (tsai, park) use, and which they skip.
enum class MotionPairs {
  kAuto,         // kAll up to auto_all_max_samples samples, else kStarConsecutive (linear time)
  kConsecutive,  // (i, i+1): n-1 pairs
  kStar,         // (r, i) for every i != r, r the middle sample: n-1 pairs
  kStarConsecutive,  // the union of the two above: 2n-4 pairs, linear time
  kAll,          // every (i, j), i < j: n(n-1)/2 pairs (what OpenCV and ViSP use)
};
const char* ToString(MotionPairs pairs);
bool ParseMotionPairs(const std::string& name, MotionPairs* pairs);

struct MotionPairOptions {
  MotionPairs pairs = MotionPairs::kAuto;
  // kAuto uses every pair up to this many samples (19900 pairs, under a millisecond), beyond it the
  // linear-time star + consecutive set.
  int auto_all_max_samples = 200;
  // A pair whose robot motion rotates by less than this carries no rotation information and, in
  // Tsai's equations, amplifies noise (OpenCV PR #24897 skips such pairs since 4.10): skipped.
  double min_pair_rotation_deg = 2.0;
  // Tsai only: a pair rotating by more than 180 - this is skipped (Tsai's 2 sin(theta/2) axis
  // loses its sign there; OpenCV PR #24897 skips them as well).
  double max_pair_rotation_margin_deg = 2.0;
  bool IsValid(std::string* why) const;
};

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

// Options shared by every solver: input validation and degeneracy checks (done before solving).
struct SolverOptions {
  Setup setup = Setup::kEyeInHand;
  // Three stations give two independent motions, the minimum for a unique rotation.
  int min_samples = 3;
  // Rotations whose R^T R deviates from I by more than this are invalid input (a YAML pose with
  // six significant digits is orthonormal to ~1e-6, so 1e-5 leaves margin).
  double rotation_tolerance = 1e-5;
  // A relative motion must rotate by at least this much to carry rotation information;
  // below it, the hand-eye rotation is unobservable (OpenCV #24871).
  double min_motion_rotation_deg = 1.0;
  // Motion rotation axes must span at least this angle (degrees) of non-parallelism, else the
  // translation along the common axis is unobservable (Tsai-Lenz condition).
  double min_axis_angle_deg = 2.0;
  // OpenCV 4.6's Tsai, Horaud and Daniilidis return a wrong rotation (off by up to 180 deg, no
  // error) when the hand-eye rotation is near 180 deg, as for a camera looking down in eye-to-hand
  // (tests/solvers/baselines_test.cpp, OpenCvConditioning). With this on, the OpenCV adapter first
  // estimates the rotation with Park-Martin (log map, no singularity there); if that rotation
  // exceeds opencv_condition_min_angle_deg it rotates the camera frame by it (an exact change of
  // frame: cam' = R0 cam), lets OpenCV solve for X' = X R0^T near identity, and returns X = X' R0.
  // Below the threshold OpenCV runs as it comes, so each baseline keeps its own weighting (near
  // identity, Tsai's tan(theta/2) equations weigh like Horaud's quaternion fit).
  bool opencv_condition_rotation = true;
  // Tsai's parameters tan(theta/2) grow past 1.7 above 120 deg: the conditioning starts there.
  double opencv_condition_min_angle_deg = 120.0;
  // Used by the fixed-point methods only (MethodInput::kFixedPoints).
  FixedPointOptions fixed_point;
  // Used by the linear-time tsai and park methods (docs/METHODS.md, lib/solvers/linear.h).
  MotionPairOptions motion_pairs;
  // Used by the reprojection method only (MethodInput::kCorners).
  ReprojectionOptions reprojection;
  bool IsValid(std::string* why) const;
};

}  // namespace handeye
