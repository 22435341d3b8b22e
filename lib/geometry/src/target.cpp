#include "handeye/geometry/target.h"

#include <cmath>
#include <sstream>

namespace handeye {

bool BoardSpec::IsValid(std::string* why) const {
  std::ostringstream os;
  if (cols < 2 || rows < 2) {
    os << "board must have at least 2x2 inner corners, got " << cols << "x" << rows;
  } else if (!(std::isfinite(square_m) && square_m > 0.0)) {
    os << "square size must be a positive length, got " << square_m << " m";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

std::vector<Eigen::Vector3d> BoardSpec::CornersInTarget() const {
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(static_cast<std::size_t>(CornerCount()));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) corners.emplace_back(c * square_m, r * square_m, 0.0);
  return corners;
}

Eigen::Vector3d BoardSpec::Centre() const {
  return {0.5 * (cols - 1) * square_m, 0.5 * (rows - 1) * square_m, 0.0};
}

}  // namespace handeye
