// The list of methods `handeye calibrate --method` accepts, with the input each needs.
// An unknown name is an error, never a silent default.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "handeye/geometry/corner_types.h"
#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/types.h"

namespace handeye {

// What a method consumes: target poses (AX = XB methods), fixed-point observations, or the
// detected corner pixels of every image with the board model and intrinsics (reprojection).
enum class MethodInput { kTargetPoses, kFixedPoints, kCorners };

struct MethodInfo {
  std::string name;         // --method NAME
  std::string description;  // one line: who, what, reference
  std::string needs;        // inputs: e.g. "robot poses + target poses (cam_from_target)"
  std::string notes;        // caveats a user should know
  MethodInput input = MethodInput::kTargetPoses;
  // The method needs cam_from_target in every sample (every AX = XB method, and Method A).
  bool needs_target_poses = false;
  // Exactly one of solve, solve_points, solve_corners is set, by `input`.
  std::function<HandEyeResult(const std::vector<PoseSample>&, const SolverOptions&)> solve;
  std::function<HandEyeResult(const std::vector<FixedPointSample>&, const SolverOptions&)> solve_points;
  std::function<HandEyeResult(const CornerDataset&, const SolverOptions&)> solve_corners;
  // The method needs a planned motion set (seed 002 grid: pure translations and rotations about the
  // flange origin); `--method all` leaves it out, since random stations never fit it.
  bool needs_plan = false;
  // What uncertainty the method reports (HandEyeResult::uncertainty, and point_uncertainty for the
  // fixed-point methods), one line for `handeye methods`; empty: none (uncertainty.available stays
  // false and the report prints "n/a").
  std::string uncertainty = {};
  // The method estimates the target mount as an unknown of its own (the AX = ZB methods) rather
  // than as the consensus of the per-sample predictions: `handeye calibrate` writes it as a file
  // next to the camera mount's (fMo.yaml eye-in-hand, eMo.yaml eye-to-hand).
  bool estimates_target_mount = false;
  // Invariances the method has exactly on noise-free data but only to within the noise on noisy
  // data, by its formulation (tests/solvers/properties_test.cpp holds these methods to the
  // measured size written there and every other method to the exact property; docs/METHODS.md):
  //   depends_on_length_unit  rotation and translation are fitted in one least-squares problem,
  //                           so the length unit sets their relative weight;
  //   depends_on_base_frame   the translation equations carry the base frame's offset as a lever
  //                           arm of the rotation error, so a change of base frame moves the
  //                           answer.
  bool depends_on_length_unit = false;
  bool depends_on_base_frame = false;
};

// Every entry's solve function is wrapped by GuardedMethod.
const std::vector<MethodInfo>& Methods();
// `method` with its solve function wrapped: an exception thrown by the solver becomes
// kNumericalFailure with its message, and the result passes GuardResult (validate.h). Exposed so
// that tests can wrap a deliberately broken solver.
MethodInfo GuardedMethod(MethodInfo method);
// nullptr when no method has that name.
const MethodInfo* FindMethod(const std::string& name);

}  // namespace handeye
