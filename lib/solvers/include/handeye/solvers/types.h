// Common input and result types of every hand-eye solver. Frames: docs/FRAMES.md.
#pragma once

#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"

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
  std::vector<std::string> warnings;      // e.g. "Andreff is weak with few poses"
  int iterations = 0;                     // 0 for closed-form methods
  double elapsed_s = 0.0;

  // True when status is kConverged or kMaxIterations; then the transforms are finite rotations.
  bool usable() const;
  // The camera mount for this setup: flange_from_cam (eye-in-hand) or base_from_cam.
  const Pose& camera_mount() const;
  // The target mount for this setup: base_from_target (eye-in-hand) or flange_from_target.
  const Pose& target_mount() const;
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
  // rotates the camera frame by a Park-Martin estimate R0 (an exact change of frame: cam' = R0 cam),
  // so OpenCV solves for X' = X R0^T near identity, and returns X = X' R0. Off: OpenCV as it comes.
  bool opencv_condition_rotation = true;
  bool IsValid(std::string* why) const;
};

}  // namespace handeye
