// The target as the image sees it against the target as the depth sees it. Where a view has both,
// the image gives the target points in the camera frame through the PnP pose (cam_from_target *
// point) and the depth gives them directly (deprojected depth reads, image_observations.h). Both
// describe one physical board: a depth sensor whose calibration disagrees with the colour camera's
// (tilted, offset along the viewing direction, scaled) makes the fixed-point methods, which use
// the depth points, and the pose methods, which use the image, disagree by far more than either
// one's uncertainty. Compared per view and over the views, with the noise measured from the
// views themselves. User guide: docs/IMAGES_AND_DEPTH.md, section "Image against depth".
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/evaluation/image_observations.h"

namespace handeye::evaluation {

struct TargetGeometryOptions {
  // Views need at least this many points with both (the similarity fit has 7 parameters).
  int min_points = 6;
  // Overall, a difference is reported when it exceeds this many of its standard errors (the
  // scatter of the per-view values over the views / sqrt(views)). 4: a false alarm about once in
  // 16 000 per quantity under Gaussian noise.
  double sigmas = 4.0;
  // At least this many views for the overall verdict (the standard errors need the scatter).
  int min_views = 3;
};

struct ViewGeometry {
  std::string id;
  int points = 0;
  // The similarity that maps the image-derived points onto the depth-derived points, split into
  // what a user can act on: the tilt of the depth board against the image board (the rotation
  // vector taking the image board's normal onto the depth board's, camera frame, radians; its
  // norm is the angle), the offset of the depth board along the image board's normal (positive:
  // farther from the camera, m) and the scale (depth size / image size).
  Eigen::Vector3d tilt_rad = Eigen::Vector3d::Zero();
  double offset_m = 0;
  double scale = 1;
  double residual_rms_m = 0;  // of the depth points about the fitted similarity
};

struct TargetGeometryReport {
  std::vector<ViewGeometry> views;
  int views_skipped = 0;                            // with too few points with both
  Eigen::Vector3d mean_tilt_rad = Eigen::Vector3d::Zero(), tilt_se_rad = Eigen::Vector3d::Zero();
  double mean_offset_m = 0, offset_se_m = 0;
  double mean_scale = 1, scale_se = 0;
  bool enough = false;                              // at least min_views views
  bool tilt_differs = false, offset_differs = false, scale_differs = false;
  bool Disagrees() const { return tilt_differs || offset_differs || scale_differs; }
  // One line: "image and depth agree on the target (20 views): tilt 0.03 deg, offset 0.1 mm, scale
  // 1.0002, each within 4 standard errors" or "image and depth DISAGREE ...: ... (x standard
  // errors)" with what it means for the methods.
  std::string summary;
};

// Views with a usable pose and depth points. Never throws.
TargetGeometryReport CompareTargetGeometry(const DatasetDetection& detection, const TargetGeometryOptions& options = {});

// One view's comparison from the two point sets (same order, camera frame); false when the points
// are too few or degenerate (all on one line).
bool CompareViewGeometry(const std::vector<Eigen::Vector3d>& image_points, const std::vector<Eigen::Vector3d>& depth_points,
                         const Eigen::Vector3d& image_normal, ViewGeometry* view);

}  // namespace handeye::evaluation
