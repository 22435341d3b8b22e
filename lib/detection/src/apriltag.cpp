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

// The outer edge of a tag's black border between corners a and b, as a line n.x = d (n unit),
// found from a start pixels off: along the middle 70 % of the edge, the edge's position on each normal profile (+- reach px) is
// the centroid of the intensity gradient's magnitude; a total-least-squares line through those
// positions. False when too few profiles are inside the image.
bool FitEdgeCentroid(const cv::Mat& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double reach, Eigen::Vector3d* line) {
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

// The same edge to sub-pixel accuracy, from the pixels themselves: over the middle 70 % of the
// edge and within `reach` of it, a blurred step I = mu + h erf((n.p - d) / (sqrt(2) s)) fitted by
// Gauss-Newton in (angle of n, d, mu, h, s) from the line through a and b. A gradient centroid
// on interpolated samples is pulled towards pixel centres on sharp edges (0.1-0.2 px on edges
// near a pixel row or column); the fit is not, and a symmetric blur or pixel footprint that the
// erf does not model exactly changes the fitted s, not d. False when fewer than 12 pixels are in
// the image, the fit does not converge, or the step is flat or wider than half the window.
bool FitEdgeStep(const cv::Mat& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double reach, Eigen::Vector3d* line) {
  const Eigen::Vector2d dir = (b - a).normalized(), normal0(-dir.y(), dir.x());
  const double length = (b - a).norm();
  std::vector<Eigen::Vector2d> p;
  std::vector<double> value;
  const double pad = reach + 1;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - pad)));
  const int x1 = std::min(img.cols - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + pad)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - pad)));
  const int y1 = std::min(img.rows - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + pad)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d q(x, y);
      const double along = (q - a).dot(dir) / length, across = (q - a).dot(normal0);
      if (along < 0.15 || along > 0.85 || std::abs(across) > reach) continue;
      p.push_back(q);
      value.push_back(img.at<float>(y, x));
    }
  }
  if (p.size() < 12) return false;
  const double root2 = std::sqrt(2.0);
  double phi = std::atan2(normal0.y(), normal0.x()), d = normal0.dot(a), s = 0.5;
  // mu and h for the starting line: linear least squares.
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Vector2d atb = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Eigen::Vector2d row(1.0, std::erf((normal0.dot(p[k]) - d) / (root2 * s)));
    ata += row * row.transpose();
    atb += row * value[k];
  }
  if (std::abs(ata.determinant()) < 1e-9) return false;
  const Eigen::Vector2d start = ata.ldlt().solve(atb);
  double mu = start(0), h = start(1);
  // Levenberg-Marquardt: an edge on a pixel boundary without blur is a step of almost no width,
  // whose position between the two pixel centres the pixels barely tell; the damping keeps the
  // steps there small, and the fit ends where the cost stops falling.
  using Vector5d = Eigen::Matrix<double, 5, 1>;
  auto cost = [&](const Vector5d& x) {
    const Eigen::Vector2d n(std::cos(x(0)), std::sin(x(0)));
    double sum = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double r = value[k] - (x(2) + x(3) * std::erf((n.dot(p[k]) - x(1)) / (root2 * x(4))));
      sum += r * r;
    }
    return sum;
  };
  Vector5d x;
  x << phi, d, mu, h, s;
  double current = cost(x), lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < 50 && !converged; ++it) {
    const Eigen::Vector2d n(std::cos(x(0)), std::sin(x(0))), dn(-std::sin(x(0)), std::cos(x(0)));
    Eigen::Matrix<double, 5, 5> jtj = Eigen::Matrix<double, 5, 5>::Zero();
    Vector5d jtr = Vector5d::Zero();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double z = (n.dot(p[k]) - x(1)) / (root2 * x(4));
      const double e = std::erf(z), g = x(3) * (2.0 / std::sqrt(M_PI)) * std::exp(-z * z) / (root2 * x(4));
      Vector5d j;
      j << g * dn.dot(p[k]), -g, 1.0, e, -g * (n.dot(p[k]) - x(1)) / x(4);
      jtj += j * j.transpose();
      jtr += j * (value[k] - (x(2) + x(3) * e));
    }
    for (; lambda < 1e10; lambda *= 4) {
      Eigen::Matrix<double, 5, 5> damped = jtj;
      damped.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      Vector5d trial = x + damped.ldlt().solve(jtr);
      trial(4) = std::clamp(trial(4), 0.05, reach);
      if (!trial.allFinite()) continue;
      const double next = cost(trial);
      if (next > current) continue;
      converged = std::abs(trial(1) - x(1)) < 1e-5 && std::abs(trial(0) - x(0)) * length < 1e-5;
      x = trial;
      current = next;
      lambda = std::max(1e-6, lambda / 3);
      break;
    }
    if (lambda >= 1e10) converged = true;  // no step lowers the cost: at the minimum
  }
  if (!converged && x(4) < 0.25) return FitEdgeCentroid(img, a, b, reach, line);
  phi = x(0);
  d = x(1);
  h = x(3);
  s = x(4);
  if (!converged || std::abs(h) < 1.0 || s >= 0.5 * reach) return false;
  *line = Eigen::Vector3d(std::cos(phi), std::sin(phi), d);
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

// Refines a tag's four corners: first with the gradient-centroid edges (they find the edge from
// a start pixels off), then with the fitted steps. False, and the corners unchanged, when either
// does not settle within `limit` of the detected corners.
bool RefineTagCorners(const cv::Mat& img, double reach, double limit, std::vector<cv::Point2f>* corners) {
  Eigen::Vector2d start[4], c[4];
  for (int j = 0; j < 4; ++j) start[j] = c[j] = Eigen::Vector2d((*corners)[j].x, (*corners)[j].y);
  if (!Settle(img, FitEdgeCentroid, reach, limit, start, c) || !Settle(img, FitEdgeStep, reach, limit, start, c)) return false;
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
