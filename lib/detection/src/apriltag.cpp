#include "handeye/detection/apriltag.h"
#include "target_input.h"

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

// The edge's offset along one normal profile (samples `offsets`, `step` apart, with the signed
// intensity differences `diffs` across each): first the centroid of the gradient's magnitude
// above a fifth of its largest (gradients below that are noise on the flat paper and ink), which
// finds the edge; then the centroid of the signed gradient within 2.5 of that first centroid's
// spread (at least 1.5 px) about the estimate, three times re-centred, its window's ends tapered
// over one sample. The first alone is biased by up to 0.2 px on sharp edges, depending on where
// the edge falls in its pixel (the floor cuts the two pixel intervals the edge's gradient spans
// unequally); the signed centroid of a whole transition is its area-sampled position, with no
// floor to cut it, and flat noise has zero mean in it. Where the window does not hold most of the
// transition (noise), or the estimate leaves it, the first centroid stays. False when the profile
// has no edge.
bool EdgeOffset(const std::vector<double>& offsets, const std::vector<double>& diffs, double step, double* offset) {
  double largest = 0, total = 0;
  for (double d : diffs) {
    largest = std::max(largest, std::abs(d));
    total += d;
  }
  const double noise_floor = 0.2 * largest, sign = total < 0 ? -1.0 : 1.0;
  double wsum = 0, ssum = 0;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    const double w = std::max(0.0, std::abs(diffs[k]) - noise_floor);
    wsum += w;
    ssum += w * offsets[k];
  }
  if (!(wsum > 0)) return false;
  double centre = ssum / wsum, spread = 0;
  for (std::size_t k = 0; k < offsets.size(); ++k)
    spread += std::max(0.0, std::abs(diffs[k]) - noise_floor) * (offsets[k] - centre) * (offsets[k] - centre);
  const double half_window = std::max(1.5, 2.5 * std::sqrt(spread / wsum));
  const double found = centre;
  for (int it = 0; it < 3; ++it) {
    double ws = 0, ss = 0;
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const double taper = std::clamp((half_window - std::abs(offsets[k] - centre)) / step + 0.5, 0.0, 1.0);
      ws += taper * sign * diffs[k];
      ss += taper * sign * diffs[k] * offsets[k];
    }
    // The window must hold most of the transition (the profile's whole signed sum); on a profile
    // that noise dominates it may not, and the first centroid stays.
    if (!(ws > 0.5 * std::abs(total))) {
      centre = found;
      break;
    }
    centre = ss / ws;
  }
  *offset = std::abs(centre - found) <= half_window ? centre : found;
  return true;
}

// The outer edge of a tag's black border between corners a and b, as a line n.x = d (n unit),
// found from a start pixels off: along the middle 70 % of the edge, the edge's position on each
// normal profile (+- reach px, EdgeOffset); a total-least-squares line through those positions.
// False when too few profiles are inside the image.
bool FitEdgeCentroid(const cv::Mat& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double reach, Eigen::Vector3d* line) {
  const Eigen::Vector2d dir = (b - a).normalized(), normal(-dir.y(), dir.x());
  const double length = (b - a).norm();
  const int samples = std::max(4, static_cast<int>(length));
  const double step = 0.25;
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2d p = a + (0.15 + 0.7 * (i + 0.5) / samples) * (b - a);
    std::vector<double> offsets, diffs;
    bool inside = true;
    for (double s = -reach; s <= reach + 1e-9 && inside; s += step) {
      double lo = 0, hi = 0;
      inside = Sample(img, p.x() + (s - step) * normal.x(), p.y() + (s - step) * normal.y(), &lo) &&
               Sample(img, p.x() + (s + step) * normal.x(), p.y() + (s + step) * normal.y(), &hi);
      offsets.push_back(s);
      diffs.push_back(hi - lo);
    }
    double offset = 0;
    if (inside && EdgeOffset(offsets, diffs, step, &offset)) points.push_back(p + offset * normal);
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

using EdgeFit = bool (*)(const cv::Mat&, const Eigen::Vector2d&, const Eigen::Vector2d&, double, Eigen::Vector3d*);

// Moves the corners c to the intersections of the edges `fit` finds through them, again from the
// moved corners until they move less than a hundredth of a pixel (at most eight passes: each
// pass centres the edge window on the edges the previous one found). False when an edge cannot
// be fitted, the passes do not settle, or a corner ends farther than `limit` from `start`.
bool Settle(const cv::Mat& img, EdgeFit fit, double reach, double limit, const Eigen::Vector2d* start, Eigen::Vector2d* c) {
  for (int pass = 0; pass < 8; ++pass) {
    Eigen::Vector3d edge[4];
    for (int j = 0; j < 4; ++j)
      if (!fit(img, c[j], c[(j + 1) % 4], reach, &edge[j])) return false;
    double moved = 0;
    Eigen::Vector2d refined[4];
    for (int j = 0; j < 4; ++j) {
      // Corner j is where edge j - 1 (from corner j - 1) meets edge j.
      const Eigen::Vector3d& l1 = edge[(j + 3) % 4];
      const Eigen::Vector3d& l2 = edge[j];
      const double det = l1.x() * l2.y() - l1.y() * l2.x();
      if (std::abs(det) < 1e-6) return false;
      refined[j] = Eigen::Vector2d((l1.z() * l2.y() - l1.y() * l2.z()) / det, (l1.x() * l2.z() - l1.z() * l2.x()) / det);
      if (!refined[j].allFinite() || (refined[j] - start[j]).norm() > limit) return false;
      moved = std::max(moved, (refined[j] - c[j]).norm());
    }
    for (int j = 0; j < 4; ++j) c[j] = refined[j];
    if (moved < 0.01) return true;
  }
  return false;
}

// Refines a tag's four corners to the intersections of their centroid edges (FitEdgeCentroid: they
// find the edge from a start pixels off and place it without pixel-phase bias). False, and the
// corners unchanged, when they do not settle within `limit` of the detected corners.
bool RefineTagCorners(const cv::Mat& img, double reach, double limit, std::vector<cv::Point2f>* corners) {
  Eigen::Vector2d start[4], c[4];
  for (int j = 0; j < 4; ++j) start[j] = c[j] = Eigen::Vector2d((*corners)[j].x, (*corners)[j].y);
  if (!Settle(img, FitEdgeCentroid, reach, limit, start, c)) return false;
  for (int j = 0; j < 4; ++j) (*corners)[j] = cv::Point2f(static_cast<float>(c[j].x()), static_cast<float>(c[j].y()));
  return true;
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
  const cv::Mat gray = CheckedGray(image, target, target.type == TargetType::kAprilTag, "an apriltag target", &result.reason);
  if (gray.empty()) return result;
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
    // A tag whose corners do not refine is dropped: its detected corners can be pixels off.
    std::vector<int> unrefined;
    for (const auto& entry : index) {
      const double reach = ReachPx(target, tags[entry.second]);
      if (!RefineTagCorners(smooth, reach, 2 * reach, &tags[entry.second])) unrefined.push_back(entry.first);
    }
    for (int k : unrefined) index.erase(k);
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
