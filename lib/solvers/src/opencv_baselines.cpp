// OpenCV adapter: converts at the boundary, runs cv::calibrateHandEye, and shares the checks and
// residuals of validate.h. OpenCV's names: R_gripper2base = base_from_gripper (our
// base_from_flange, or flange_from_base for eye-to-hand), R_target2cam = cam_from_target,
// R_cam2gripper = gripper_from_cam (our hand_from_cam).
#include <chrono>
#include <opencv2/calib3d.hpp>

#include "handeye/geometry/opencv_convert.h"
#include "handeye/solvers/baselines.h"
#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

cv::HandEyeCalibrationMethod ToOpenCvEnum(OpenCvMethod method) {
  switch (method) {
    case OpenCvMethod::kTsai: return cv::CALIB_HAND_EYE_TSAI;
    case OpenCvMethod::kPark: return cv::CALIB_HAND_EYE_PARK;
    case OpenCvMethod::kHoraud: return cv::CALIB_HAND_EYE_HORAUD;
    case OpenCvMethod::kAndreff: return cv::CALIB_HAND_EYE_ANDREFF;
    case OpenCvMethod::kDaniilidis: return cv::CALIB_HAND_EYE_DANIILIDIS;
  }
  return cv::CALIB_HAND_EYE_TSAI;
}

const char* MethodName(OpenCvMethod method) {
  switch (method) {
    case OpenCvMethod::kTsai: return "opencv-tsai";
    case OpenCvMethod::kPark: return "opencv-park";
    case OpenCvMethod::kHoraud: return "opencv-horaud";
    case OpenCvMethod::kAndreff: return "opencv-andreff";
    case OpenCvMethod::kDaniilidis: return "opencv-daniilidis";
  }
  return "opencv-unknown";
}

}  // namespace

HandEyeResult SolveOpenCv(const std::vector<PoseSample>& samples, OpenCvMethod method,
                          const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  HandEyeResult result;
  if (!BeginResult(MethodName(method), CheckSamples(samples, options), options.setup, &result)) return result;
  std::vector<cv::Mat> r_hand, t_hand, r_target, t_target;
  for (const PoseSample& s : samples) {
    cv::Mat r, t;
    ToOpenCv(WorldFromHand(s, options.setup), &r, &t);
    r_hand.push_back(r);
    t_hand.push_back(t);
    ToOpenCv(s.cam_from_target, &r, &t);
    r_target.push_back(r);
    t_target.push_back(t);
  }
  cv::Mat r_x, t_x;
  Pose cam_prime_from_cam = Pose::Identity();
  bool conditioned = false;
  try {
    if (options.opencv_condition_rotation && method != OpenCvMethod::kPark) {
      // Park-Martin's log-map rotation fit has no singularity at 180 deg: use it to move X' near
      // identity, away from Tsai's tan(theta/2) and the quaternion-sign traps (CV #24871).
      cv::calibrateHandEye(r_hand, t_hand, r_target, t_target, r_x, t_x, cv::CALIB_HAND_EYE_PARK);
      if (r_x.empty()) throw cv::Exception(0, "Park pre-estimate failed", "SolveOpenCv", __FILE__, __LINE__);
      const Eigen::Matrix3d r0 = ProjectToSO3(FromOpenCv(r_x, t_x).linear());
      if (LogSO3(r0).norm() > options.opencv_condition_min_angle_deg * 3.14159265358979323846 / 180.0) {
        conditioned = true;
        cam_prime_from_cam.linear() = r0;
        for (std::size_t i = 0; i < samples.size(); ++i)
          ToOpenCv(cam_prime_from_cam * samples[i].cam_from_target, &r_target[i], &t_target[i]);
      }
    }
    cv::calibrateHandEye(r_hand, t_hand, r_target, t_target, r_x, t_x, ToOpenCvEnum(method));
  } catch (const cv::Exception& e) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = std::string("cv::calibrateHandEye failed: ") + e.what();
    return result;
  }
  if (r_x.empty() || t_x.empty()) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = "cv::calibrateHandEye returned no transform";
    return result;
  }
  FinishResult(samples, FromOpenCv(r_x, t_x) * cam_prime_from_cam, SolveStatus::kConverged,
               conditioned
                   ? "closed-form solution (camera frame conditioned by a Park-Martin estimate)"
                   : "closed-form solution",
               options, &result);
  if (method == OpenCvMethod::kAndreff && samples.size() < 15) {
    result.warnings.push_back(
        "Andreff's linear Kronecker solve is known to be weak with few poses (" +
        std::to_string(samples.size()) + " here): its rotation is orthogonalised after a "
        "12-unknown least squares that noise spreads over");
  }
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace handeye
