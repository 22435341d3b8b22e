// Rendered views for the image-vs-pose-level tests: each view is rendered once (the deterministic
// part: area coverage, and the true depth), then observed in every trial with fresh sensor noise
// and fresh depth frames (lib/sim/render.h's split forms, bit for bit the one-call renders).
//
// Only the part of the image that the detection and the depth reads use is rendered: the board
// grown by a margin, as a crop of the same camera (the same rays, the principal point shifted).
// Area coverage is computed in pixel coordinates, so a crop's pixels are those of the full render;
// sensor noise is iid per pixel and the depth noise field is stationary, so a crop has the
// distribution of the full frame wherever the depth noise kernel does not reach the crop edge (the
// depth margin keeps every read window at least one kernel radius inside). The detector gets
// three squares of margin around the corner grid: the board's white border, the table, and the
// ring two squares out that the sub-board check looks at (detection/chessboard.h).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "handeye/detection/harris.h"
#include "handeye/geometry/camera.h"
#include "handeye/geometry/target.h"
#include "handeye/sim/render.h"

namespace handeye::test {

// The pixels [roi.x, roi.x + roi.width) x [roi.y, roi.y + roi.height) of `camera` as a camera.
inline CameraIntrinsics Crop(const CameraIntrinsics& camera, const cv::Rect& roi) {
  CameraIntrinsics c = camera;
  c.width_px = roi.width;
  c.height_px = roi.height;
  c.cx_px -= roi.x;
  c.cy_px -= roi.y;
  return c;
}

// Bounding box, clipped to the image, of the corner grid grown by `squares` squares on every side
// (in the board plane) and then by `pixels` in the image.
inline cv::Rect BoardRoi(const CameraIntrinsics& camera, const BoardSpec& board, const Pose& cam_from_target,
                         double squares, int pixels) {
  const double s = board.square_m, lo = -squares * s;
  const double hx = (board.cols - 1 + squares) * s, hy = (board.rows - 1 + squares) * s;
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  // The edges of the grown rectangle, sampled (with distortion the edges bow).
  for (int k = 0; k <= 64; ++k) {
    const double t = k / 64.0;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(lo + t * (hx - lo), lo, 0), Eigen::Vector3d(lo + t * (hx - lo), hy, 0),
                                     Eigen::Vector3d(lo, lo + t * (hy - lo), 0), Eigen::Vector3d(hx, lo + t * (hy - lo), 0)}) {
      const Eigen::Vector2d uv = camera.Project(cam_from_target * p);
      u0 = std::min(u0, uv.x());
      u1 = std::max(u1, uv.x());
      v0 = std::min(v0, uv.y());
      v1 = std::max(v1, uv.y());
    }
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(u0)) - pixels);
  const int y0 = std::max(0, static_cast<int>(std::floor(v0)) - pixels);
  const int x1 = std::min(camera.width_px, static_cast<int>(std::ceil(u1)) + pixels + 1);
  const int y1 = std::min(camera.height_px, static_cast<int>(std::ceil(v1)) + pixels + 1);
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

struct RenderedView {
  Pose cam_from_target;
  cv::Rect image_roi, depth_roi;
  cv::Mat radiance;    // RenderBoardRadiance over image_roi
  cv::Mat true_depth;  // RenderTrueDepth over depth_roi (empty without depth)
};

// Depth crop margin: the read window (DepthReadOptions::half_window_px = 3) plus the radius of
// the noise kernel (ceil(4 * noise_correlation_px), render.cpp) plus one pixel of rounding.
inline int DepthMarginPx(const sim::DepthRenderOptions& d) {
  return 3 + static_cast<int>(std::ceil(4.0 * d.noise_correlation_px)) + 1;
}

// Constant lighting only: the renderer takes a lighting gradient about the centre of the image it
// renders, which for a crop is not the full image's centre.
inline RenderedView RenderView(const CameraIntrinsics& camera, const BoardSpec& board, const Pose& cam_from_target,
                               const sim::ImageRenderOptions& image, const sim::DepthRenderOptions* depth) {
  if (!image.lighting.gradient_per_px.isZero()) throw std::logic_error("RenderView: a crop needs constant lighting");
  RenderedView v;
  v.cam_from_target = cam_from_target;
  v.image_roi = BoardRoi(camera, board, cam_from_target, 3.0, 2);
  v.radiance = sim::RenderBoardRadiance(Crop(camera, v.image_roi), board, cam_from_target, image);
  if (depth != nullptr) {
    v.depth_roi = BoardRoi(camera, board, cam_from_target, 0.0, DepthMarginPx(*depth));
    v.true_depth = sim::RenderTrueDepth(Crop(camera, v.depth_roi), cam_from_target);
  }
  return v;
}

// Seed 000's Harris path on the view with fresh sensor noise; corners in full-image pixels.
inline detection::CornerDetection DetectWithFreshNoise(const RenderedView& v, const BoardSpec& board, double noise_sigma_dn,
                                                       std::mt19937_64& rng) {
  detection::CornerDetection det =
      detection::DetectChessboardHarris(sim::QuantiseWithSensorNoise(v.radiance, noise_sigma_dn, rng), board);
  for (Eigen::Vector2d& c : det.corners_px) c += Eigen::Vector2d(v.image_roi.x, v.image_roi.y);
  return det;
}

// A full-image corner in the depth crop's pixel coordinates.
inline Eigen::Vector2d InDepthCrop(const RenderedView& v, const Eigen::Vector2d& corner_px) {
  return corner_px - Eigen::Vector2d(v.depth_roi.x, v.depth_roi.y);
}

}  // namespace handeye::test
