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
// markers around it, at least two); OpenCV 4.6's interpolated corners sit about 0.5 px off the
// X-junction. Each corner is then refined in a window that stays in the white margin between it
// and its markers (options.subpix_window_px, 0 = automatic: 0.8 of the margin's width in pixels,
// from the distance to its markers' nearest corners, clamped to [2, 15]): cornerSubPix, then the
// saddle point of the image smoothed by a 1 px Gaussian (harris.h RefineSaddlePoint): in so small
// a window cornerSubPix alone stays up to 0.3 px off on sharp images. A corner more than a
// pixel from where its neighbours put it (a homography from the corners within two squares) is
// refined again from there, and one still more than a quarter of a square away is dropped.
// corners_px and point_ids are sorted by id; detector "charuco". found = false with the reason
// when fewer than options.min_charuco_corners corners are seen (the count and the markers found
// are in the reason), for an invalid target or an empty image. Never throws for image content.
CornerDetection DetectCharuco(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options = {});

}  // namespace handeye::detection
