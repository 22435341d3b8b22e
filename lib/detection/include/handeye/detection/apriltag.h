// AprilTags, one tag or a grid of them (OpenCV 4.6 aruco contrib, DICT_APRILTAG_16h5 / 25h9 /
// 36h11: the codes of libapriltag's classic families): the four corners of every tag, with their
// ids (target_spec.h: point 4 k + c is corner c of the k-th tag of the grid, row-major; corners
// top-left, top-right, bottom-right, bottom-left as printed). Partial views give the corners of
// the tags they show. User guide: docs/DETECTION.md, section "Targets".
#pragma once

#include <opencv2/core.hpp>

#include "handeye/detection/chessboard.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::detection {

// cv::aruco::detectMarkers with the family's dictionary, then cornerSubPix on every corner in a
// window that stays inside the tag's black border cell and the white margin around it (0.8 of
// the smaller of the two in pixels, from the tag's size in the image, clamped to [2, 15];
// options.subpix_window_px overrides it). Tags whose id is not one of the grid's
// (first_id .. first_id + cols * rows - 1) are ignored. corners_px and point_ids are sorted by
// id; detector "apriltag". found = false with the reason when fewer than
// options.min_charuco_corners corners (a single tag: its 4) are seen, for an invalid target or an empty image. Never
// throws for image content.
CornerDetection DetectAprilTags(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options = {});

}  // namespace handeye::detection
