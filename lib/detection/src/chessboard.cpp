#include "handeye/detection/chessboard.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace handeye::detection {
namespace {

using Corners = std::vector<cv::Point2f>;

// Smallest distance between horizontally or vertically adjacent corners, px.
double MinSpacingPx(const Corners& c, const BoardSpec& board) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < board.rows; ++r) {
    for (int col = 0; col < board.cols; ++col) {
      const cv::Point2f p = c[static_cast<std::size_t>(r * board.cols + col)];
      if (col + 1 < board.cols)
        best = std::min(best, cv::norm(c[static_cast<std::size_t>(r * board.cols + col + 1)] - p));
      if (r + 1 < board.rows)
        best = std::min(best, cv::norm(c[static_cast<std::size_t>((r + 1) * board.cols + col)] - p));
    }
  }
  return best;
}

int SubpixHalfWindow(const Corners& c, const BoardSpec& board, const DetectorOptions& options) {
  if (options.subpix_window_px > 0) return options.subpix_window_px;
  const double spacing = MinSpacingPx(c, board);
  if (!std::isfinite(spacing)) return 2;
  return std::clamp(static_cast<int>(std::lround(0.35 * spacing)), 2, 15);
}

void RefineSubpix(const cv::Mat& gray, Corners* corners, const BoardSpec& board,
                  const DetectorOptions& options) {
  const int w = SubpixHalfWindow(*corners, board, options);
  cv::cornerSubPix(gray, *corners, cv::Size(w, w), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT,
                                    std::max(1, options.subpix_max_iterations),
                                    options.subpix_epsilon_px));
}

bool FindClassic(const cv::Mat& gray, const BoardSpec& board, const DetectorOptions& options,
                 Corners* corners) {
  const cv::Size pattern(board.cols, board.rows);
  const int longer = std::max(gray.cols, gray.rows);
  cv::Mat search = gray;
  double scale = 1.0;
  if (options.classic_max_dimension_px > 0 && longer > options.classic_max_dimension_px) {
    scale = static_cast<double>(options.classic_max_dimension_px) / longer;
    cv::resize(gray, search, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  const int base = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  // FAST_CHECK rejects images without a board quickly, but also rejects some blurred boards:
  // retry without it.
  bool found = cv::findChessboardCorners(search, pattern, *corners, base | cv::CALIB_CB_FAST_CHECK);
  if (!found) found = cv::findChessboardCorners(search, pattern, *corners, base);
  if (!found || corners->size() != static_cast<std::size_t>(board.CornerCount())) return false;
  if (scale != 1.0) {
    // Pixel centres: full = (small + 0.5) / scale - 0.5.
    for (cv::Point2f& p : *corners) {
      p.x = static_cast<float>((p.x + 0.5) / scale - 0.5);
      p.y = static_cast<float>((p.y + 0.5) / scale - 0.5);
    }
  }
  RefineSubpix(gray, corners, board, options);
  return true;
}

bool FindSectorBased(const cv::Mat& gray, const BoardSpec& board, Corners* corners) {
  const bool found =
      cv::findChessboardCornersSB(gray, cv::Size(board.cols, board.rows), *corners,
                                  cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  return found && corners->size() == static_cast<std::size_t>(board.CornerCount());
}

// Mean intensity of a small patch around a sub-pixel location; NaN when outside the image.
double SampleIntensity(const cv::Mat& gray, const cv::Point2d& p, int half) {
  if (!(p.x - half >= 0 && p.y - half >= 0 && p.x + half <= gray.cols - 1 &&
        p.y + half <= gray.rows - 1))
    return std::numeric_limits<double>::quiet_NaN();
  cv::Mat patch;
  cv::getRectSubPix(gray, cv::Size(2 * half + 1, 2 * half + 1), cv::Point2f(p), patch, CV_32F);
  return cv::mean(patch)[0];
}

cv::Point2d GridToImage(const cv::Matx33d& h, double c, double r) {
  const cv::Vec3d v = h * cv::Vec3d(c, r, 1.0);
  return {v[0] / v[2], v[1] / v[2]};
}

// Homography from grid coordinates (col, row) to pixels, fitted to all corners.
bool FitGridHomography(const Corners& corners, const BoardSpec& board, cv::Matx33d* h) {
  std::vector<cv::Point2f> grid;
  grid.reserve(corners.size());
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c) grid.emplace_back(static_cast<float>(c), static_cast<float>(r));
  const cv::Mat m = cv::findHomography(grid, corners, 0);
  if (m.empty()) return false;
  *h = cv::Matx33d(m);
  return true;
}

// Puts the corners in the canonical order described in chessboard.h.
void Canonicalise(const cv::Mat& gray, const BoardSpec& board, Corners* corners) {
  const int cols = board.cols, rows = board.rows;
  auto at = [&](int r, int c) -> cv::Point2f& {
    return (*corners)[static_cast<std::size_t>(r * cols + c)];
  };
  // Handedness: x (0 -> cols-1) and y (0 -> last row) must turn clockwise in the image (v down).
  const cv::Point2f x = at(0, cols - 1) - at(0, 0);
  const cv::Point2f y = at(rows - 1, 0) - at(0, 0);
  if (x.x * y.y - x.y * y.x < 0) {
    for (int r = 0; r < rows; ++r) std::reverse(&at(r, 0), &at(r, 0) + cols);
  }
  // Colour: on an asymmetric board a 180-degree turn swaps the colours of the squares, so it can
  // be told apart. Square (c, r) spans corners (c, r) .. (c + 1, r + 1); even c + r must be dark.
  if ((cols + rows) % 2 == 0) return;
  cv::Matx33d h;
  if (!FitGridHomography(*corners, board, &h)) return;
  const int half = std::clamp(static_cast<int>(0.1 * MinSpacingPx(*corners, board)), 0, 5);
  double signed_sum = 0;
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const double v = SampleIntensity(gray, GridToImage(h, c + 0.5, r + 0.5), half);
      if (std::isfinite(v)) signed_sum += ((c + r) % 2 == 0 ? v : -v);
    }
  }
  if (signed_sum > 0) std::reverse(corners->begin(), corners->end());
}

// True when the chessboard pattern continues beyond the detected grid on some side: the cells two
// squares outside the outer corners alternate in step with the grid with a contrast comparable
// to the board's own. On a board of the given size they are the (uniform) margin instead.
bool ContinuesBeyondGrid(const cv::Mat& gray, const BoardSpec& board, const Corners& corners,
                         std::string* side) {
  cv::Matx33d h;
  if (!FitGridHomography(corners, board, &h)) return false;
  const int half = std::clamp(static_cast<int>(0.1 * MinSpacingPx(corners, board)), 0, 5);
  // Board contrast: mean |dark - light| over the inner squares, signed by parity.
  double inner = 0;
  int inner_n = 0;
  for (int r = 0; r + 1 < board.rows; ++r) {
    for (int c = 0; c + 1 < board.cols; ++c) {
      const double v = SampleIntensity(gray, GridToImage(h, c + 0.5, r + 0.5), half);
      if (std::isfinite(v)) {
        inner += ((c + r) % 2 == 0 ? v : -v);
        ++inner_n;
      }
    }
  }
  if (inner_n == 0) return false;
  const double contrast = std::abs(inner) / inner_n;  // half the dark-light difference
  if (contrast < 1.0) return false;
  struct Side {
    const char* name;
    bool along_cols;  // cells run along the columns (top/bottom) or the rows (left/right)
    double fixed;     // the fixed grid coordinate of the ring-2 cell centres
  };
  const Side sides[] = {{"first row", true, -1.5},
                        {"last row", true, board.rows + 0.5},
                        {"first column", false, -1.5},
                        {"last column", false, board.cols + 0.5}};
  for (const Side& s : sides) {
    const int n = s.along_cols ? board.cols - 1 : board.rows - 1;
    double sum = 0;
    int count = 0;
    double mean = 0;
    std::vector<std::pair<int, double>> values;
    for (int k = 0; k < n; ++k) {
      const double g = k + 0.5;
      const cv::Point2d p = s.along_cols ? GridToImage(h, g, s.fixed) : GridToImage(h, s.fixed, g);
      const double v = SampleIntensity(gray, p, half);
      if (std::isfinite(v)) {
        values.emplace_back(k, v);
        mean += v;
      }
    }
    if (values.size() < 3) continue;
    mean /= static_cast<double>(values.size());
    for (const auto& [k, v] : values) {
      sum += (k % 2 == 0 ? 1.0 : -1.0) * (v - mean);
      ++count;
    }
    const double alternation = std::abs(sum) / count;
    if (alternation > 0.5 * contrast) {
      *side = s.name;
      return true;
    }
  }
  return false;
}

// Projective regularity of the grid. Along every row and column, four consecutive corners
// a, b, c, d of a planar grid are collinear and have the cross-ratio (ac * bd) / (bc * ad) = 4/3
// under any perspective view. The score is the largest of |cross-ratio / (4/3) - 1| and of the
// distance of b and c from the line ad divided by |ad| / 3 (the mean spacing of the quadruple).
double GridIrregularity(const Corners& c, const BoardSpec& board) {
  double worst = 0;
  auto check = [&](std::size_t ia, std::size_t ib, std::size_t ic, std::size_t id) {
    const cv::Point2d a = c[ia], b = c[ib], cc = c[ic], d = c[id];
    const double ad = cv::norm(d - a);
    if (!(ad > 0)) {
      worst = std::numeric_limits<double>::infinity();
      return;
    }
    const cv::Point2d dir = (d - a) / ad;
    const cv::Point2d normal(-dir.y, dir.x);
    const double sb = (b - a).dot(dir), sc = (cc - a).dot(dir);
    const double off = std::max(std::abs((b - a).dot(normal)), std::abs((cc - a).dot(normal)));
    worst = std::max(worst, off / (ad / 3.0));
    const double bc = sc - sb;
    if (!(bc > 0) || !(sb > 0) || !(sc < ad)) {
      worst = std::numeric_limits<double>::infinity();
      return;
    }
    const double cross_ratio = (sc * (ad - sb)) / (bc * ad);
    worst = std::max(worst, std::abs(cross_ratio / (4.0 / 3.0) - 1.0));
  };
  const auto idx = [&](int r, int col) { return static_cast<std::size_t>(r * board.cols + col); };
  // Step k = (n - 1) / 3 corners: the widest equally spaced quadruple, least sensitive to noise.
  const int kc = std::max(1, (board.cols - 1) / 3), kr = std::max(1, (board.rows - 1) / 3);
  for (int r = 0; r < board.rows; ++r)
    for (int col = 0; col + 3 * kc < board.cols; ++col)
      check(idx(r, col), idx(r, col + kc), idx(r, col + 2 * kc), idx(r, col + 3 * kc));
  for (int col = 0; col < board.cols; ++col)
    for (int r = 0; r + 3 * kr < board.rows; ++r)
      check(idx(r, col), idx(r + kr, col), idx(r + 2 * kr, col), idx(r + 3 * kr, col));
  return worst;
}

}  // namespace

const char* ToString(Detector detector) {
  switch (detector) {
    case Detector::kAuto:
      return "auto";
    case Detector::kClassic:
      return "classic";
    case Detector::kSectorBased:
      return "sb";
  }
  return "unknown";
}

cv::Mat ToGray8(const cv::Mat& image) {
  if (image.empty()) return {};
  cv::Mat gray;
  switch (image.channels()) {
    case 1:
      gray = image;
      break;
    case 3:
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
      break;
    default:
      return {};
  }
  if (gray.depth() == CV_8U) return gray;
  cv::Mat out;
  cv::normalize(gray, out, 0, 255, cv::NORM_MINMAX, CV_8U);
  return out;
}

double MinCornerSpacingPx(const std::vector<Eigen::Vector2d>& corners_px, const BoardSpec& board) {
  if (corners_px.size() != static_cast<std::size_t>(board.CornerCount())) return 0.0;
  Corners c;
  c.reserve(corners_px.size());
  for (const Eigen::Vector2d& p : corners_px) c.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return MinSpacingPx(c, board);
}

namespace {
// DetectChessboard once the board and image are known to be usable.
CornerDetection DetectChessboardChecked(const cv::Mat& image, const BoardSpec& board, const DetectorOptions& options);
}  // namespace

CornerDetection DetectChessboard(const cv::Mat& image, const BoardSpec& board,
                                 const DetectorOptions& options) {
  CornerDetection result;
  std::string why;
  if (!board.IsValid(&why)) {
    result.reason = "invalid board: " + why;
    return result;
  }
  if (image.empty()) {
    result.reason = "empty image";
    return result;
  }
  // OpenCV's detectors assert on boards of 2 corners a side and on images too small to hold the
  // board: both are a sample without a board, not a failure of the run.
  if (board.cols < 3 || board.rows < 3) {
    result.reason = "OpenCV's chessboard detectors need at least 3x3 inner corners, the board has " +
                    std::to_string(board.cols) + "x" + std::to_string(board.rows);
    return result;
  }
  const int min_cols = std::max(kMinImageSidePx, 2 * (board.cols + 1)), min_rows = std::max(kMinImageSidePx, 2 * (board.rows + 1));
  if (std::min(image.cols, image.rows) < std::min(min_cols, min_rows) || std::max(image.cols, image.rows) < std::max(min_cols, min_rows)) {
    result.reason = "image of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + " px is too small to show a " +
                    std::to_string(board.cols) + "x" + std::to_string(board.rows) + " chessboard (at least " +
                    std::to_string(std::max(min_cols, min_rows)) + "x" + std::to_string(std::min(min_cols, min_rows)) + " px)";
    return result;
  }
  try {
    return DetectChessboardChecked(image, board, options);
  } catch (const cv::Exception& e) {
    result.reason = std::string("the chessboard detector failed: ") + e.what();
    return result;
  }
}

namespace {

CornerDetection DetectChessboardChecked(const cv::Mat& image, const BoardSpec& board, const DetectorOptions& options) {
  CornerDetection result;
  const cv::Mat gray = ToGray8(image);
  if (gray.empty()) {
    std::ostringstream os;
    os << "unsupported image with " << image.channels() << " channels";
    result.reason = os.str();
    return result;
  }
  Corners corners;
  bool found = false;
  if (options.detector != Detector::kSectorBased) {
    found = FindClassic(gray, board, options, &corners);
    if (found) result.detector = "classic";
  }
  if (!found && options.detector != Detector::kClassic) {
    corners.clear();
    found = FindSectorBased(gray, board, &corners);
    if (found) result.detector = "sb";
  }
  std::ostringstream size;
  size << board.cols << "x" << board.rows;
  if (!found) {
    const char* by = options.detector == Detector::kClassic       ? "classic detector"
                     : options.detector == Detector::kSectorBased ? "SB detector"
                                                                  : "classic or SB detector";
    result.detector.clear();
    result.reason = "no " + size.str() + " chessboard found by " + by;
    return result;
  }
  for (const cv::Point2f& p : corners) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      result.detector.clear();
      result.reason = "detector returned a non-finite corner";
      return result;
    }
  }
  result.grid_irregularity = GridIrregularity(corners, board);
  if (options.max_grid_irregularity > 0 &&
      !(result.grid_irregularity <= options.max_grid_irregularity)) {
    std::ostringstream os;
    os << "the " << size.str() << " corners found by the " << result.detector
       << " detector do not form a regular grid (irregularity " << result.grid_irregularity
       << " > " << options.max_grid_irregularity << ")";
    result.reason = os.str();
    result.detector.clear();
    return result;
  }
  std::string side;
  if (options.reject_sub_board && ContinuesBeyondGrid(gray, board, corners, &side)) {
    result.reason = "the chessboard continues beyond the " + side + " of the detected " +
                    size.str() + " corners (" + result.detector +
                    " detector): the board has more corners than given";
    result.detector.clear();
    return result;
  }
  Canonicalise(gray, board, &corners);
  result.corners_px.reserve(corners.size());
  for (const cv::Point2f& p : corners) result.corners_px.emplace_back(p.x, p.y);
  for (int k = 0; k < board.CornerCount(); ++k) result.point_ids.push_back(k);
  result.found = true;
  return result;
}

}  // namespace

}  // namespace handeye::detection
