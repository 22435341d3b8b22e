#include "handeye/detection/intrinsics.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <sstream>
#include <stdexcept>

#include "handeye/detection/image.h"
#include "handeye/detection/target_points.h"

namespace handeye::detection {

IntrinsicsResult CalibrateIntrinsics(const std::vector<ImageInput>& images,
                                     const BoardSpec& board, const IntrinsicsOptions& options) {
  std::string why;
  if (!board.IsValid(&why)) {
    IntrinsicsResult result;
    result.message = "invalid board: " + why;
    return result;
  }
  return CalibrateIntrinsics(images, TargetSpec::Chessboard(board), options);
}

IntrinsicsResult CalibrateIntrinsics(const std::vector<ImageInput>& images,
                                     const TargetSpec& target, const IntrinsicsOptions& options) {
  IntrinsicsResult result;
  std::string why;
  if (!target.IsValid(&why)) {
    result.message = "invalid target: " + why;
    return result;
  }

  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  cv::Size size;
  for (const ImageInput& input : images) {
    cv::Mat image;
    try {
      image = LoadImage(input.path);
    } catch (const std::exception& e) {
      result.dropped.emplace_back(input.id, std::string("cannot read image: ") + e.what());
      continue;
    }
    if (!size.empty() && image.size() != size) {
      std::ostringstream os;
      os << "image is " << image.cols << "x" << image.rows << " px, the first image is "
         << size.width << "x" << size.height << " px";
      result.dropped.emplace_back(input.id, os.str());
      continue;
    }
    const CornerDetection corners = DetectTargetPoints(image, target, options.detector);
    if (!corners.found) {
      result.dropped.emplace_back(input.id, corners.reason);
      continue;
    }
    if (!target.FullGridOnly() && static_cast<int>(corners.corners_px.size()) < options.min_points_per_view) {
      result.dropped.emplace_back(input.id, "only " + std::to_string(corners.corners_px.size()) +
                                                " target points seen, need " + std::to_string(options.min_points_per_view) +
                                                " for intrinsics calibration");
      continue;
    }
    size = image.size();
    std::vector<cv::Point2f> pts;
    std::vector<cv::Point3f> obj;
    pts.reserve(corners.corners_px.size());
    for (std::size_t k = 0; k < corners.corners_px.size(); ++k) {
      const Eigen::Vector2d& p = corners.corners_px[k];
      const Eigen::Vector3d q = target.Point(corners.point_ids[k]);
      pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
      obj.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
    }
    image_points.push_back(std::move(pts));
    object_points.push_back(std::move(obj));
    result.used_ids.push_back(input.id);
  }
  const int min_views = std::max(options.min_views, 3);
  if (static_cast<int>(image_points.size()) < min_views) {
    std::ostringstream os;
    os << "intrinsics calibration needs at least " << min_views << " images with a detected ";
    if (target.type == TargetType::kChessboard) os << target.cols << "x" << target.rows << " board";
    else os << target.ToText() << " target";
    os << ", got " << image_points.size() << " of " << images.size();
    result.message = os.str();
    return result;
  }

  int flags = 0;
  if (options.fix_k3) flags |= cv::CALIB_FIX_K3;
  if (options.zero_tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  cv::Mat k, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
  try {
    rms = cv::calibrateCamera(object_points, image_points, size, k, dist, rvecs, tvecs, flags);
  } catch (const cv::Exception& e) {
    result.message = std::string("calibrateCamera failed: ") + e.what();
    return result;
  }
  if (!std::isfinite(rms) || !cv::checkRange(k) || !cv::checkRange(dist)) {
    result.message = "calibrateCamera returned a non-finite result";
    return result;
  }
  result.camera.width_px = size.width;
  result.camera.height_px = size.height;
  result.camera.fx_px = k.at<double>(0, 0);
  result.camera.fy_px = k.at<double>(1, 1);
  result.camera.cx_px = k.at<double>(0, 2);
  result.camera.cy_px = k.at<double>(1, 2);
  cv::Mat d = dist.reshape(1, 1);
  for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i)
    result.camera.distortion[static_cast<std::size_t>(i)] = d.at<double>(i);
  result.rms_px = rms;
  for (std::size_t i = 0; i < image_points.size(); ++i) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object_points[i], rvecs[i], tvecs[i], k, dist, projected);
    double sum_sq = 0;
    for (std::size_t j = 0; j < projected.size(); ++j) {
      const cv::Point2f e = projected[j] - image_points[i][j];
      sum_sq += static_cast<double>(e.x) * e.x + static_cast<double>(e.y) * e.y;
    }
    result.per_image_rms_px.emplace_back(result.used_ids[i],
                                         std::sqrt(sum_sq / static_cast<double>(projected.size())));
  }
  std::ostringstream os;
  os.precision(3);
  os << "calibrated from " << image_points.size() << " of " << images.size() << " images, RMS "
     << rms << " px";
  result.message = os.str();
  result.ok = true;
  return result;
}

}  // namespace handeye::detection
