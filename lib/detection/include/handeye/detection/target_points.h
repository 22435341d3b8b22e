// One entry point for the points of every target type (target_spec.h): chessboard corners,
// circle centres, ChArUco corners, AprilTag corners, with their ids. User guide: docs/DETECTION.md.
#pragma once

#include <opencv2/core.hpp>

#include "handeye/detection/chessboard.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::detection {

// Dispatches on target.type: DetectChessboard (chessboard.h), DetectCircleGrid (circles.h),
// DetectCharuco (charuco.h), DetectAprilTags (apriltag.h). point_ids are always set when found.
CornerDetection DetectTargetPoints(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options = {});

}  // namespace handeye::detection
