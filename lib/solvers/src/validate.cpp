#include "handeye/solvers/validate.h"

#include "handeye/solvers/fixed_point_options.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "handeye/solvers/registry.h"

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

// Checks one pose of one sample; on failure fills `message` naming the sample and the pose.
bool CheckPose(const Pose& pose, const std::string& id, const char* what, double tolerance,
               std::string* message) {
  std::string why;
  if (!IsFinite(pose)) {
    why = "has a non-finite entry (NaN or inf)";
  } else if (!IsRotation(pose.linear(), tolerance, &why)) {
    // why filled by IsRotation
  } else {
    return true;
  }
  *message = "sample " + id + ": " + what + " " + why;
  return false;
}

// The conditioning part of CheckSamples, on the robot poses as the solvers see them.
InputCheck CheckMotions(const std::vector<Pose>& world_from_hand, const SolverOptions& options) {
  InputCheck check;
  // Motions: each sample against the first and against its predecessor, which is O(n) and covers
  // the spread of the whole set.
  struct Motion {
    Eigen::Vector3d axis;
    double angle_rad;
  };
  std::vector<Motion> motions;
  const double min_angle_rad = options.min_motion_rotation_deg / kDegPerRad;
  auto add_motion = [&](std::size_t i, std::size_t j) {
    const Pose& a_i = world_from_hand[i];
    const Pose& a_j = world_from_hand[j];
    const Eigen::Vector3d w = LogSO3(a_i.linear().transpose() * a_j.linear());
    const double angle = w.norm();
    if (angle >= min_angle_rad && angle > 0.0) motions.push_back({w / angle, angle});
  };
  for (std::size_t i = 1; i < world_from_hand.size(); ++i) {
    add_motion(0, i);
    if (i >= 2) add_motion(i - 1, i);
  }
  if (motions.size() < 2) {
    std::ostringstream os;
    os << "degenerate motion: fewer than two robot motions rotate by at least "
       << options.min_motion_rotation_deg
       << " deg, so the hand-eye rotation is not observable (tiny rotations or pure translations)";
    check.status = SolveStatus::kDegenerate;
    check.message = os.str();
    return check;
  }
  std::size_t largest = 0;
  for (std::size_t k = 1; k < motions.size(); ++k)
    if (motions[k].angle_rad > motions[largest].angle_rad) largest = k;
  double max_axis_angle_rad = 0.0;
  for (const Motion& m : motions) {
    // Axes are lines: the angle between a and -a is zero.
    const double c = std::min(1.0, std::abs(m.axis.dot(motions[largest].axis)));
    max_axis_angle_rad = std::max(max_axis_angle_rad, std::acos(c));
  }
  if (max_axis_angle_rad * kDegPerRad < options.min_axis_angle_deg) {
    std::ostringstream os;
    os << "degenerate motion: every robot rotation is about the same axis (largest angle between "
          "motion axes "
       << max_axis_angle_rad * kDegPerRad << " deg < " << options.min_axis_angle_deg
       << " deg), so the hand-eye translation along that axis is not observable";
    check.status = SolveStatus::kDegenerate;
    check.message = os.str();
    return check;
  }
  return check;
}

// The result guard shared by FinishResult and FinishFixedPointResult: false (and the result set to
// kNumericalFailure with a message) for a non-finite, untouched identity or non-rotation estimate.
bool GuardHandFromCam(const Pose& hand_from_cam, HandEyeResult* result) {
  std::string why;
  if (!IsFinite(hand_from_cam)) {
    result->status = SolveStatus::kNumericalFailure;
    result->message = "solver returned a non-finite transform";
    return false;
  }
  if (hand_from_cam.matrix() == Eigen::Matrix4d::Identity()) {
    // A floating-point solver never lands exactly on identity from real or noisy data; this is
    // the untouched initial value some libraries return when they give up (OpenCV >= 4.10).
    result->status = SolveStatus::kNumericalFailure;
    result->message = "solver returned an untouched identity transform";
    return false;
  }
  if (!IsRotation(hand_from_cam.linear(), 1e-6, &why)) {
    result->status = SolveStatus::kNumericalFailure;
    result->message = "solver returned a transform whose " + why;
    return false;
  }
  return true;
}

}  // namespace

namespace {

// Stores the answer in the pair of fields that belongs to `setup` (types.h), with its status.
void SetAnswer(const Pose& hand_from_cam, const Pose& world_from_target, SolveStatus status,
               const std::string& message, Setup setup, HandEyeResult* result) {
  if (setup == Setup::kEyeInHand) {
    result->flange_from_cam = hand_from_cam;
    result->base_from_target = world_from_target;
  } else {
    result->base_from_cam = hand_from_cam;
    result->flange_from_target = world_from_target;
  }
  result->status = status;
  result->message = message;
}

}  // namespace

bool BeginResult(const std::string& method, const InputCheck& check, Setup setup,
                 HandEyeResult* result) {
  result->method = method;
  result->setup = setup;
  if (check.ok()) return true;
  result->status = check.status;
  result->message = check.message;
  return false;
}

Pose WorldFromHand(const PoseSample& sample, Setup setup) {
  return setup == Setup::kEyeInHand ? sample.base_from_flange : sample.base_from_flange.inverse();
}

namespace {

// Shared by both sample kinds: enough samples, and every id present and unique.
template <typename Sample>
bool CheckCountAndIds(const std::vector<Sample>& samples, const SolverOptions& options,
                      InputCheck* check) {
  if (static_cast<int>(samples.size()) < options.min_samples) {
    check->status = SolveStatus::kInvalidInput;
    check->message = "at least " + std::to_string(options.min_samples) +
                     " samples are needed (two independent motions), got " +
                     std::to_string(samples.size());
    return false;
  }
  std::set<std::string> ids;
  for (const Sample& s : samples) {
    if (s.id.empty()) {
      check->status = SolveStatus::kInvalidInput;
      check->message = "a sample has an empty id";
      return false;
    }
    if (!ids.insert(s.id).second) {
      check->status = SolveStatus::kInvalidInput;
      check->message = "sample id " + s.id + " appears twice";
      return false;
    }
  }
  return true;
}

}  // namespace

InputCheck CheckSamples(const std::vector<PoseSample>& samples, const SolverOptions& options) {
  InputCheck check;
  std::string why;
  if (!options.IsValid(&why)) {
    check.status = SolveStatus::kInvalidInput;
    check.message = "invalid solver options: " + why;
    return check;
  }
  if (!CheckCountAndIds(samples, options, &check)) return check;
  for (const PoseSample& s : samples) {
    if (!CheckPose(s.base_from_flange, s.id, "robot pose base_from_flange", options.rotation_tolerance,
                   &check.message) ||
        !CheckPose(s.cam_from_target, s.id, "target pose cam_from_target", options.rotation_tolerance,
                   &check.message)) {
      check.status = SolveStatus::kInvalidInput;
      return check;
    }
  }

  // Conditioning, checked on the robot motions (the target motions have the same angles and
  // conjugate axes).
  std::vector<Pose> world_from_hand;
  world_from_hand.reserve(samples.size());
  for (const PoseSample& s : samples) world_from_hand.push_back(WorldFromHand(s, options.setup));
  return CheckMotions(world_from_hand, options);
}

void FinishResult(const std::vector<PoseSample>& samples, const Pose& hand_from_cam,
                  SolveStatus status, const std::string& message, const SolverOptions& options,
                  HandEyeResult* result) {
  result->setup = options.setup;
  if (!GuardHandFromCam(hand_from_cam, result)) return;
  std::vector<Pose> world_from_target;
  world_from_target.reserve(samples.size());
  for (const PoseSample& s : samples)
    world_from_target.push_back(WorldFromHand(s, options.setup) * hand_from_cam * s.cam_from_target);
  const Pose target = MeanPose(world_from_target);
  result->residuals.clear();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    result->residuals.push_back({samples[i].id,
                                 RotationDistanceRad(world_from_target[i], target) * kDegPerRad,
                                 TranslationDistanceM(world_from_target[i], target)});
  }
  SetAnswer(hand_from_cam, target, status, message, options.setup, result);
}

Pose WorldFromHand(const FixedPointSample& sample, Setup setup) {
  return setup == Setup::kEyeInHand ? sample.base_from_flange : sample.base_from_flange.inverse();
}

InputCheck CheckPointSamples(const std::vector<FixedPointSample>& samples,
                             const SolverOptions& options) {
  InputCheck check;
  std::string why;
  if (!options.IsValid(&why) || !options.fixed_point->IsValid(&why)) {
    check.status = SolveStatus::kInvalidInput;
    check.message = "invalid solver options: " + why;
    return check;
  }
  if (!CheckCountAndIds(samples, options, &check)) return check;
  for (const FixedPointSample& s : samples) {
    if (!CheckPose(s.base_from_flange, s.id, "robot pose base_from_flange",
                   options.rotation_tolerance, &check.message) ||
        (s.cam_from_target && !CheckPose(*s.cam_from_target, s.id, "target pose cam_from_target",
                                         options.rotation_tolerance, &check.message))) {
      check.status = SolveStatus::kInvalidInput;
      return check;
    }
    if (s.points.empty()) {
      check.status = SolveStatus::kInvalidInput;
      check.message = "sample " + s.id + ": has no point observation";
      return check;
    }
    std::set<int> point_ids;
    for (const PointObservation& p : s.points) {
      if (!point_ids.insert(p.point_id).second) {
        check.status = SolveStatus::kInvalidInput;
        check.message = "sample " + s.id + ": point id " + std::to_string(p.point_id) +
                        " appears twice";
        return check;
      }
      if (!p.p_in_cam.allFinite()) {
        check.status = SolveStatus::kInvalidInput;
        check.message = "sample " + s.id + ": point " + std::to_string(p.point_id) +
                        " has a non-finite coordinate (NaN or inf)";
        return check;
      }
      if (!(p.p_in_cam.z() > 0.0)) {
        check.status = SolveStatus::kInvalidInput;
        check.message = "sample " + s.id + ": point " + std::to_string(p.point_id) +
                        " has depth z <= 0 (a camera measures points in front of it only)";
        return check;
      }
    }
  }
  std::vector<Pose> world_from_hand;
  world_from_hand.reserve(samples.size());
  for (const FixedPointSample& s : samples) world_from_hand.push_back(WorldFromHand(s, options.setup));
  return CheckMotions(world_from_hand, options);
}

void FinishFixedPointResult(const std::vector<FixedPointSample>& samples,
                            const std::vector<std::size_t>& accepted, const Pose& hand_from_cam,
                            SolveStatus status, const std::string& message,
                            const SolverOptions& options, HandEyeResult* result) {
  result->setup = options.setup;
  if (!GuardHandFromCam(hand_from_cam, result)) return;
  // Mean of each point id over the accepted samples, in the world frame.
  std::map<int, std::pair<Eigen::Vector3d, int>> sums;
  for (std::size_t i : accepted) {
    const Pose world_from_cam = WorldFromHand(samples[i], options.setup) * hand_from_cam;
    for (const PointObservation& p : samples[i].points) {
      auto& entry = sums.try_emplace(p.point_id, Eigen::Vector3d::Zero(), 0).first->second;
      entry.first += world_from_cam * p.p_in_cam;
      ++entry.second;
    }
  }
  if (sums.empty()) {
    result->status = SolveStatus::kNumericalFailure;
    result->message = "no accepted sample left to evaluate the estimate on";
    return;
  }
  std::map<int, Eigen::Vector3d> mean;
  for (const auto& [id, entry] : sums) mean[id] = entry.first / entry.second;
  result->residuals.clear();
  for (std::size_t i : accepted) {
    const Pose world_from_cam = WorldFromHand(samples[i], options.setup) * hand_from_cam;
    double sum_sq = 0.0;
    for (const PointObservation& p : samples[i].points)
      sum_sq += (world_from_cam * p.p_in_cam - mean[p.point_id]).squaredNorm();
    result->residuals.push_back(
        {samples[i].id, 0.0, std::sqrt(sum_sq / static_cast<double>(samples[i].points.size()))});
  }
  // The lowest point id stands for the target: for a chessboard, corner 0 is the target origin.
  const Pose target = MakePose(Eigen::Matrix3d::Identity(), mean.begin()->second);
  SetAnswer(hand_from_cam, target, status, message, options.setup, result);
}

namespace {

// Empty when `result` passes the guard, else what is wrong.
std::string GuardProblem(const std::string& method, Setup setup,
                         const std::vector<std::string>& input_ids, const HandEyeResult& result) {
  if (result.method != method) {
    return "the result names method '" + result.method + "', not '" + method + "'";
  }
  if (!result.usable()) {
    return result.message.empty() ? "a failed result without a message" : "";
  }
  if (result.setup != setup) {
    return std::string("the result is for ") + ToString(result.setup) + ", the input for " +
           ToString(setup);
  }
  std::string why;
  for (const auto& [name, pose] : {std::pair<const char*, const Pose*>{"camera mount", &result.camera_mount()},
                                   {"target mount", &result.target_mount()}}) {
    if (!IsFinite(*pose)) return std::string(name) + " is not finite";
    if (pose->matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
      return std::string(name) + " is not rigid (last row is not 0 0 0 1)";
    }
    if (!IsRotation(pose->linear(), 1e-6, &why)) return std::string(name) + ": " + why;
  }
  if (result.camera_mount().matrix() == Eigen::Matrix4d::Identity()) {
    return "camera mount is the untouched identity";
  }
  const std::set<std::string> ids(input_ids.begin(), input_ids.end());
  if (result.residuals.empty()) return "no residual: the result was not finished by FinishResult";
  if (result.residuals.size() + result.rejected.size() != input_ids.size()) {
    return std::to_string(result.residuals.size()) + " residuals and " +
           std::to_string(result.rejected.size()) + " rejected samples for " +
           std::to_string(input_ids.size()) + " input samples";
  }
  for (const SampleResidual& r : result.residuals) {
    if (ids.count(r.id) == 0) return "a residual names sample '" + r.id + "', which is not in the input";
    if (!(std::isfinite(r.rotation_deg) && r.rotation_deg >= 0.0 &&
          std::isfinite(r.translation_m) && r.translation_m >= 0.0)) {
      return "the residual of sample " + r.id + " is not a finite non-negative number";
    }
  }
  for (const RejectedSample& r : result.rejected) {
    if (ids.count(r.id) == 0) return "a rejected sample '" + r.id + "' is not in the input";
  }
  return "";
}

}  // namespace

void GuardResult(const std::string& method, Setup setup, const std::vector<std::string>& input_ids,
                 HandEyeResult* result) {
  const std::string problem = GuardProblem(method, setup, input_ids, *result);
  if (problem.empty()) return;
  const std::string reported = std::string(ToString(result->status)) +
                               (result->message.empty() ? "" : ": " + result->message);
  result->method = method;
  result->setup = setup;
  result->status = SolveStatus::kNumericalFailure;
  result->message = "result guard: " + problem + " (the solver reported " + reported + ")";
  result->flange_from_cam = result->base_from_target = Pose::Identity();
  result->base_from_cam = result->flange_from_target = Pose::Identity();
}

namespace {

template <typename Sample>
std::vector<std::string> IdsOf(const std::vector<Sample>& samples) {
  std::vector<std::string> ids;
  ids.reserve(samples.size());
  for (const Sample& s : samples) ids.push_back(s.id);
  return ids;
}

// Runs `solve`; an exception becomes a kNumericalFailure result naming it. Then the guard.
template <typename Input, typename Solve>
HandEyeResult RunGuarded(const std::string& name, const Solve& solve, const Input& input,
                         const std::vector<std::string>& ids, const SolverOptions& options) {
  HandEyeResult result;
  try {
    result = solve(input, options);
  } catch (const std::exception& e) {
    result = HandEyeResult();
    result.method = name;
    result.setup = options.setup;
    result.status = SolveStatus::kNumericalFailure;
    result.message = std::string("the solver failed with an exception: ") + e.what();
    return result;
  }
  GuardResult(name, options.setup, ids, &result);
  return result;
}

}  // namespace

MethodInfo GuardedMethod(MethodInfo method) {
  const std::string name = method.name;
  if (method.solve) {
    auto inner = std::move(method.solve);
    method.solve = [name, inner](const std::vector<PoseSample>& s, const SolverOptions& o) {
      return RunGuarded(name, inner, s, IdsOf(s), o);
    };
  }
  if (method.solve_points) {
    auto inner = std::move(method.solve_points);
    method.solve_points = [name, inner](const std::vector<FixedPointSample>& s, const SolverOptions& o) {
      return RunGuarded(name, inner, s, IdsOf(s), o);
    };
  }
  if (method.solve_corners) {
    auto inner = std::move(method.solve_corners);
    method.solve_corners = [name, inner](const CornerDataset& d, const SolverOptions& o) {
      return RunGuarded(name, inner, d, IdsOf(d.samples), o);
    };
  }
  return method;
}

}  // namespace handeye
