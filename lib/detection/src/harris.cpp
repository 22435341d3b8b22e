#include "handeye/detection/harris.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace handeye::detection {
namespace {

// Least-squares fit of f(x, y) = a x^2 + b xy + c y^2 + d x + e y + g on the integer offsets
// [-w, w]^2: the pseudo-inverse rows of (a, b, c, d, e) for the (2w+1)^2 samples, row-major.
const Eigen::MatrixXd& QuadricFit(int w) {
  static thread_local std::vector<Eigen::MatrixXd> cache;
  if (static_cast<int>(cache.size()) <= w) cache.resize(static_cast<std::size_t>(w) + 1);
  Eigen::MatrixXd& fit = cache[static_cast<std::size_t>(w)];
  if (fit.size() == 0) {
    const int n = (2 * w + 1) * (2 * w + 1);
    Eigen::MatrixXd a(n, 6);
    int r = 0;
    for (int y = -w; y <= w; ++y)
      for (int x = -w; x <= w; ++x, ++r) a.row(r) << x * x, x * y, y * y, x, y, 1.0;
    fit = a.completeOrthogonalDecomposition().pseudoInverse();
  }
  return fit;
}

}  // namespace

cv::Mat HarrisResponse(const cv::Mat& gray8, const HarrisOptions& options) {
  cv::Mat response;
  cv::cornerHarris(gray8, response, options.block_size, options.aperture, options.k);
  return response;
}

bool RefineSaddlePoint(const cv::Mat& smoothed, int w, double epsilon_px, int max_iterations,
                       double max_move_px, Eigen::Vector2d* corner_px, std::string* why) {
  const Eigen::MatrixXd& fit = QuadricFit(w);
  Eigen::Vector2d p = *corner_px;
  const Eigen::Vector2d start = p;
  cv::Mat patch;
  Eigen::VectorXd f((2 * w + 1) * (2 * w + 1));
  for (int it = 0; it < std::max(1, max_iterations); ++it) {
    if (!(p.x() - w >= 0 && p.y() - w >= 0 && p.x() + w <= smoothed.cols - 1 &&
          p.y() + w <= smoothed.rows - 1)) {
      if (why) *why = "refinement window leaves the image";
      return false;
    }
    // Bilinear samples at p + (x, y), so the window is centred on the current estimate.
    cv::getRectSubPix(smoothed, cv::Size(2 * w + 1, 2 * w + 1),
                      cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())), patch, CV_32F);
    for (int y = 0, k = 0; y < patch.rows; ++y)
      for (int x = 0; x < patch.cols; ++x, ++k) f(k) = patch.at<float>(y, x);
    const Eigen::VectorXd c = fit * f;  // a, b, c, d, e, g
    Eigen::Matrix2d h;
    h << 2 * c(0), c(1), c(1), 2 * c(2);
    if (!(h.determinant() < 0)) {
      if (why) *why = "the intensity around the corner is not a saddle (no X-junction)";
      return false;
    }
    const Eigen::Vector2d step = -h.inverse() * Eigen::Vector2d(c(3), c(4));
    if (!step.allFinite()) {
      if (why) *why = "non-finite refinement step";
      return false;
    }
    p += step;
    if ((p - start).norm() > max_move_px) {
      if (why) *why = "refinement moved the corner too far from its Harris maximum";
      return false;
    }
    if (step.norm() < epsilon_px) break;
  }
  *corner_px = p;
  return true;
}

CornerDetection DetectChessboardHarris(const cv::Mat& image, const BoardSpec& board,
                                       const DetectorOptions& detector, const HarrisOptions& options) {
  CornerDetection result = DetectChessboard(image, board, detector);
  if (!result.found) return result;
  const cv::Mat gray = ToGray8(image);
  const cv::Mat response = HarrisResponse(gray, options);
  cv::Mat smoothed;
  gray.convertTo(smoothed, CV_32F);
  if (options.smoothing_sigma_px > 0)
    cv::GaussianBlur(smoothed, smoothed, cv::Size(0, 0), options.smoothing_sigma_px);
  const double spacing = MinCornerSpacingPx(result.corners_px, board);
  const int radius = std::max(1, static_cast<int>(std::floor(options.search_fraction * spacing)));
  const int w = options.refine_half_window_px > 0
                    ? options.refine_half_window_px
                    : std::clamp(static_cast<int>(std::lround(0.25 * spacing)), 2, 6);
  for (std::size_t k = 0; k < result.corners_px.size(); ++k) {
    Eigen::Vector2d& c = result.corners_px[k];
    // Harris maximum within `radius` of the detector's corner (integer pixel).
    const int cu = static_cast<int>(std::lround(c.x())), cv_ = static_cast<int>(std::lround(c.y()));
    float best = -std::numeric_limits<float>::infinity();
    Eigen::Vector2d peak = c;
    for (int v = std::max(0, cv_ - radius); v <= std::min(response.rows - 1, cv_ + radius); ++v) {
      for (int u = std::max(0, cu - radius); u <= std::min(response.cols - 1, cu + radius); ++u) {
        if ((u - cu) * (u - cu) + (v - cv_) * (v - cv_) > radius * radius) continue;
        const float r = response.at<float>(v, u);
        if (r > best) {
          best = r;
          peak = Eigen::Vector2d(u, v);
        }
      }
    }
    if (!(best > 0)) {
      std::ostringstream os;
      os << "corner " << k << ": no positive Harris response near (" << c.x() << ", " << c.y() << ")";
      return CornerDetection{false, "", os.str(), {}, result.grid_irregularity, {}};
    }
    std::string why;
    Eigen::Vector2d refined = peak;
    // The Harris maximum of a foreshortened corner can sit a pixel or two off the X-junction, so
    // the refinement may move up to the search diameter; the result must stay within the search
    // radius of the detector's corner.
    if (RefineSaddlePoint(smoothed, w, options.refine_epsilon_px, options.refine_max_iterations,
                          2.0 * radius, &refined, &why) &&
        (refined - c).norm() > radius) {
      std::ostringstream os;
      os << "the refined corner is " << (refined - c).norm() << " px from the detector's (search radius "
         << radius << " px)";
      why = os.str();
    }
    if (!why.empty()) {
      std::ostringstream os;
      os << "corner " << k << " at (" << peak.x() << ", " << peak.y() << "): " << why;
      return CornerDetection{false, "", os.str(), {}, result.grid_irregularity, {}};
    }
    c = refined;
  }
  result.detector = "harris+" + result.detector;
  return result;
}

}  // namespace handeye::detection
