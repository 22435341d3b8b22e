#include "handeye/solvers/types.h"

#include <cmath>
#include <sstream>

namespace handeye {

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kMaxIterations: return "max-iterations";
    case SolveStatus::kDegenerate: return "degenerate";
    case SolveStatus::kInvalidInput: return "invalid-input";
    case SolveStatus::kNumericalFailure: return "numerical-failure";
  }
  return "unknown";
}

bool HandEyeResult::usable() const {
  return status == SolveStatus::kConverged || status == SolveStatus::kMaxIterations;
}

const Pose& HandEyeResult::camera_mount() const {
  return setup == Setup::kEyeInHand ? flange_from_cam : base_from_cam;
}

const Pose& HandEyeResult::target_mount() const {
  return setup == Setup::kEyeInHand ? base_from_target : flange_from_target;
}

bool SolverOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (min_samples < 3) {
    os << "min_samples must be at least 3 (two independent motions), got " << min_samples;
  } else if (!(rotation_tolerance > 0.0 && rotation_tolerance < 0.1)) {
    os << "rotation_tolerance must be in (0, 0.1), got " << rotation_tolerance;
  } else if (!(min_motion_rotation_deg >= 0.0 && min_motion_rotation_deg < 90.0)) {
    os << "min_motion_rotation_deg must be in [0, 90), got " << min_motion_rotation_deg;
  } else if (!(min_axis_angle_deg >= 0.0 && min_axis_angle_deg < 90.0)) {
    os << "min_axis_angle_deg must be in [0, 90), got " << min_axis_angle_deg;
  } else if (!(opencv_condition_min_angle_deg >= 0.0 && opencv_condition_min_angle_deg <= 180.0)) {
    os << "opencv_condition_min_angle_deg must be in [0, 180], got " << opencv_condition_min_angle_deg;
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

}  // namespace handeye
