// Symmetric and asymmetric circle grids (OpenCV findCirclesGrid), dark circles on light paper or
// light circles on dark paper, with the centres in the target's id order (target_spec.h). User
// guide: docs/DETECTION.md, section "Targets".
#pragma once

#include <opencv2/core.hpp>

#include "handeye/detection/chessboard.h"
#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::detection {

// Detects every circle of `target` (TargetType::kCircles or kCirclesAsymmetric) in `image` (1, 3
// or 4 channels; 8 or 16 bit, or float). SimpleBlobDetector finds blobs of the target's polarity
// (options.circle_min_area_px .. circle_max_area_fraction of the image) on the image smoothed by
// options.circle_smoothing_px; findCirclesGrid orders
// them, first without and then with CALIB_CB_CLUSTERING (more robust under strong perspective).
// The order is then made the target's (LabelFullGrid: target z away from the camera), and the
// grid must be regular (options.max_grid_irregularity). corners_px are the blob centres, px,
// OpenCV's pixel convention; detector "circles" or "circles+clustering". Never throws for image
// content; an invalid target or an empty image gives found = false with the reason.
CornerDetection DetectCircleGrid(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options = {});

// Under perspective a circle's image is an ellipse whose centre (= its area centroid, what a blob
// detector measures) is not the image of the circle's centre. Per point id, that shift in pixels
// (ellipse centre minus projected centre) for circles of diameter target.size_m at
// cam_from_target: the pinhole conic H^-T Q H^-1 of the circle Q through the homography H =
// K [r1 r2 t], its centre carried through the lens distortion. Zero for a face-on view; about
// r^2 tan(tilt) / z in pixels of f otherwise.
std::vector<Eigen::Vector2d> CirclePerspectiveShiftPx(const TargetSpec& target, const std::vector<int>& point_ids,
                                                      const CameraIntrinsics& camera, const Pose& cam_from_target);

}  // namespace handeye::detection
