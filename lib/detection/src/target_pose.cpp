#include "handeye/detection/target_pose.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "handeye/detection/circles.h"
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

// PnP of model points `in_target` seen at `points_px` (same order, at least 4, finite, checked
// by the callers); `label(k)` names point k in messages.
TargetPoseEstimate SolvePlanarPnpOnce(const std::vector<Eigen::Vector2d>& points_px,
                                  const std::vector<Eigen::Vector3d>& in_target, const CameraIntrinsics& camera,
                                  const PoseOptions& options, const std::function<std::string(std::size_t)>& label) {
  const std::size_t n = points_px.size();
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  object.reserve(n);
  image.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    object.emplace_back(in_target[k].x(), in_target[k].y(), in_target[k].z());
    image.emplace_back(points_px[k].x(), points_px[k].y());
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
      os << "target behind the camera: " << label(k) << " at z = " << p_in_cam.z() << " m";
      return Reject(os.str());
    }
    const double e = (camera.Project(p_in_cam) - points_px[k]).norm();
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

// SolvePlanarPnpOnce, and when it fails, once more on the model turned by 1 rad about its z axis
// (the pose composed back): OpenCV 4.6's IPPE returns a wrong pose when the rotation is exactly pi
// about the optical axis (a face-on view of a target turned by a half turn, tests/detection
// target_views), and a turned model moves the solution away from that angle.
TargetPoseEstimate SolvePlanarPnp(const std::vector<Eigen::Vector2d>& points_px,
                                  const std::vector<Eigen::Vector3d>& in_target, const CameraIntrinsics& camera,
                                  const PoseOptions& options, const std::function<std::string(std::size_t)>& label) {
  TargetPoseEstimate first = SolvePlanarPnpOnce(points_px, in_target, camera, options, label);
  if (first.ok) return first;
  const Pose turn = MakePose(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> turned;
  for (const Eigen::Vector3d& p : in_target) turned.push_back(turn * p);
  TargetPoseEstimate second = SolvePlanarPnpOnce(points_px, turned, camera, options, label);
  if (!second.ok) return first;
  second.cam_from_target = second.cam_from_target * turn;
  return second;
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
  return SolvePlanarPnp(corners_px, board.CornersInTarget(), camera, options,
                        [](std::size_t k) { return "corner " + std::to_string(k); });
}

TargetPoseEstimate EstimateTargetPose(const std::vector<Eigen::Vector2d>& points_px, const std::vector<int>& point_ids,
                                      const TargetSpec& target, const CameraIntrinsics& camera,
                                      const PoseOptions& options) {
  std::string why;
  if (!target.IsValid(&why)) return Reject("invalid target: " + why);
  const bool all = static_cast<int>(point_ids.size()) == target.PointCount() &&
                   std::is_sorted(point_ids.begin(), point_ids.end()) &&
                   (point_ids.empty() || (point_ids.front() == 0 && point_ids.back() == target.PointCount() - 1));
  // The chessboard path, unchanged, when every corner is there in order.
  if (target.type == TargetType::kChessboard && all) return EstimateTargetPose(points_px, target.AsBoard(), camera, options);
  if (!CameraIsValid(camera, &why)) return Reject(why);
  if (points_px.size() != point_ids.size())
    return Reject("got " + std::to_string(points_px.size()) + " points for " + std::to_string(point_ids.size()) + " ids");
  if (target.FullGridOnly() && !all) {
    std::ostringstream os;
    os << "a " << ToString(target.type) << " needs all of its " << target.PointCount() << " points, got "
       << points_px.size();
    return Reject(os.str());
  }
  const std::size_t n = points_px.size();
  if (n < 4) return Reject("PnP needs at least 4 points, got " + std::to_string(n));
  std::vector<Eigen::Vector3d> in_target;
  in_target.reserve(n);
  std::vector<bool> seen(static_cast<std::size_t>(target.PointCount()), false);
  for (std::size_t k = 0; k < n; ++k) {
    const int id = point_ids[k];
    if (id < 0 || id >= target.PointCount()) return Reject("point id " + std::to_string(id) + " is not a point of " + target.ToText());
    if (seen[static_cast<std::size_t>(id)]) return Reject("point id " + std::to_string(id) + " is given twice");
    seen[static_cast<std::size_t>(id)] = true;
    if (!points_px[k].allFinite()) return Reject("point " + std::to_string(id) + " is not finite");
    in_target.push_back(target.Point(id));
  }
  // Points on one line leave the rotation about that line undetermined.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& p : in_target) mean += p.head<2>();
  mean /= static_cast<double>(n);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : in_target) scatter += (p.head<2>() - mean) * (p.head<2>() - mean).transpose();
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvalues();
  if (!(ev(0) > options.min_spread_ratio * options.min_spread_ratio * ev(1))) {
    std::ostringstream os;
    os << "the " << n << " points seen lie (nearly) on one line of the target: their spread across it is "
       << std::sqrt(std::max(0.0, ev(0)) / std::max(1e-300, ev(1))) << " of their spread along it (need at least "
       << options.min_spread_ratio << ")";
    return Reject(os.str());
  }
  const auto label = [&](std::size_t k) { return "point " + std::to_string(point_ids[k]); };
  TargetPoseEstimate first = SolvePlanarPnp(points_px, in_target, camera, options, label);
  const bool circles = target.type == TargetType::kCircles || target.type == TargetType::kCirclesAsymmetric;
  if (!first.ok || !circles || !(target.size_m > 0) || !options.correct_circle_perspective) return first;
  // The centroid of a circle's image is not the image of its centre: correct by the shift the
  // first pose predicts, solve again (one step: the shift changes by its own relative error).
  const std::vector<Eigen::Vector2d> shift = CirclePerspectiveShiftPx(target, point_ids, camera, first.cam_from_target);
  std::vector<Eigen::Vector2d> corrected = points_px;
  for (std::size_t k = 0; k < n; ++k) corrected[k] -= shift[k];
  TargetPoseEstimate second = SolvePlanarPnp(corrected, in_target, camera, options, label);
  if (second.ok) second.points_px = std::move(corrected);
  return second.ok ? second : first;
}

}  // namespace handeye::detection
