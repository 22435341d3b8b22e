// Seed 000's corner path (Yang et al. 2025, section 2: "the pixel coordinates [u, v] of P are
// obtained by Harris corner detection"): the Harris response locates every inner corner, the
// corner ids (P = corner 0) come from the chessboard detector's canonical order (chessboard.h), and
// each corner is refined to subpixel accuracy at the saddle point of the smoothed image.
// User guide: docs/DETECTION.md ("Harris path") and docs/IMAGES_AND_DEPTH.md.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handeye/detection/chessboard.h"
#include "handeye/geometry/target.h"

namespace handeye::detection {

struct HarrisOptions {
  // cv::cornerHarris: neighbourhood (blockSize), Sobel aperture and the Harris k. 3 / 3 / 0.04 are
  // OpenCV's tutorial values and Harris & Stephens' k range (0.04-0.06).
  int block_size = 3;
  int aperture = 3;
  double k = 0.04;
  // The Harris maximum is searched within this radius of the chessboard detector's corner, as a
  // fraction of the smallest adjacent-corner spacing: 0.3 never reaches a neighbouring corner.
  double search_fraction = 0.3;
  // Subpixel refinement: Gaussian smoothing sigma (px) of the image before the saddle fit, and the
  // half-size of the fitted window (px; 0 = automatic, round(0.25 * spacing) clamped to [2, 6]).
  // A smoothed X-junction is point-symmetric about the corner, so a quadratic fitted on a window
  // centred there has its saddle exactly at the corner; the window is re-centred until the step
  // is below refine_epsilon_px. Measured on exact renders: docs/DETECTION.md.
  double smoothing_sigma_px = 1.5;
  int refine_half_window_px = 0;
  double refine_epsilon_px = 1e-4;
  int refine_max_iterations = 20;
};

// Harris response of an 8-bit grey image (CV_32F, same size).
cv::Mat HarrisResponse(const cv::Mat& gray8, const HarrisOptions& options = {});

// Refines `corner_px` to the saddle point of `smoothed` (CV_32F, the image after Gaussian
// smoothing). False (corner unchanged, `why` set) when the fit is not a saddle, leaves the image,
// or moves further than max_move_px.
bool RefineSaddlePoint(const cv::Mat& smoothed, int half_window_px, double epsilon_px,
                       int max_iterations, double max_move_px, Eigen::Vector2d* corner_px,
                       std::string* why);

// The seed's path on a whole board: DetectChessboard (`detector` options) for the corner ids, then
// per corner the Harris maximum near it and the saddle refinement. CornerDetection::detector is
// "harris+<detector>"; on failure found = false with the reason (the corner index that failed).
CornerDetection DetectChessboardHarris(const cv::Mat& image, const BoardSpec& board,
                                       const DetectorOptions& detector = {},
                                       const HarrisOptions& options = {});

}  // namespace handeye::detection
