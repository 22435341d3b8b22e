// The AX = ZB methods as solvers (robot_world.h): ours (`robot-world`, closed form + maximum
// likelihood with both mounts' 1-sigma) and OpenCV's cv::calibrateRobotWorldHandEye (Shah, Li).
#include <chrono>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "handeye/geometry/opencv_convert.h"
#include "handeye/solvers/robot_world.h"
#include "handeye/solvers/robot_world_options.h"
#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// One mount's 1-sigma from its 6x6 block of the fit's covariance.
MountUncertainty MountSigma(const Eigen::Matrix<double, 6, 6>& covariance, const RobotWorldFit& fit,
                            const std::string& which) {
  MountUncertainty u;
  u.available = true;
  u.covariance = covariance;
  u.rotation_sigma_deg = std::sqrt(covariance.topLeftCorner<3, 3>().trace()) * kDegPerRad;
  u.translation_sigma_m = std::sqrt(covariance.bottomRightCorner<3, 3>().trace());
  u.rotation_axis_sigma_deg = covariance.diagonal().head<3>().cwiseSqrt() * kDegPerRad;
  u.translation_axis_sigma_m = covariance.diagonal().tail<3>().cwiseSqrt();
  u.noise_sigma = 1e3 * fit.translation_sigma_m;
  u.noise_unit = "mm (target-pose translation, RMS over the camera axes)";
  u.dof = fit.dof;
  std::ostringstream os;
  os << "1-sigma of the " << which << ": inverse Fisher information at the optimum of the AX = ZB "
     << "maximum likelihood, target-pose noise " << RobotWorldNoiseText(fit);
  u.message = os.str();
  return u;
}

void SplitSamples(const std::vector<PoseSample>& samples, Setup setup, std::vector<Pose>* hands,
                  std::vector<Pose>* cams) {
  hands->reserve(samples.size());
  cams->reserve(samples.size());
  for (const PoseSample& s : samples) {
    hands->push_back(WorldFromHand(s, setup));
    cams->push_back(s.cam_from_target);
  }
}

void SetTargetMount(const Pose& world_from_target, HandEyeResult* result) {
  if (result->setup == Setup::kEyeInHand) result->base_from_target = world_from_target;
  else result->flange_from_target = world_from_target;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The fit's own per-station residuals and noise levels (HandEyeResult::robot_world).
RobotWorldDiagnostics Diagnostics(const std::vector<PoseSample>& samples, const RobotWorldFit& fit) {
  RobotWorldDiagnostics d;
  d.rotation_sigma_rad = fit.rotation_sigma_rad;
  d.translation_sigma_m = fit.translation_sigma_m;
  for (int k = 0; k < 3; ++k) d.translation_axis_sigma_m[static_cast<std::size_t>(k)] = fit.translation_axis_sigma_m[k];
  d.translation_per_axis = fit.translation_per_axis;
  d.noise_estimated = fit.noise_estimated;
  d.noise_refits = fit.refits;
  d.converged = fit.converged;
  d.dof = fit.dof;
  d.residuals.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size() && i < fit.residuals.size(); ++i)
    d.residuals.push_back({samples[i].id, fit.residuals[i].head<3>().norm() * kDegPerRad,
                           fit.residuals[i].tail<3>().norm()});
  return d;
}

}  // namespace

HandEyeResult SolveRobotWorld(const std::vector<PoseSample>& samples, const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  HandEyeResult result;
  if (!BeginResult("robot-world", CheckSamples(samples, options), options.setup, &result))
    return result;
  std::string why;
  if (!options.robot_world->IsValid(&why)) {
    result.status = SolveStatus::kInvalidInput;
    result.message = "invalid robot-world options: " + why;
    return result;
  }
  std::vector<Pose> hands, cams;
  SplitSamples(samples, options.setup, &hands, &cams);
  Pose x, w;
  if (!RobotWorldClosedForm(hands, cams, &x, &w, &why)) {
    result.status = SolveStatus::kDegenerate;
    result.message = why;
    return result;
  }
  const RobotWorldFit fit = FitRobotWorld(hands, cams, x, w, *options.robot_world);
  if (!fit.ok) {
    result.status = SolveStatus::kDegenerate;
    result.message = fit.message;
    return result;
  }
  FinishResult(samples, fit.hand_from_cam,
               fit.converged ? SolveStatus::kConverged : SolveStatus::kMaxIterations,
               "closed-form Kronecker start, then " + fit.message, options, &result);
  if (!result.usable()) return result;
  SetTargetMount(fit.world_from_target, &result);
  result.iterations = fit.iterations;
  result.uncertainty = MountSigma(fit.covariance.topLeftCorner<6, 6>(), fit, "camera mount");
  result.target_uncertainty = MountSigma(fit.covariance.bottomRightCorner<6, 6>(), fit, "target mount");
  result.robot_world = Diagnostics(samples, fit);
  result.elapsed_s = SecondsSince(start);
  return result;
}

HandEyeResult SolveOpenCvRobotWorld(const std::vector<PoseSample>& samples,
                                    OpenCvRobotWorldMethod method, const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  HandEyeResult result;
  const char* name = method == OpenCvRobotWorldMethod::kShah ? "opencv-shah" : "opencv-li";
  if (!BeginResult(name, CheckSamples(samples, options), options.setup, &result)) return result;
  std::vector<cv::Mat> r_world2cam, t_world2cam, r_base2gripper, t_base2gripper;
  for (const PoseSample& s : samples) {
    cv::Mat r, t;
    ToOpenCv(s.cam_from_target, &r, &t);
    r_world2cam.push_back(r);
    t_world2cam.push_back(t);
    ToOpenCv(WorldFromHand(s, options.setup).inverse(), &r, &t);
    r_base2gripper.push_back(r);
    t_base2gripper.push_back(t);
  }
  cv::Mat r_base2world, t_base2world, r_gripper2cam, t_gripper2cam;
  try {
    cv::calibrateRobotWorldHandEye(r_world2cam, t_world2cam, r_base2gripper, t_base2gripper,
                                   r_base2world, t_base2world, r_gripper2cam, t_gripper2cam,
                                   method == OpenCvRobotWorldMethod::kShah
                                       ? cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH
                                       : cv::CALIB_ROBOT_WORLD_HAND_EYE_LI);
  } catch (const cv::Exception& e) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = std::string("cv::calibrateRobotWorldHandEye failed: ") + e.what();
    return result;
  }
  if (r_base2world.empty() || r_gripper2cam.empty()) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = "cv::calibrateRobotWorldHandEye returned no transform";
    return result;
  }
  const Pose x = FromOpenCv(r_gripper2cam, t_gripper2cam).inverse();
  const Pose w = FromOpenCv(r_base2world, t_base2world).inverse();
  FinishResult(samples, x, SolveStatus::kConverged, "closed-form solution (both mounts from OpenCV)",
               options, &result);
  if (!result.usable()) return result;
  SetTargetMount(w, &result);
  result.elapsed_s = SecondsSince(start);
  return result;
}

}  // namespace handeye
