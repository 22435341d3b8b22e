#include "target_print.h"

#include <cmath>
#include <opencv2/aruco.hpp>
#include <stdexcept>

namespace handeye::sim::internal {
namespace {

void AddSquare(double x0, double y0, double side, TargetPrint* print) {
  print->quads.push_back({{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}});
}

// Black cells of a code image (0 = black), the image's cell (0, 0) at (x0, y0), cells of `cell`.
void AddCells(const cv::Mat& code, double x0, double y0, double cell, TargetPrint* print) {
  for (int r = 0; r < code.rows; ++r)
    for (int c = 0; c < code.cols; ++c)
      if (code.at<unsigned char>(r, c) < 128) AddSquare(x0 + c * cell, y0 + r * cell, cell, print);
}

void PrintCharuco(const TargetSpec& t, TargetPrint* print) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(t.OpenCvDictionaryId());
  const int bits = dictionary->markerSize;
  const double s = t.pitch_m, m = t.size_m, cell = m / (bits + 2), offset = 0.5 * (s - m);
  // Square (i, j) (i along x, j along y, from the outer corner at the origin) is dark when i + j is
  // even; the white squares carry markers 0, 1, ... row by row (OpenCV 4.6's CharucoBoard).
  int id = 0;
  for (int j = 0; j < t.rows; ++j) {
    for (int i = 0; i < t.cols; ++i) {
      if ((i + j) % 2 == 0) {
        AddSquare(i * s, j * s, s, print);
        continue;
      }
      cv::Mat code;
      cv::aruco::drawMarker(dictionary, id++, bits + 2, code, 1);  // one pixel per cell, border 1
      AddCells(code, i * s + offset, j * s + offset, cell, print);
    }
  }
}

// Tag k of the grid (row-major) carries id first_id + k; its cell (0, 0) (the black border's
// top-left cell as OpenCV draws the code) at the tag's corner 0 (target_spec.h).
void PrintAprilTags(const TargetSpec& t, TargetPrint* print) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(t.OpenCvDictionaryId());
  const int bits = dictionary->markerSize;
  const double s = t.pitch_m, cell = s / (bits + 2);
  for (int k = 0; k < t.cols * t.rows; ++k) {
    cv::Mat code;
    cv::aruco::drawMarker(dictionary, t.first_id + k, bits + 2, code, 1);
    AddCells(code, (k % t.cols) * (s + t.size_m), (k / t.cols) * (s + t.size_m), cell, print);
  }
}

}  // namespace

TargetPrint PrintTarget(const TargetSpec& t, int margin_cells) {
  TargetPrint print;
  Eigen::Vector2d lo, hi;
  t.PatternExtent(&lo, &hi);
  print.cell_m = t.pitch_m;
  switch (t.type) {
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric: {
      const double nearest = t.type == TargetType::kCircles ? t.pitch_m : t.pitch_m * std::sqrt(2.0);
      const double radius = 0.5 * (t.size_m > 0 ? t.size_m : 0.5 * nearest);
      for (const Eigen::Vector3d& p : t.PointsInTarget()) print.circles.push_back({p.head<2>(), radius});
      print.light_paper = t.polarity == Polarity::kDarkOnLight;
      break;
    }
    case TargetType::kCharuco:
      PrintCharuco(t, &print);
      break;
    case TargetType::kAprilTag:
      PrintAprilTags(t, &print);
      break;
    case TargetType::kChessboard:
      throw std::logic_error("PrintTarget: no print for this target type");
  }
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(margin_cells * t.pitch_m);
  print.paper_min = lo - margin;
  print.paper_max = hi + margin;
  return print;
}

}  // namespace handeye::sim::internal
