// Pose of a planar chessboard in the camera frame from its detected corners (PnP).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/target_spec.h"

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
  // Partial views (ChArUco, AprilTag grids): the points seen must spread across the target, not
  // lie on one line: the smaller principal spread of their target positions must be at least this
  // fraction of the larger. 0.05 rejects a single row of corners (ratio 0) and accepts two rows of a
  // 10-corner-wide view (ratio 0.17).
  double min_spread_ratio = 0.05;
  // Circle grids with a known circle diameter (TargetSpec::size_m > 0): subtract each circle's
  // perspective shift (circles.h CirclePerspectiveShiftPx, from the first pose) from its centre
  // and solve again; the corrected centres are returned in TargetPoseEstimate::points_px.
  bool correct_circle_perspective = true;
};

struct TargetPoseEstimate {
  bool ok = false;
  std::string reason = "not estimated";   // why not ok; empty when ok
  Pose cam_from_target = Pose::Identity();  // x_in_cam = cam_from_target * x_in_target, metres
  // sqrt(mean over corners of |projected - detected|^2), px; the definition OpenCV's
  // calibrateCamera uses for its RMS.
  double reprojection_rms_px = 0;
  std::vector<double> corner_errors_px;  // |projected - detected| per corner, BoardSpec order
  // Circle grids corrected for perspective (PoseOptions::correct_circle_perspective): the
  // corrected centres, the pixels the pose and corner_errors_px refer to. Empty otherwise.
  std::vector<Eigen::Vector2d> points_px;
};

// Planar PnP: cv::solvePnP(SOLVEPNP_IPPE) for the initial value, then solvePnPRefineLM (unless
// disabled). The camera's distortion is used. Rejects (ok = false with the reason): an invalid
// board or camera, a corner count different from the board's, fewer than 4 corners, non-finite
// corners, a failed solve, a non-finite result, a pose that puts any corner at z <= 0, and an
// RMS reprojection error above options.max_reprojection_rms_px.
TargetPoseEstimate EstimateTargetPose(const std::vector<Eigen::Vector2d>& corners_px,
                                      const BoardSpec& board, const CameraIntrinsics& camera,
                                      const PoseOptions& options = {});

// Any target (target_spec.h): `points_px[k]` is the pixel of target point `point_ids[k]`. A
// chessboard with every corner in order takes the function above (the same numbers). Besides its
// rejections: ids that are not the target's or repeated, a full-grid target (chessboard, circle
// grid) with points missing, and points that lie on one line (min_spread_ratio).
// corner_errors_px is in the order of `points_px`.
TargetPoseEstimate EstimateTargetPose(const std::vector<Eigen::Vector2d>& points_px, const std::vector<int>& point_ids,
                                      const TargetSpec& target, const CameraIntrinsics& camera,
                                      const PoseOptions& options = {});

}  // namespace handeye::detection
