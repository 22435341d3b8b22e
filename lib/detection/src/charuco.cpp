#include "handeye/detection/charuco.h"

#include <algorithm>
#include <numeric>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>

namespace handeye::detection {

CornerDetection DetectCharuco(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options) {
  CornerDetection result;
  std::string why;
  if (target.type != TargetType::kCharuco) {
    result.reason = std::string("not a charuco board: ") + ToString(target.type);
    return result;
  }
  if (!target.IsValid(&why)) {
    result.reason = "invalid target: " + why;
    return result;
  }
  if (image.empty()) {
    result.reason = "empty image";
    return result;
  }
  const cv::Mat gray = ToGray8(image);
  if (gray.empty()) {
    result.reason = "unsupported image with " + std::to_string(image.channels()) + " channels";
    return result;
  }
  std::vector<int> marker_ids;
  std::vector<std::vector<cv::Point2f>> markers, rejected;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  try {
    const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(target.OpenCvDictionaryId());
    const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
        target.cols, target.rows, static_cast<float>(target.pitch_m), static_cast<float>(target.size_m), dictionary);
    const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
    cv::aruco::detectMarkers(gray, dictionary, markers, marker_ids, params, rejected);
    if (!marker_ids.empty()) {
      cv::aruco::refineDetectedMarkers(gray, board, markers, marker_ids, rejected);
      cv::aruco::interpolateCornersCharuco(markers, marker_ids, gray, board, corners, ids);
    }
  } catch (const cv::Exception& e) {
    result.reason = std::string("ChArUco detection failed: ") + e.what();
    return result;
  }
  if (!corners.empty()) {
    // interpolateCornersCharuco's corners sit about 0.5 px off the X-junction on exact renders
    // (OpenCV 4.6; tests/detection/charuco_test.cpp): refine them again with cornerSubPix, in a
    // window that stays inside the white margin between the corner and the markers around it.
    double marker_px = 0;
    for (const std::vector<cv::Point2f>& m : markers)
      for (std::size_t k = 0; k < 4; ++k) marker_px += cv::norm(m[k] - m[(k + 1) % 4]) / (4.0 * markers.size());
    const double gap_px = marker_px * (target.pitch_m - target.size_m) / (2.0 * target.size_m);
    const int w = options.subpix_window_px > 0 ? options.subpix_window_px
                                               : std::clamp(static_cast<int>(std::lround(0.8 * gap_px)), 2, 15);
    cv::cornerSubPix(gray, corners, cv::Size(w, w), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, std::max(1, options.subpix_max_iterations),
                                      options.subpix_epsilon_px));
  }
  const int needed = std::max(4, options.min_charuco_corners);
  if (static_cast<int>(ids.size()) < needed) {
    result.reason = "only " + std::to_string(ids.size()) + " ChArUco corners of the " + target.ToText() + " board found (" +
                    std::to_string(marker_ids.size()) + " markers), need " + std::to_string(needed);
    return result;
  }
  std::vector<std::size_t> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  for (std::size_t k : order) {
    if (ids[k] < 0 || ids[k] >= target.PointCount() || !std::isfinite(corners[k].x) || !std::isfinite(corners[k].y)) {
      result.corners_px.clear();
      result.point_ids.clear();
      result.reason = "the ChArUco detector returned an invalid corner (id " + std::to_string(ids[k]) + ")";
      return result;
    }
    result.corners_px.emplace_back(corners[k].x, corners[k].y);
    result.point_ids.push_back(ids[k]);
  }
  result.detector = "charuco";
  result.found = true;
  return result;
}

}  // namespace handeye::detection
