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

// cv::aruco::detectMarkers with the family's dictionary, then each corner refined to the
// intersection of the tag's two outer edges through it: each edge over the middle 70 % of its
// length, within 0.45 of the code cell or of half the gap between tags (at least 1.5 px), from
// normal profiles (the gradient magnitude's centroid finds the edge, the signed gradient's
// centroid across the transition places it without pixel-phase bias), repeated until the corners
// move less than 0.01 px; a tag whose corners do not settle is dropped (docs/DETECTION.md). Straight edges are assumed (lens distortion bends
// them: a bias that grows with the distortion at the tag). options.subpix_window_px > 0 uses
// cornerSubPix with that window
// instead. Tags whose id is not one of the grid's
// (first_id .. first_id + cols * rows - 1) are ignored. corners_px and point_ids are sorted by
// id; detector "apriltag". found = false with the reason when fewer than
// options.min_charuco_corners corners (a single tag: its 4) are seen, for an invalid target or an empty image. Never
// throws for image content.
CornerDetection DetectAprilTags(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options = {});

}  // namespace handeye::detection
