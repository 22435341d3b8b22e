// Is the data what it says it is? Scores every candidate reading of the robot pose values (each
// Euler sequence intrinsic or extrinsic, degrees or radians, rotation vector, quaternion order,
// row- or column-major, m or mm, inverted) and every pairing of robot and target poses shifted by
// -2..+2 samples, and says whether the declared reading is consistent with the target poses
// (docs/CLI.md "handeye check", docs/BRING_YOUR_OWN_ROBOT.md section 4 explains the output).
//
// Two stages (../shared/docs/CONVENTIONS.md):
//  1. the pair invariants, no solve: for every pair of samples (i, j) the robot motion
//     A_ij = T_i^-1 T_j (T = base_from_flange) and the camera motion B_ij = C_i C_j^-1
//     (C = cam_from_target) are conjugate (A X = X B), so their rotation angles are equal and so
//     are their screw pitches (translation along the screw axis). Medians over the pairs of
//     |angle(A) - angle(B)| and |pitch(A) - pitch(B)|.
//  2. for the readings that pass, a linear fit of X (Park-Martin, lib/solvers/linear.h) and its
//     own residual (the spread of the target in the world frame): an inverted robot or target
//     pose keeps both invariants exactly, only the fit shows it.
// Each residual is divided by the smallest value any candidate reaches (the measured noise of the
// data, floored); a candidate's score is the largest of these ratios, so the best reading scores
// about 1. Consistent: score <= consistent_ratio; clearly inconsistent: > inconsistent_ratio.
//
// What the data cannot tell, by construction:
//  - robot poses inverted and target poses inverted are the same candidate: T^-1 X C = W for all
//    samples exactly when T W C^-1 = X, so the data says whether one of the two is inverted,
//    never which (with target poses from images, the robot's);
//  - both inverted fit as well as neither (it swaps the hand-eye transform and the target pose);
//  - robot poses inverted is the same data as the other setup (eye-in-hand vs eye-to-hand);
//  - readings that give the same poses for these samples (every rotation about one axis makes
//    several Euler orders equal; pure rotations about the flange make m and mm equal) are
//    reported as ambiguous, not ranked.
// Eye-to-hand uses flange_from_base in A_ij; the invariants are the same, the fit differs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/pose_reading.h"
#include "handeye/geometry/setup.h"

namespace handeye::evaluation {

struct CheckSample {
  std::string id;
  std::vector<double> robot_values;    // as written in the robot pose file
  std::optional<Pose> cam_from_target; // as declared (or detected); none: not in any pair
};

struct ConventionCheckInput {
  Setup setup = Setup::kEyeInHand;
  PoseReading declared;             // how the robot values are declared to read
  std::vector<CheckSample> samples; // in sample order: a shifted pairing pairs by position
  // True when the target poses come from the tool itself (images, point sets): their direction is
  // then certain, and an inversion found is the robot's.
  bool target_direction_known = false;
  std::string target_source;        // "images", "pose_cPo files", ...
};

struct ConventionCheckOptions {
  // Pairings tried: robot sample k with the target pose of sample k + s, |s| <= max_shift.
  int max_shift = 2;
  // Pairs used by the invariants: every pair up to this many, else an even subsample.
  int max_pairs = 3000;
  // The fit of X (stage 2, all pairs) uses every sample up to this many, else an even subsample of
  // this many: its residual is a median, which a few hundred samples measure well.
  int max_fit_samples = 500;
  // The pitch test uses pairs whose rotation is in [min, max]: below, the screw axis (and so the
  // pitch) is dominated by noise; near 180 deg its sign is arbitrary.
  double min_pitch_angle_deg = 10.0;
  double max_pitch_angle_deg = 170.0;
  // Score thresholds, in units of the measured noise. In the 1000-trial Monte Carlo of
  // tools/bench (docs/BRING_YOUR_OWN_ROBOT.md section 5) the true reading scores 1.0 in every
  // trial and no wrong declaration scores below 53; on the real recordings the runner-up of the
  // declared reading scores 6 (visp-franka-d435-2025: mm for m, a recording with 5 mm of noise)
  // to 65.
  // Consistent up to 3; clearly inconsistent above 5, between them and the wrong readings.
  double consistent_ratio = 3.0;
  double inconsistent_ratio = 5.0;
  // Floors of the measured noise: no exported pose is more precise, and noise-free data would
  // otherwise make rounding differences look inconsistent.
  double min_angle_noise_deg = 1e-3;
  double min_pitch_noise_m = 1e-6;
  double min_fit_rotation_deg = 1e-3;
  double min_fit_translation_m = 1e-6;
  // A pair is consistent when both of its residuals are within this many sigma (sigma = 1.4826
  // times the median residual of the best reading).
  double pair_sigma = 3.0;
};

struct CandidateScore {
  PoseReading robot;  // robot.inverted: relative to the values (see the header comment)
  int shift = 0;
  bool declared = false;  // the declared reading and pairing
  std::string label;      // "euler intrinsic ZYX, deg, mm" (+ ", pairs shifted by +1")
  bool readable = true;
  std::string unreadable;  // why some sample's values are no pose under this reading
  int pairs = 0;            // pairs of the angle test
  int pitch_pairs = 0;      // pairs of the pitch test
  int consistent_pairs = 0; // pairs within pair_sigma on both tests
  double angle_residual_deg = -1;  // median |angle(A) - angle(B)|; -1: no pair
  double pitch_residual_m = -1;    // median |pitch(A) - pitch(B)|; -1: no pitch pair
  bool fitted = false;
  std::string fit_message;           // why there is no fit (not passed stage 1, degenerate motion)
  double fit_translation_m = -1;     // median target spread of the fit (common residual)
  double fit_rotation_deg = -1;
  double score = 0.0;                // largest residual / noise ratio
};

enum class CheckVerdict {
  kConsistent,    // the declared reading is the only consistent one
  kAmbiguous,     // the declared reading is consistent, and so are others the data cannot tell apart
  kDoubtful,      // the declared reading is neither clearly consistent nor clearly inconsistent
  kInconsistent,  // the declared reading is clearly inconsistent and another is consistent
  kNotCheckable,  // too few samples with a target pose, or no target poses
};
const char* ToString(CheckVerdict verdict);

// Rotation excitation of the camera motions B_ij (camera frame): what the data lacks.
struct Excitation {
  int pairs = 0;
  double median_angle_deg = 0.0, max_angle_deg = 0.0;
  // RMS of the rotation vectors' components about the camera's x, y, z axes, degrees.
  Eigen::Vector3d rms_about_axis_deg = Eigen::Vector3d::Zero();
  // Principal rotation RMS (largest first) and the camera-frame direction of the weakest.
  Eigen::Vector3d principal_rms_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d weakest_direction = Eigen::Vector3d::Zero();
  bool every_axis = false;   // the weakest principal rotation is large enough
  std::string advice;        // one sentence a user can act on
};

struct ConventionCheckResult {
  CheckVerdict verdict = CheckVerdict::kNotCheckable;
  std::string message;                  // one paragraph
  std::vector<CandidateScore> ranked;   // best first (readable candidates, then unreadable)
  int declared_index = -1;              // into ranked
  int samples = 0;                      // samples with a target pose
  double margin = 0.0;                  // runner-up score / best score
  // The measured noise: the smallest residual over the candidates (before the floors).
  double angle_noise_deg = 0.0, pitch_noise_m = 0.0, fit_translation_noise_m = 0.0, fit_rotation_noise_deg = 0.0;
  std::vector<std::string> cannot_tell;  // what these data cannot distinguish
  Excitation excitation;
  ConventionCheckOptions options;
  const CandidateScore* best() const { return ranked.empty() ? nullptr : &ranked.front(); }
  const CandidateScore* declared() const { return declared_index < 0 ? nullptr : &ranked[static_cast<std::size_t>(declared_index)]; }
  bool Consistent(const CandidateScore& c) const { return c.readable && c.score <= options.consistent_ratio; }
};

// The readings tried for values that `declared` reads (same value count): for 6 values every
// rotation vector and Euler reading in rad and deg, for 7 both quaternion orders, for 12 or 16
// both matrix orders; each in m and mm, direct and inverted. `declared` is among them.
std::vector<PoseReading> CandidateReadings(const PoseReading& declared);

ConventionCheckResult CheckConventions(const ConventionCheckInput& input, const ConventionCheckOptions& options = {});

// The excitation of the camera motions of `cam_from_target` (unpaired entries skipped), over every
// pair of them up to `max_pairs` pairs, else over an even subsample of that many.
Excitation MeasureExcitation(const std::vector<std::optional<Pose>>& cam_from_target, Setup setup,
                             int max_pairs = ConventionCheckOptions().max_pairs);

}  // namespace handeye::evaluation
