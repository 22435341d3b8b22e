// Options shared by every solver (input validation and degeneracy checks, done before solving),
// and each method family's own options, held as PerMethod<T> (per_method.h) so that T lives in its
// family's header: FixedPointOptions (fixed_point_options.h), MotionPairOptions (motion_pairs.h),
// ReprojectionOptions (reprojection_options.h), RobotWorldOptions (robot_world_options.h).
#pragma once

#include <string>

#include "handeye/geometry/setup.h"
#include "handeye/solvers/per_method.h"

namespace handeye {

struct FixedPointOptions;
struct MotionPairOptions;
struct ReprojectionOptions;
struct RobotWorldOptions;

// Options shared by every solver, and the per-family options.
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
  // Per family (PerMethod: the defaults until set). Fixed-point methods (MethodInput::kFixedPoints).
  PerMethod<FixedPointOptions> fixed_point;
  // Used by the linear-time tsai and park methods (docs/METHODS.md, lib/solvers/linear.h).
  PerMethod<MotionPairOptions> motion_pairs;
  // Used by the reprojection method only (MethodInput::kCorners).
  PerMethod<ReprojectionOptions> reprojection;
  // Used by the robot-world AX = ZB method only (docs/METHOD_ROBOT_WORLD.md).
  PerMethod<RobotWorldOptions> robot_world;
  bool IsValid(std::string* why) const;
};

}  // namespace handeye
