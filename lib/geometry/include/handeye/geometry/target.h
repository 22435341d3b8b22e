// Calibration target geometry. A chessboard is described by its inner corners (cols x rows, OpenCV's
// patternSize) and square size. Corner k = row * cols + col sits at (col * s, row * s, 0) in the
// target frame (OpenCV's order of findChessboardCorners output).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace handeye {

struct BoardSpec {
  int cols = 0;            // inner corners along a row (OpenCV patternSize.width)
  int rows = 0;            // inner corners along a column (patternSize.height)
  double square_m = 0.0;   // edge of one square, metres

  bool IsValid(std::string* why = nullptr) const;
  int CornerCount() const { return cols * rows; }
  std::vector<Eigen::Vector3d> CornersInTarget() const;
  Eigen::Vector3d Centre() const;  // centre of the inner-corner grid, target frame
};

}  // namespace handeye
