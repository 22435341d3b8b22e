// Chessboard corner detection (OpenCV classic and sector-based detectors) with subpixel refinement
// and a canonical corner order that matches handeye::BoardSpec::CornersInTarget(). User guide:
// docs/DETECTION.md.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handeye/geometry/target.h"

namespace handeye::detection {

enum class Detector {
  kAuto,         // classic first (with, then without FAST_CHECK), then sector-based
  kClassic,      // cv::findChessboardCorners + cv::cornerSubPix only
  kSectorBased,  // cv::findChessboardCornersSB (EXHAUSTIVE | ACCURACY) only
};
const char* ToString(Detector detector);  // "auto", "classic", "sb"

struct DetectorOptions {
  // kAuto: the classic detector succeeds on every image of the ViSP data sets, where SB misses
  // visp-panda-d435-2022 image-2.png; SB is the fallback for the images classic misses.
  Detector detector = Detector::kAuto;
  // Half-size w of cornerSubPix's search window (OpenCV winSize = (w, w), window 2w+1 px).
  // 0 = automatic: w = round(0.35 * smallest spacing of adjacent corners), clamped to [2, 15].
  // The window then never reaches a neighbouring corner even on a foreshortened board, and is
  // as large as allowed, which averages more edge pixels (docs/DETECTION.md has the measurement).
  int subpix_window_px = 0;
  // cornerSubPix stops when a corner moves less than this (px). 1e-3 px is far below the
  // corner noise of real images (0.05-0.3 px), so it does not limit accuracy.
  double subpix_epsilon_px = 1e-3;
  // cornerSubPix iteration cap; convergence to 1e-3 px takes 5-20 iterations in practice.
  int subpix_max_iterations = 100;
  // When > 0, the classic detector searches images whose longer side exceeds this on a copy
  // downscaled to this size, and cornerSubPix then refines the corners on the full-resolution
  // image. Off by default: on rwhe-kuka1 (1928x1208 px, 28x17 corners) the classic search at full
  // resolution takes ~0.05 s per image, and downscaling to 1280 px saved nothing measurable
  // (docs/DETECTION.md). Useful for very large images where the classic search fails slowly.
  int classic_max_dimension_px = 0;
  // Reject a detection when the chessboard visibly continues beyond the detected grid (the
  // pattern size given is smaller than the real board, so OpenCV found a sub-board whose corner
  // ids would be shifted). Checked on the ring of cells two squares outside the detected corners.
  bool reject_sub_board = true;
  // Reject a detection whose corners do not form a projective grid: along rows and columns,
  // equally spaced corners must stay collinear and keep the cross-ratio 4/3 under perspective
  // (score: largest relative deviation, see CornerDetection::grid_irregularity). Measured on
  // correct detections: at most 0.083 (visp-panda, steep views with 20 px squares), 0.023
  // (visp-franka), 0.007 (rwhe-kuka1, which has real barrel distortion). Grossly wrong grids
  // score far more; the SB detector's false 7x5 grids on the 9x6 panda board score 0.10, too
  // close to separate here, so those are caught by the PnP residual instead
  // (PoseOptions::max_reprojection_rms_px). 0 disables the check.
  double max_grid_irregularity = 0.15;
  // Circle grids (circles.h): SimpleBlobDetector keeps blobs of at least this area, px^2. 8 px^2
  // is a circle of 3.2 px diameter, about the smallest whose centroid is still sub-pixel; OpenCV's
  // default (25) misses the far circles of a small grid.
  double circle_min_area_px = 8.0;
  // ... and at most this fraction of the image area (OpenCV's default of 5000 px^2 misses the
  // near circles of a high-resolution image).
  double circle_max_area_fraction = 0.05;
  // ... on the image smoothed by a Gaussian of this sigma (px; 0 = none). Sensor noise makes
  // speckles on the paper that SimpleBlobDetector's thresholds near the paper level keep as blobs,
  // and they break the grid search: on rendered 4x11 grids at 8 DN noise (8-bit, 0.35-0.6 m) it
  // finds the grid in 12-19 of 20 images without smoothing, in 20 of 20 at 1 px. A symmetric blur
  // does not move a circle's centroid.
  double circle_smoothing_px = 1.0;
  // Refine each blob centre to the intensity-weighted centroid of its circle (circles.h). The
  // blob detector's centres are centroids of binary contours averaged over its thresholds, off
  // by 0.04 px RMS (0.09 px at most) on exact renders; measured in docs/DETECTION.md.
  bool circle_refine = true;
  // ChArUco boards (charuco.h) and AprilTag grids (apriltag.h; a single tag needs its four
  // corners): a view needs at least this many corners. Six
  // corners (12 equations for 6 pose parameters) keep the PnP pose determined with margin; the
  // corners must also not all lie on one line (checked separately).
  int min_charuco_corners = 6;
};

struct CornerDetection {
  bool found = false;
  std::string detector;  // "classic" | "sb" when found
  std::string reason;    // why not found, empty when found
  // Pixel coordinates (OpenCV convention: the centre of the top-left pixel is (0, 0)), one per
  // inner corner in BoardSpec order: corner k = row * cols + col. Canonical orientation: the
  // target x axis (corner 0 -> 1) and y axis (corner 0 -> cols) turn clockwise in the image, so
  // the target z axis points away from the camera, and when cols + rows is odd (asymmetric
  // board) the square between corners 0, 1, cols and cols + 1 is the dark one.
  std::vector<Eigen::Vector2d> corners_px;
  // Projective irregularity of the grid (see max_grid_irregularity); 0 for an exact perspective
  // view of a planar grid. Set whenever a detector returned corners.
  double grid_irregularity = 0;
  // Target point id of every entry of corners_px (TargetSpec ids, target_spec.h). Full-grid targets
  // (chessboards, circle grids) give every id in order 0..N-1; ChArUco and AprilTag grids give the
  // ids of the points they found, ascending.
  std::vector<int> point_ids;
};

// Smallest image side DetectChessboard looks at; a board also needs 2 px per square a side.
constexpr int kMinImageSidePx = 16;

// Detects the inner corners of `board` in `image` (1, 3 or 4 channels; 8 or 16 bit, or float).
// Never throws: an invalid board, a board under 3x3 inner corners (OpenCV's detectors assert on
// it), an empty image, an image too small for the board (kMinImageSidePx) and an OpenCV exception
// all give found = false with the reason.
CornerDetection DetectChessboard(const cv::Mat& image, const BoardSpec& board,
                                 const DetectorOptions& options = {});

// Converts any supported image to 8-bit single-channel (16-bit and float images are stretched
// from their min-max range). Exposed for tools that want to show what the detector saw.
cv::Mat ToGray8(const cv::Mat& image);

// Smallest distance between horizontally or vertically adjacent corners (BoardSpec order), px;
// infinity for fewer than two corners per row and column.
double MinCornerSpacingPx(const std::vector<Eigen::Vector2d>& corners_px, const BoardSpec& board);

}  // namespace handeye::detection
