// Batch detection: corners and target pose for a list of images, kept by sample id.
#pragma once

#include <string>
#include <vector>

#include "handeye/detection/chessboard.h"
#include "handeye/detection/target_pose.h"
#include "handeye/geometry/camera.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::detection {

struct ImageInput {
  std::string id;    // sample id (pairs the image with its robot pose)
  std::string path;  // image file
};

// The pixels of the points a detection found, as its pose uses them: the perspective-corrected
// circle centres when EstimateTargetPose corrected them (TargetPoseEstimate::points_px), else the
// detected points. In corners.point_ids order.
inline const std::vector<Eigen::Vector2d>& PointPixels(const CornerDetection& corners, const TargetPoseEstimate& pose) {
  return pose.points_px.empty() ? corners.corners_px : pose.points_px;
}

struct ImageResult {
  std::string id;
  std::string path;
  CornerDetection corners;
  TargetPoseEstimate pose;  // ok = false with a reason when the corners were not found
  // A sample is usable when corners.found && pose.ok.
  bool usable() const { return corners.found && pose.ok; }
};

// Loads, detects and estimates the target pose for every image, in input order, keeping ids.
// An unreadable image becomes corners.reason ("cannot read image: ..."), never an exception, so
// one bad file drops only that sample. When the camera gives a size (width_px, height_px > 0), an
// image of another size is rejected in pose.reason (the intrinsics would not apply).
// Any target (target_points.h, the pose from EstimateTargetPose with the ids found).
std::vector<ImageResult> DetectTargets(const std::vector<ImageInput>& images,
                                       const TargetSpec& target, const CameraIntrinsics& camera,
                                       const DetectorOptions& options = {},
                                       const PoseOptions& pose_options = {});
// Chessboards: DetectTargets(images, TargetSpec::Chessboard(board), ...).
std::vector<ImageResult> DetectTargets(const std::vector<ImageInput>& images,
                                       const BoardSpec& board, const CameraIntrinsics& camera,
                                       const DetectorOptions& options = {},
                                       const PoseOptions& pose_options = {});

}  // namespace handeye::detection
