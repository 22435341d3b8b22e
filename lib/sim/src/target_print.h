// The printed pattern of a target (render_targets.cpp): paper and ink in the target plane.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "handeye/geometry/target_spec.h"

namespace handeye::sim::internal {

struct TargetPrint {
  Eigen::Vector2d paper_min = Eigen::Vector2d::Zero(), paper_max = Eigen::Vector2d::Zero();
  double cell_m = 0;          // tessellation cell of the paper (the pattern's pitch)
  bool light_paper = true;    // false: light-on-dark circles
  struct Circle {
    Eigen::Vector2d centre;
    double radius_m;
  };
  std::vector<Circle> circles;
  // Ink quadrilaterals (corners in order around the quad): squares, marker and tag cells.
  std::vector<std::vector<Eigen::Vector2d>> quads;
};

// `margin_cells`: white paper around the pattern, in pitches (ImageRenderOptions::margin_squares).
// ChArUco markers and AprilTags carry their own codes (OpenCV's dictionaries, libapriltag's
// families), drawn cell by cell.
TargetPrint PrintTarget(const TargetSpec& target, int margin_cells);

}  // namespace handeye::sim::internal
