#include "handeye/detection/target_pose.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "handeye/geometry/opencv_convert.h"

namespace handeye::detection {
namespace {

bool CameraIsValid(const CameraIntrinsics& camera, std::string* why) {
  const bool finite = std::isfinite(camera.fx_px) && std::isfinite(camera.fy_px) &&
                      std::isfinite(camera.cx_px) && std::isfinite(camera.cy_px);
  if (!finite || !(camera.fx_px > 0) || !(camera.fy_px > 0)) {
    std::ostringstream os;
    os << "invalid camera intrinsics: fx = " << camera.fx_px << " px, fy = " << camera.fy_px
       << " px, cx = " << camera.cx_px << " px, cy = " << camera.cy_px << " px";
    *why = os.str();
    return false;
  }
  for (double d : camera.distortion) {
    if (!std::isfinite(d)) {
      *why = "invalid camera intrinsics: non-finite distortion coefficient";
      return false;
    }
  }
  return true;
}

TargetPoseEstimate Reject(const std::string& reason) {
  TargetPoseEstimate r;
  r.ok = false;
  r.reason = reason;
  return r;
}

}  // namespace

TargetPoseEstimate EstimateTargetPose(const std::vector<Eigen::Vector2d>& corners_px,
                                      const BoardSpec& board, const CameraIntrinsics& camera,
                                      const PoseOptions& options) {
  std::string why;
  if (!board.IsValid(&why)) return Reject("invalid board: " + why);
  if (!CameraIsValid(camera, &why)) return Reject(why);
  const std::size_t n = corners_px.size();
  if (n != static_cast<std::size_t>(board.CornerCount())) {
    std::ostringstream os;
    os << "got " << n << " corners, the " << board.cols << "x" << board.rows << " board has "
       << board.CornerCount();
    return Reject(os.str());
  }
  if (n < 4) return Reject("PnP needs at least 4 corners, got " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (!corners_px[k].allFinite()) return Reject("corner " + std::to_string(k) + " is not finite");
  }

  const std::vector<Eigen::Vector3d> in_target = board.CornersInTarget();
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  object.reserve(n);
  image.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    object.emplace_back(in_target[k].x(), in_target[k].y(), in_target[k].z());
    image.emplace_back(corners_px[k].x(), corners_px[k].y());
  }
  cv::Mat k_matrix = (cv::Mat_<double>(3, 3) << camera.fx_px, 0, camera.cx_px, 0, camera.fy_px,
                      camera.cy_px, 0, 0, 1);
  cv::Mat dist(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) dist.at<double>(i) = camera.distortion[static_cast<std::size_t>(i)];

  cv::Mat rvec, tvec;
  bool solved = false;
  try {
    solved = cv::solvePnP(object, image, k_matrix, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE);
    if (solved && options.refine_lm) {
      cv::solvePnPRefineLM(object, image, k_matrix, dist, rvec, tvec,
                           cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT,
                                            options.lm_max_iterations, options.lm_epsilon));
    }
  } catch (const cv::Exception& e) {
    return Reject(std::string("PnP failed: ") + e.what());
  }
  if (!solved || rvec.empty() || tvec.empty()) return Reject("PnP (IPPE) found no solution");
  if (!cv::checkRange(rvec) || !cv::checkRange(tvec)) return Reject("PnP returned a non-finite pose");

  TargetPoseEstimate result;
  result.cam_from_target = FromOpenCv(rvec, tvec);
  if (!IsFinite(result.cam_from_target)) return Reject("PnP returned a non-finite pose");
  double sum_sq = 0;
  result.corner_errors_px.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d p_in_cam = result.cam_from_target * in_target[k];
    if (!(p_in_cam.z() > 0)) {
      std::ostringstream os;
      os << "target behind the camera: corner " << k << " at z = " << p_in_cam.z() << " m";
      return Reject(os.str());
    }
    const double e = (camera.Project(p_in_cam) - corners_px[k]).norm();
    result.corner_errors_px.push_back(e);
    sum_sq += e * e;
  }
  result.reprojection_rms_px = std::sqrt(sum_sq / static_cast<double>(n));
  if (!std::isfinite(result.reprojection_rms_px)) return Reject("non-finite reprojection error");
  if (options.max_reprojection_rms_px > 0 &&
      result.reprojection_rms_px > options.max_reprojection_rms_px) {
    std::ostringstream os;
    os << "reprojection RMS " << result.reprojection_rms_px << " px exceeds "
       << options.max_reprojection_rms_px
       << " px: the corners do not fit this board and camera (false detection, wrong board "
          "size or wrong intrinsics)";
    TargetPoseEstimate rejected = Reject(os.str());
    rejected.reprojection_rms_px = result.reprojection_rms_px;
    rejected.corner_errors_px = std::move(result.corner_errors_px);
    return rejected;
  }
  result.ok = true;
  result.reason.clear();
  return result;
}

}  // namespace handeye::detection
