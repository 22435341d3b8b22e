#include "handeye/detection/apriltag.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Eigenvalues>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace handeye::detection {
namespace {

// Bilinear sample of a CV_32F image; false outside.
bool Sample(const cv::Mat& img, double u, double v, double* value) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= img.cols || v0 + 1 >= img.rows) return false;
  const double a = u - u0, b = v - v0;
  const float* r0 = img.ptr<float>(v0);
  const float* r1 = img.ptr<float>(v0 + 1);
  *value = (1 - b) * ((1 - a) * r0[u0] + a * r0[u0 + 1]) + b * ((1 - a) * r1[u0] + a * r1[u0 + 1]);
  return true;
}

// The outer edge of a tag's black border between corners a and b, as a line n.x = d (n unit):
// along the middle 70 % of the edge, the edge's position on each normal profile (+- reach px) is
// the centroid of the intensity gradient's magnitude; a total-least-squares line through those
// positions. False when too few profiles are inside the image.
bool FitEdge(const cv::Mat& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double reach, Eigen::Vector3d* line) {
  const Eigen::Vector2d dir = (b - a).normalized(), normal(-dir.y(), dir.x());
  const double length = (b - a).norm();
  const int samples = std::max(4, static_cast<int>(length));
  const double step = 0.25;
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2d p = a + (0.15 + 0.7 * (i + 0.5) / samples) * (b - a);
    std::vector<double> offsets, gradients;
    bool inside = true;
    for (double s = -reach; s <= reach + 1e-9 && inside; s += step) {
      double lo = 0, hi = 0;
      inside = Sample(img, p.x() + (s - step) * normal.x(), p.y() + (s - step) * normal.y(), &lo) &&
               Sample(img, p.x() + (s + step) * normal.x(), p.y() + (s + step) * normal.y(), &hi);
      offsets.push_back(s);
      gradients.push_back(std::abs(hi - lo));
    }
    if (!inside) continue;
    // Gradients below a fifth of the profile's largest are noise on the flat paper and ink.
    const double noise_floor = 0.2 * *std::max_element(gradients.begin(), gradients.end());
    double wsum = 0, ssum = 0;
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const double w = std::max(0.0, gradients[k] - noise_floor);
      wsum += w;
      ssum += w * offsets[k];
    }
    if (wsum > 0) points.push_back(p + (ssum / wsum) * normal);
  }
  if (points.size() < 4) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& q : points) mean += q / static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& q : points) scatter += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const Eigen::Vector2d n = eig.eigenvectors().col(0);  // smallest: the line's normal
  *line = Eigen::Vector3d(n.x(), n.y(), n.dot(mean));
  return true;
}

// Refines a tag's four corners to the intersections of its fitted outer edges; the corners stay
// as detected when an edge cannot be fitted or an intersection moves a corner by more than `reach`.
void RefineTagCorners(const cv::Mat& img, double reach, std::vector<cv::Point2f>* corners) {
  Eigen::Vector2d c[4];
  for (int j = 0; j < 4; ++j) c[j] = Eigen::Vector2d((*corners)[j].x, (*corners)[j].y);
  Eigen::Vector3d edge[4];
  for (int j = 0; j < 4; ++j)
    if (!FitEdge(img, c[j], c[(j + 1) % 4], reach, &edge[j])) return;
  Eigen::Vector2d refined[4];
  for (int j = 0; j < 4; ++j) {
    // Corner j is where edge j - 1 (from corner j - 1) meets edge j.
    const Eigen::Vector3d& l1 = edge[(j + 3) % 4];
    const Eigen::Vector3d& l2 = edge[j];
    const double det = l1.x() * l2.y() - l1.y() * l2.x();
    if (std::abs(det) < 1e-6) return;
    refined[j] = Eigen::Vector2d((l1.z() * l2.y() - l1.y() * l2.z()) / det, (l1.x() * l2.z() - l1.z() * l2.x()) / det);
    if (!refined[j].allFinite() || (refined[j] - c[j]).norm() > reach) return;
  }
  for (int j = 0; j < 4; ++j) (*corners)[j] = cv::Point2f(static_cast<float>(refined[j].x()), static_cast<float>(refined[j].y()));
}

// Reach of the edge profiles: inside the tag's black border cell and, for grids, half the white
// gap to the next tag (0.8 of the smaller in pixels), at least 1.5 px.
double ReachPx(const TargetSpec& target, const std::vector<cv::Point2f>& tag) {
  double tag_px = 0;
  for (std::size_t k = 0; k < 4; ++k) tag_px += cv::norm(tag[k] - tag[(k + 1) % 4]) / 4.0;
  double limit = tag_px / (target.DictionaryBits() + 2);
  if (target.cols * target.rows > 1) limit = std::min(limit, 0.5 * tag_px * target.size_m / target.pitch_m);
  return std::max(1.5, 0.45 * limit);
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
  // Keep the grid's tags, once each. The contour search may return one printed tag twice (nested
  // candidate quads under sensor noise): the same id with every corner within a tenth of the
  // tag's edge of the other's is one tag, kept once. Two copies elsewhere are ambiguous: both are
  // dropped.
  const int n_tags = target.cols * target.rows;
  std::map<int, std::size_t> index;
  std::vector<int> duplicates;
  auto same_tag = [&](std::size_t a, std::size_t b) {
    double edge = 0, gap = 0;
    for (std::size_t c = 0; c < 4; ++c) {
      edge = std::max(edge, static_cast<double>(cv::norm(tags[a][c] - tags[a][(c + 1) % 4])));
      gap = std::max(gap, static_cast<double>(cv::norm(tags[a][c] - tags[b][c])));
    }
    return gap < 0.1 * edge;
  };
  for (std::size_t i = 0; i < tag_ids.size(); ++i) {
    const int k = tag_ids[i] - target.first_id;
    if (k < 0 || k >= n_tags) continue;
    const auto [at, fresh] = index.emplace(k, i);
    if (!fresh && !same_tag(at->second, i)) duplicates.push_back(k);
  }
  for (int k : duplicates) index.erase(k);
  if (options.subpix_window_px > 0 && !index.empty()) {
    std::vector<cv::Point2f> all;
    for (const auto& entry : index) all.insert(all.end(), tags[entry.second].begin(), tags[entry.second].end());
    cv::cornerSubPix(gray, all, cv::Size(options.subpix_window_px, options.subpix_window_px), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, std::max(1, options.subpix_max_iterations),
                                      options.subpix_epsilon_px));
    std::size_t j = 0;
    for (const auto& entry : index)
      for (int c = 0; c < 4; ++c) tags[entry.second][static_cast<std::size_t>(c)] = all[j++];
  } else if (!index.empty()) {
    cv::Mat smooth;
    gray.convertTo(smooth, CV_32F);
    // Twice: the second pass centres the profiles on the edges the first one found.
    for (const auto& entry : index)
      for (int pass = 0; pass < 2; ++pass) RefineTagCorners(smooth, ReachPx(target, tags[entry.second]), &tags[entry.second]);
  }
  for (const auto& entry : index) {
    for (int c = 0; c < 4; ++c) {
      const cv::Point2f& p = tags[entry.second][static_cast<std::size_t>(c)];
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      result.corners_px.emplace_back(p.x, p.y);
      result.point_ids.push_back(4 * entry.first + c);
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
