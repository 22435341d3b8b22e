#include "handeye/detection/charuco.h"

#include <algorithm>
#include <numeric>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace handeye::detection {
namespace {

// Drops the corners that their neighbourhood on the board contradicts: for each corner, a
// homography (RANSAC) from the board positions of the other corners within two squares to their
// pixels predicts it; a corner farther than a quarter of a square (in the image) from its
// prediction is not where its id says. Local, so lens distortion (smooth across a few squares)
// is no outlier; robust, so one wrong marker's corners do not hide each other. A corner with
// fewer than 6 such neighbours, or with neighbours on one line, is kept as found. Returns the number dropped.
int DropInconsistentCorners(const TargetSpec& target, std::vector<cv::Point2f>* corners, std::vector<int>* ids) {
  const int n = static_cast<int>(ids->size()), row = target.cols - 1;
  if (n < 7) return 0;
  std::vector<double> steps;  // image distance of grid neighbours
  std::vector<int> at(static_cast<std::size_t>(target.PointCount()), -1);
  for (int k = 0; k < n; ++k) at[static_cast<std::size_t>((*ids)[static_cast<std::size_t>(k)])] = k;
  for (int k = 0; k < n; ++k) {
    const int id = (*ids)[static_cast<std::size_t>(k)];
    if (id % row + 1 < row && at[static_cast<std::size_t>(id + 1)] >= 0)
      steps.push_back(cv::norm((*corners)[static_cast<std::size_t>(k)] - (*corners)[static_cast<std::size_t>(at[static_cast<std::size_t>(id + 1)])]));
  }
  if (steps.size() < 3) return 0;
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  const double limit = 0.25 * steps[steps.size() / 2];
  std::vector<bool> keep(static_cast<std::size_t>(n), true);
  for (int k = 0; k < n; ++k) {
    const int id = (*ids)[static_cast<std::size_t>(k)];
    std::vector<cv::Point2f> board, image;
    for (int j = 0; j < n; ++j) {
      const int other = (*ids)[static_cast<std::size_t>(j)];
      if (j == k || std::abs(other % row - id % row) > 2 || std::abs(other / row - id / row) > 2) continue;
      board.emplace_back(static_cast<float>(other % row), static_cast<float>(other / row));
      image.push_back((*corners)[static_cast<std::size_t>(j)]);
    }
    const auto [xmin, xmax] = std::minmax_element(board.begin(), board.end(), [](auto& a, auto& b) { return a.x < b.x; });
    const auto [ymin, ymax] = std::minmax_element(board.begin(), board.end(), [](auto& a, auto& b) { return a.y < b.y; });
    if (board.size() < 6 || xmax->x - xmin->x < 1 || ymax->y - ymin->y < 1) continue;  // none on a line
    const cv::Mat h = cv::findHomography(board, image, cv::RANSAC, limit);
    if (h.empty()) continue;
    std::vector<cv::Point2f> predicted;
    cv::perspectiveTransform(std::vector<cv::Point2f>{cv::Point2f(static_cast<float>(id % row), static_cast<float>(id / row))},
                             predicted, h);
    if (cv::norm(predicted[0] - (*corners)[static_cast<std::size_t>(k)]) > limit) keep[static_cast<std::size_t>(k)] = false;
  }
  std::vector<cv::Point2f> kept_corners;
  std::vector<int> kept_ids;
  for (int k = 0; k < n; ++k) {
    if (!keep[static_cast<std::size_t>(k)]) continue;
    kept_corners.push_back((*corners)[static_cast<std::size_t>(k)]);
    kept_ids.push_back((*ids)[static_cast<std::size_t>(k)]);
  }
  const int dropped = n - static_cast<int>(kept_ids.size());
  *corners = std::move(kept_corners);
  *ids = std::move(kept_ids);
  return dropped;
}

}  // namespace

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
  // Ids out of range are reported below; the check needs valid ones.
  int dropped = 0;
  if (std::all_of(ids.begin(), ids.end(), [&](int id) { return id >= 0 && id < target.PointCount(); }))
    dropped = DropInconsistentCorners(target, &corners, &ids);
  const int needed = std::max(4, options.min_charuco_corners);
  if (static_cast<int>(ids.size()) < needed) {
    result.reason = "only " + std::to_string(ids.size()) + " ChArUco corners of the " + target.ToText() + " board found (" +
                    std::to_string(marker_ids.size()) + " markers" +
                    (dropped ? ", " + std::to_string(dropped) + " dropped as out of place" : std::string()) + "), need " +
                    std::to_string(needed);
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
