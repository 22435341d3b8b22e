// Pose of a planar chessboard in the camera frame from its detected corners (PnP).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"

namespace handeye::detection {

struct PoseOptions {
  // Refine the IPPE initial value with cv::solvePnPRefineLM, which minimises the reprojection
  // error (the same optimum as ViSP's vpPose VVS). IPPE alone is exact only for noise-free data.
  bool refine_lm = true;
  // LM iteration cap and stopping threshold. OpenCV's default (20, FLT_EPSILON) stops early at
  // about 1e-7 relative; 1e-12 gives the ~1e-10 accuracy the noise-free tests check at a few
  // extra iterations (microseconds).
  int lm_max_iterations = 100;
  double lm_epsilon = 1e-12;
  // Reject the pose when the RMS reprojection error exceeds this (px): the corners then do not
  // belong to the given board with these intrinsics (a false detection, wrong board size or
  // square, wrong camera). Measured on correct detections: at most 0.93 px (visp-panda, 8-bit
  // images of a not quite flat board) and 0.57 px (visp-franka); false SB 7x5 grids on the 9x6
  // panda board give 17-21 px. 0 disables the check.
  double max_reprojection_rms_px = 3.0;
};

struct TargetPoseEstimate {
  bool ok = false;
  std::string reason = "not estimated";   // why not ok; empty when ok
  Pose cam_from_target = Pose::Identity();  // x_in_cam = cam_from_target * x_in_target, metres
  // sqrt(mean over corners of |projected - detected|^2), px; the definition OpenCV's
  // calibrateCamera uses for its RMS.
  double reprojection_rms_px = 0;
  std::vector<double> corner_errors_px;  // |projected - detected| per corner, BoardSpec order
};

// Planar PnP: cv::solvePnP(SOLVEPNP_IPPE) for the initial value, then solvePnPRefineLM (unless
// disabled). The camera's distortion is used. Rejects (ok = false with the reason): an invalid
// board or camera, a corner count different from the board's, fewer than 4 corners, non-finite
// corners, a failed solve, a non-finite result, a pose that puts any corner at z <= 0, and an
// RMS reprojection error above options.max_reprojection_rms_px.
TargetPoseEstimate EstimateTargetPose(const std::vector<Eigen::Vector2d>& corners_px,
                                      const BoardSpec& board, const CameraIntrinsics& camera,
                                      const PoseOptions& options = {});

}  // namespace handeye::detection
