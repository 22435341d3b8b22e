// ChArUco boards (OpenCV 4.6 aruco contrib): the chessboard corners between the squares, each with
// its id (target_spec.h: corner k = r * (cols - 1) + c at ((c + 1) s, (r + 1) s, 0), OpenCV's
// CharucoBoard::chessboardCorners). Partial views give the corners they show. User guide:
// docs/DETECTION.md, section "Targets".
#pragma once

#include <opencv2/core.hpp>

#include "handeye/detection/chessboard.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::detection {

// cv::aruco::detectMarkers with the target's dictionary, refineDetectedMarkers against the board
// (recovers markers the first pass missed), then interpolateCornersCharuco (each corner from the
// markers around it, at least two), then cornerSubPix again: OpenCV 4.6's interpolated corners sit
// about 0.5 px off the X-junction. Its window (options.subpix_window_px, 0 = automatic) stays in
// the white margin between a corner and its markers: 0.8 of the margin's width in pixels (from the
// markers' size in the image), clamped to [2, 15]. corners_px and point_ids are sorted by id;
// detector "charuco". found = false with the reason when fewer than options.min_charuco_corners
// corners are seen (the count and the markers found are in the reason), for an invalid target or
// an empty image. Never throws for image content.
CornerDetection DetectCharuco(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options = {});

}  // namespace handeye::detection
