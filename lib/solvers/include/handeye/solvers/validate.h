// Checks done before any solver runs, shared by every method (DESIGN.md: detect degenerate motion
// before solving and report it as such; never hand OpenCV input it turns into NaN or identity).
#pragma once

#include <string>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/types.h"

namespace handeye {

struct InputCheck {
  SolveStatus status = SolveStatus::kConverged;  // kConverged = fine, else the failure
  std::string message;
  bool ok() const { return status == SolveStatus::kConverged; }
};

// kInvalidInput: fewer than min_samples, duplicate or empty ids, a non-finite entry, a
// non-orthonormal rotation (message names the sample id and which pose).
// kDegenerate: fewer than two motions that rotate by min_motion_rotation_deg, or all motion
// rotation axes parallel within min_axis_angle_deg.
InputCheck CheckSamples(const std::vector<PoseSample>& samples, const SolverOptions& options);

// Starts a solver's result: the method name, the setup, and a failed input check copied into it.
// Returns false when the check failed; the caller then returns `*result` as it is.
bool BeginResult(const std::string& method, const InputCheck& check, Setup setup,
                 HandEyeResult* result);

// The robot pose as the solvers see it: base_from_flange for eye-in-hand, flange_from_base for
// eye-to-hand (the documented input transformation).
Pose WorldFromHand(const PoseSample& sample, Setup setup);

// Fills result.status, camera and target mounts, and per-sample residuals from a hand_from_cam
// estimate (the common residual definition). Guards the result: a non-finite or non-rotation
// estimate becomes kNumericalFailure with a message. `status` is the solver's own verdict.
void FinishResult(const std::vector<PoseSample>& samples, const Pose& hand_from_cam,
                  SolveStatus status, const std::string& message, const SolverOptions& options,
                  HandEyeResult* result);

// The same checks for fixed-point samples (seed 000). kInvalidInput, naming the sample: invalid
// options (SolverOptions or its fixed_point part), fewer than min_samples, empty or duplicate ids,
// a non-finite or non-orthonormal robot pose (or cam_from_target when given), a sample with no
// point, a point id twice in one sample, a non-finite point or one with depth z <= 0.
// kDegenerate: the robot motions, as in CheckSamples.
InputCheck CheckPointSamples(const std::vector<FixedPointSample>& samples,
                             const SolverOptions& options);

Pose WorldFromHand(const FixedPointSample& sample, Setup setup);

// FinishResult for the fixed-point methods. The common residual of a fixed-point sample
// (docs/METHODS.md): each of its points predicted in the world frame (eye-in-hand: base),
// world_from_hand_i * hand_from_cam * p_in_cam, against the mean of that point id over the accepted
// samples; translation_m is the RMS of these distances over the sample's points, rotation_deg = 0.
// One residual per accepted sample, in the order of `accepted` (indices into `samples`). The target
// mount is the mean of the lowest point id with an identity rotation (the rotation of the target is
// not estimated; for a chessboard, corner 0 is the target origin). Same guard as FinishResult.
void FinishFixedPointResult(const std::vector<FixedPointSample>& samples,
                            const std::vector<std::size_t>& accepted, const Pose& hand_from_cam,
                            SolveStatus status, const std::string& message,
                            const SolverOptions& options, HandEyeResult* result);

// The guard at the single point where results leave the library: every solve function of the
// registry (Methods()) runs through it, so no method can bypass it. `sample_count` and `input_ids`
// describe what the solver was given. A usable result must carry a camera and a target mount that
// are finite rigid transforms (rotation within 1e-6), a camera mount that is not the untouched
// identity, the setup it was asked for, and residuals as FinishResult / FinishFixedPointResult
// build them: one per accepted sample, each id from the input, finite and non-negative, with
// residuals + rejected = samples. A result that is not usable must say why (non-empty message).
// A failing result becomes kNumericalFailure, its mounts are reset to identity, and the message
// says what was wrong and what the solver had reported.
void GuardResult(const std::string& method, Setup setup, const std::vector<std::string>& input_ids,
                 HandEyeResult* result);

}  // namespace handeye
