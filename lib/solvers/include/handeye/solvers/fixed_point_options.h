// The fixed-point methods' own options and diagnostics (seed 000; docs/METHOD_YANG2025.md):
// FixedPointOptions (SolverOptions::fixed_point) and FixedPointDiagnostics
// (HandEyeResult::fixed_point), used by yang2025, method-b and closed-loop.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "handeye/solvers/closed_loop_screening.h"
#include "handeye/solvers/result.h"

namespace handeye {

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

// The rule of an outlier screening: the paper's per-axis Z-scores (seed 000 eq. 16-20, yang2025)
// or closed-loop's leave-one-out chi-square.
enum class ScreeningRule { kZScore, kChiSquare };
const char* ToString(ScreeningRule rule);  // "z-score", "chi-square"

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
  ScreeningRule rule = ScreeningRule::kZScore;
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

// Closed-loop's check of its point noise model against the residuals (docs/METHOD_YANG2025.md
// section 11) is three tests, in this order.
//
// 1. The noise levels. The three levels of FixedPointOptions (depth, pixel, isotropic) are fitted
// by maximum likelihood to the residuals of the accepted samples and compared, by a
// likelihood-ratio test, with the configured levels times one common scale. When the configured
// proportions are rejected, closed-loop weights, screens and reports with a weighting chosen by
// test 3.
struct NoiseLevelTest {
  bool tested = false;     // false: not run (FixedPointOptions::estimate_noise_model off, too few dof)
  bool estimated = false;  // true: the configured levels were rejected and replaced
  std::string message = "not tested";  // what the three tests found, for the report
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
};

// 2. An error shared by a sample's points (one depth frame, one robot pose) that no per-point
// weighting models, in the sample means of the residuals at the fitted levels: the sum over
// samples of rbar_i^T V_i^-1 rbar_i, V_i the covariance of the mean residual under the fitted
// per-point levels (leverage of the fit included), against its chi-square quantile with 3 dof per
// sample at FixedPointOptions::noise_model_false_alarm. Run when test 1 rejects.
struct SharedErrorTest {
  bool tested = false;
  bool detected = false;
  double statistic = 0.0;
  int dof = 0;
  double threshold = 0.0;
};

// The weightings closed-loop can end with: the configured levels, the three levels fitted to the
// residuals, or equal weights with one level.
enum class NoiseWeighting { kConfigured, kFitted, kIsotropic };
const char* ToString(NoiseWeighting weighting);  // "configured", "fitted", "isotropic"

// 3. The weighting, when test 1 rejects: the fitted levels or equal weights, by the 5-fold
// prediction error on the accepted samples. With a shared error detected (test 2) neither
// candidate models the data and the lower 5-fold error decides (`threshold` 0); otherwise the
// fitted levels are kept unless equal weights beat them by FixedPointOptions::noise_weighting_z
// standard errors of the paired per-sample difference (`z`: that difference over its standard
// error, positive when the fitted levels predict worse).
struct WeightingChoice {
  NoiseWeighting weighting = NoiseWeighting::kConfigured;
  double z = 0.0;
  double threshold = 0.0;  // the z above which equal weights were chosen
  // Weighting and 5-fold mean error in metres, in the order tried.
  std::vector<std::pair<NoiseWeighting, double>> candidates;
};

// HandEyeResult::fixed_point: what the fixed-point methods report beyond the common core.
struct FixedPointDiagnostics {
  // The outlier screening, every iteration in order (yang2025, closed-loop; empty for method-b).
  std::vector<ScreeningIteration> screening;
  // Closed-loop's three tests of its point noise model (not tested for the others).
  NoiseLevelTest noise_levels;
  SharedErrorTest shared_error;
  WeightingChoice weighting;
  // The 1-sigma of every fixed point, by point id (empty when the uncertainty is not available).
  std::vector<PointUncertainty> point_uncertainty;
};

}  // namespace handeye
