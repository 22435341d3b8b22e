#include "handeye/detection/apriltag.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace handeye::detection {
namespace {

// Half-size of the cornerSubPix window: inside the black border cell and the white margin.
int WindowPx(const TargetSpec& target, const std::vector<std::vector<cv::Point2f>>& tags, const DetectorOptions& options) {
  if (options.subpix_window_px > 0) return options.subpix_window_px;
  double tag_px = 0;
  for (const std::vector<cv::Point2f>& m : tags)
    for (std::size_t k = 0; k < 4; ++k) tag_px += cv::norm(m[k] - m[(k + 1) % 4]) / (4.0 * tags.size());
  const double cell_px = tag_px / (target.DictionaryBits() + 2);
  double limit = cell_px;
  if (target.cols * target.rows > 1) limit = std::min(limit, 0.5 * tag_px * target.size_m / target.pitch_m);
  return std::clamp(static_cast<int>(std::lround(0.8 * limit)), 2, 15);
}

}  // namespace

CornerDetection DetectAprilTags(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options) {
  CornerDetection result;
  std::string why;
  if (target.type != TargetType::kAprilTag) {
    result.reason = std::string("not an apriltag target: ") + ToString(target.type);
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
  std::vector<int> tag_ids;
  std::vector<std::vector<cv::Point2f>> tags;
  try {
    const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(target.OpenCvDictionaryId());
    const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
    cv::aruco::detectMarkers(gray, dictionary, tags, tag_ids, params);
  } catch (const cv::Exception& e) {
    result.reason = std::string("AprilTag detection failed: ") + e.what();
    return result;
  }
  // Keep the grid's tags, once each (a duplicate id is ambiguous: both copies are dropped).
  const int n_tags = target.cols * target.rows;
  std::map<int, std::size_t> index;
  std::vector<int> duplicates;
  for (std::size_t i = 0; i < tag_ids.size(); ++i) {
    const int k = tag_ids[i] - target.first_id;
    if (k < 0 || k >= n_tags) continue;
    if (!index.emplace(k, i).second) duplicates.push_back(k);
  }
  for (int k : duplicates) index.erase(k);
  std::vector<std::vector<cv::Point2f>> kept;
  for (const auto& [k, i] : index) kept.push_back(tags[i]);
  if (!kept.empty()) {
    const int w = WindowPx(target, kept, options);
    std::vector<cv::Point2f> all;
    for (const std::vector<cv::Point2f>& t : kept) all.insert(all.end(), t.begin(), t.end());
    cv::cornerSubPix(gray, all, cv::Size(w, w), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, std::max(1, options.subpix_max_iterations),
                                      options.subpix_epsilon_px));
    std::size_t j = 0;
    for (const auto& entry : index) {
      for (int c = 0; c < 4; ++c, ++j) {
        if (!std::isfinite(all[j].x) || !std::isfinite(all[j].y)) continue;
        result.corners_px.emplace_back(all[j].x, all[j].y);
        result.point_ids.push_back(4 * entry.first + c);
      }
    }
  }
  // A single tag needs its four corners; a grid min_charuco_corners (at least 4).
  const int needed = std::min(target.PointCount(), std::max(4, options.min_charuco_corners));
  if (static_cast<int>(result.point_ids.size()) < needed) {
    result.reason = "only " + std::to_string(result.point_ids.size()) + " AprilTag corners of " + target.ToText() + " found (" +
                    std::to_string(index.size()) + " of its tags, " + std::to_string(tag_ids.size()) + " tags in the image" +
                    (duplicates.empty() ? std::string() : ", " + std::to_string(duplicates.size()) + " ids seen twice") +
                    "), need " + std::to_string(needed);
    result.corners_px.clear();
    result.point_ids.clear();
    return result;
  }
  result.detector = "apriltag";
  result.found = true;
  return result;
}

}  // namespace handeye::detection
