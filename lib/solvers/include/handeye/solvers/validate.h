// Checks done before any solver runs, shared by every method (DESIGN.md: detect degenerate motion
// before solving and report it as such; never hand OpenCV input it turns into NaN or identity).
#pragma once

#include <string>
#include <vector>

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

// The robot pose as the solvers see it: base_from_flange for eye-in-hand, flange_from_base for
// eye-to-hand (the documented input transformation).
Pose WorldFromHand(const PoseSample& sample, Setup setup);

// Fills result.status, camera and target mounts, and per-sample residuals from a hand_from_cam
// estimate (the common residual definition). Guards the result: a non-finite or non-rotation
// estimate becomes kNumericalFailure with a message. `status` is the solver's own verdict.
void FinishResult(const std::vector<PoseSample>& samples, const Pose& hand_from_cam,
                  SolveStatus status, const std::string& message, const SolverOptions& options,
                  HandEyeResult* result);

}  // namespace handeye
