#include "handeye/detection/charuco.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "handeye/detection/harris.h"
#include "target_input.h"

namespace handeye::detection {
namespace {

// Gaussian smoothing (1 sigma, px) of the image the saddle is fitted on: enough to make the
// junction smooth over the fitted window, small against the white margin of common boards.
constexpr double kSaddleSmoothingPx = 1.0;

// Where its neighbourhood on the board puts each corner: a homography (RANSAC, threshold
// `limit_px`) from the board positions of the other corners within two squares to their pixels.
// Local, so lens distortion (smooth across a few squares) does not bias it; robust, so one wrong
// marker's corners do not hide each other. No prediction (nullopt) for a corner with fewer than 6
// such neighbours or with neighbours on one line. *limit_px: a quarter of the median image
// distance of grid neighbours (0 when there are too few of them to tell).
std::vector<std::optional<cv::Point2f>> NeighbourPredictions(const TargetSpec& target, const std::vector<cv::Point2f>& corners,
                                                             const std::vector<int>& ids, double* limit_px) {
  const int n = static_cast<int>(ids.size()), row = target.cols - 1;
  std::vector<std::optional<cv::Point2f>> predicted(ids.size());
  *limit_px = 0;
  if (n < 7) return predicted;
  std::vector<double> steps;  // image distance of grid neighbours
  std::vector<int> at(static_cast<std::size_t>(target.PointCount()), -1);
  for (int k = 0; k < n; ++k) at[static_cast<std::size_t>(ids[static_cast<std::size_t>(k)])] = k;
  for (int k = 0; k < n; ++k) {
    const int id = ids[static_cast<std::size_t>(k)];
    if (id % row + 1 < row && at[static_cast<std::size_t>(id + 1)] >= 0)
      steps.push_back(cv::norm(corners[static_cast<std::size_t>(k)] - corners[static_cast<std::size_t>(at[static_cast<std::size_t>(id + 1)])]));
  }
  if (steps.size() < 3) return predicted;
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  *limit_px = 0.25 * steps[steps.size() / 2];
  for (int k = 0; k < n; ++k) {
    const int id = ids[static_cast<std::size_t>(k)];
    std::vector<cv::Point2f> board, image;
    for (int j = 0; j < n; ++j) {
      const int other = ids[static_cast<std::size_t>(j)];
      if (j == k || std::abs(other % row - id % row) > 2 || std::abs(other / row - id / row) > 2) continue;
      board.emplace_back(static_cast<float>(other % row), static_cast<float>(other / row));
      image.push_back(corners[static_cast<std::size_t>(j)]);
    }
    if (board.size() < 6) continue;
    const auto [xmin, xmax] = std::minmax_element(board.begin(), board.end(), [](auto& a, auto& b) { return a.x < b.x; });
    const auto [ymin, ymax] = std::minmax_element(board.begin(), board.end(), [](auto& a, auto& b) { return a.y < b.y; });
    if (xmax->x - xmin->x < 1 || ymax->y - ymin->y < 1) continue;  // all on a line
    const cv::Mat h = cv::findHomography(board, image, cv::RANSAC, *limit_px);
    if (h.empty()) continue;
    std::vector<cv::Point2f> out;
    cv::perspectiveTransform(std::vector<cv::Point2f>{cv::Point2f(static_cast<float>(id % row), static_cast<float>(id / row))}, out, h);
    predicted[static_cast<std::size_t>(k)] = out[0];
  }
  return predicted;
}

// Each corner's refinement window (half-size, px): 0.8 of the white margin between the corner
// and its markers, clamped to [2, 15]. The margin's width is taken from the distance to the
// nearest corner of each of its markers found (the width times sqrt 2 on the board), so the
// window follows the local scale of a tilted board, and at most from the median marker side (a
// marker found in the wrong place must not open a corner's window onto the markers).
// options.subpix_window_px > 0 sets every window.
std::vector<int> RefinementWindows(const TargetSpec& target, const cv::aruco::CharucoBoard& board,
                                   const std::vector<std::vector<cv::Point2f>>& markers, const std::vector<int>& marker_ids,
                                   const std::vector<cv::Point2f>& corners, const std::vector<int>& ids, const DetectorOptions& options) {
  std::vector<int> windows(ids.size(), options.subpix_window_px);
  if (options.subpix_window_px > 0) return windows;
  std::vector<double> sides;
  for (const std::vector<cv::Point2f>& m : markers)
    for (std::size_t k = 0; k < 4; ++k) sides.push_back(cv::norm(m[k] - m[(k + 1) % 4]));
  std::nth_element(sides.begin(), sides.begin() + static_cast<long>(sides.size() / 2), sides.end());
  const double median_gap_px = sides.empty() ? 0 : sides[sides.size() / 2] * (target.pitch_m - target.size_m) / (2.0 * target.size_m);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    double gap_px = median_gap_px;
    const std::size_t id = static_cast<std::size_t>(ids[k]);
    for (std::size_t j = 0; id < board.nearestMarkerIdx.size() && j < board.nearestMarkerIdx[id].size(); ++j) {
      const int marker = board.ids[static_cast<std::size_t>(board.nearestMarkerIdx[id][j])];
      const auto it = std::find(marker_ids.begin(), marker_ids.end(), marker);
      if (it == marker_ids.end()) continue;
      const cv::Point2f& c = markers[static_cast<std::size_t>(it - marker_ids.begin())][static_cast<std::size_t>(board.nearestMarkerCorners[id][j])];
      gap_px = std::min(gap_px, cv::norm(c - corners[k]) / std::sqrt(2.0));
    }
    windows[k] = std::clamp(static_cast<int>(std::lround(0.8 * gap_px)), 2, 15);
  }
  return windows;
}

// One corner onto the X-junction: cornerSubPix in the white margin (from OpenCV's interpolated
// corner, 0.5 px off), then the saddle point of the smoothed image in the same window
// (harris.h RefineSaddlePoint). cornerSubPix alone, in a window of 2-5 px, keeps a bias of up to
// 0.3 px that depends on where the corner falls in its pixel (its bilinear samples of a sharp
// junction are not symmetric about it); the smoothed junction is point-symmetric about the
// corner (the markers' black borders, too, sit symmetrically about it), so the fitted saddle is
// unbiased. When the fit is not a saddle or moves further than the window, cornerSubPix's corner
// stays (the neighbourhood check below judges it).
cv::Point2f RefineCorner(const cv::Mat& gray, const cv::Mat& smoothed, int w, const DetectorOptions& options, cv::Point2f corner) {
  std::vector<cv::Point2f> one{corner};
  cv::cornerSubPix(gray, one, cv::Size(w, w), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, std::max(1, options.subpix_max_iterations),
                                    options.subpix_epsilon_px));
  Eigen::Vector2d p(one[0].x, one[0].y);
  if (RefineSaddlePoint(smoothed, w, 0.1 * options.subpix_epsilon_px, std::max(1, options.subpix_max_iterations), w, &p, nullptr))
    return cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return one[0];
}

// The corners against their neighbourhood (NeighbourPredictions): a corner more than a pixel from
// where its neighbours put it (OpenCV's interpolation occasionally starts one 2-4 px along an
// edge, where the small window cannot bring it back) is refined again from that prediction; a
// corner still more than a quarter of a square from it is not where its id says and is dropped.
// Returns the number dropped.
int CheckAgainstNeighbours(const TargetSpec& target, const cv::Mat& gray, const cv::Mat& smoothed, const std::vector<int>& windows,
                           const DetectorOptions& options, std::vector<cv::Point2f>* corners, std::vector<int>* ids) {
  double limit = 0;
  std::vector<std::optional<cv::Point2f>> predicted = NeighbourPredictions(target, *corners, *ids, &limit);
  bool reseeded = false;
  for (std::size_t k = 0; k < ids->size(); ++k) {
    if (!predicted[k] || cv::norm(*predicted[k] - (*corners)[k]) <= 1.0) continue;
    (*corners)[k] = RefineCorner(gray, smoothed, windows[k], options, *predicted[k]);
    reseeded = true;
  }
  if (reseeded) predicted = NeighbourPredictions(target, *corners, *ids, &limit);
  std::vector<cv::Point2f> kept_corners;
  std::vector<int> kept_ids;
  for (std::size_t k = 0; k < ids->size(); ++k) {
    if (predicted[k] && cv::norm(*predicted[k] - (*corners)[k]) > limit) continue;
    kept_corners.push_back((*corners)[k]);
    kept_ids.push_back((*ids)[k]);
  }
  const int dropped = static_cast<int>(ids->size() - kept_ids.size());
  *corners = std::move(kept_corners);
  *ids = std::move(kept_ids);
  return dropped;
}

}  // namespace

CornerDetection DetectCharuco(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options) {
  CornerDetection result;
  const cv::Mat gray = CheckedGray(image, target, target.type == TargetType::kCharuco, "a charuco board", &result.reason);
  if (gray.empty()) return result;
  std::vector<int> marker_ids;
  std::vector<std::vector<cv::Point2f>> markers, rejected;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::Ptr<cv::aruco::CharucoBoard> board;
  try {
    const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(target.OpenCvDictionaryId());
    board = cv::aruco::CharucoBoard::create(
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
  std::vector<int> windows;
  cv::Mat smoothed;
  if (!corners.empty()) {
    windows = RefinementWindows(target, *board, markers, marker_ids, corners, ids, options);
    gray.convertTo(smoothed, CV_32F);
    cv::GaussianBlur(smoothed, smoothed, cv::Size(0, 0), kSaddleSmoothingPx);
    for (std::size_t k = 0; k < corners.size(); ++k) corners[k] = RefineCorner(gray, smoothed, windows[k], options, corners[k]);
  }
  // Ids out of range are reported below; the check needs valid ones.
  int dropped = 0;
  if (std::all_of(ids.begin(), ids.end(), [&](int id) { return id >= 0 && id < target.PointCount(); }))
    dropped = CheckAgainstNeighbours(target, gray, smoothed, windows, options, &corners, &ids);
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
