// Shared by the full-grid detectors (circle grids): which of the target's symmetries turns a
// detector's point order into the target's ids, and how regular the detected grid is.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/target_spec.h"

namespace handeye::detection::internal {

// Reorders `points_px` (one per target point, in the detector's order) into target id order.
// The detector's order is taken to be row by row in the target's layout or (asymmetric grids) the
// layout with the first row offset, up to a mirror or a half turn of the grid; of the orders that
// fit a homography to the points, the first whose target x and y axes turn clockwise in the image
// (target z pointing away from the camera) is kept. False (with `why`) when none fits: the points
// are not a view of this grid.
bool LabelFullGrid(const TargetSpec& target, std::vector<Eigen::Vector2d>* points_px, std::string* why);

// Projective irregularity of a detected grid: along every line of equally spaced target points
// (rows, columns), four consecutive points a, b, c, d must be collinear and keep the cross-ratio
// 4/3 under perspective. The score is the largest relative deviation (0 for an exact view).
double GridIrregularity(const TargetSpec& target, const std::vector<Eigen::Vector2d>& points_px);

// Per point, the image distance to its nearest neighbour in the target's layout.
std::vector<double> NeighbourSpacingPx(const TargetSpec& target, const std::vector<Eigen::Vector2d>& points_px);

}  // namespace handeye::detection::internal
