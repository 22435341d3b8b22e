// From the pixels and depth images of a dataset to observations (`handeye detect`,
// docs/IMAGES_AND_DEPTH.md): per sample the chessboard corners (seed 000's Harris path or the
// OpenCV detectors), the target pose by PnP, and, when the sample has aligned depth images, the
// corners in the camera frame (robust depth read, average over the frames, deprojection with
// the undistorted intrinsics): seed 000's P_C and its multi-point extension.
//
// File problems (unreadable or truncated images, depth images of the wrong type or size, depth
// images without a depth scale) are io::IoError naming the file: the recording must be fixed.
// Content problems (no board in view, zero depth at a corner) drop the sample or the point, with
// the reason kept per sample, so every image is accounted for.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "handeye/detection/chessboard.h"
#include "handeye/detection/depth.h"
#include "handeye/detection/harris.h"
#include "handeye/detection/target_pose.h"
#include "handeye/evaluation/observations.h"
#include "handeye/geometry/fixed_point_types.h"
#include "handeye/io/dataset.h"

namespace handeye::evaluation {

struct ImageDetectionOptions {
  // Detector options for the ids and the canonical order (chessboard.h, target_points.h).
  detection::DetectorOptions detector;
  // Chessboards: seed 000's path, Harris maximum + saddle-point refinement of every corner
  // (harris.h). Off, and for every other target: the detector's own subpixel points are used.
  bool harris = true;
  detection::HarrisOptions harris_options;
  detection::PoseOptions pose;
  detection::DepthReadOptions depth;
  // A corner needs a depth reading in at least this many frames (of those the sample has).
  int min_depth_frames = 1;
  // Point ids deprojected with depth (those a view saw). Empty: every target point (the
  // multi-point extension); {0}: seed 000's single point P.
  std::vector<int> point_ids;
  // Intrinsics to use instead of the dataset's; or calibrate them from the images first.
  std::optional<CameraIntrinsics> camera;
  bool calibrate_intrinsics = false;
};

struct SampleDetection {
  std::string id;
  std::string image_path;              // empty: the sample has no image
  std::vector<std::string> depth_paths;
  detection::CornerDetection corners;
  detection::TargetPoseEstimate pose;
  // Fixed points from depth (point id = corner id), and the corners that gave none (id, reason).
  std::vector<PointObservation> points;
  std::vector<std::pair<int, std::string>> invalid_points;
  double mean_frame_std_m = 0;        // mean over points of the std of the per-frame depths
  bool flipped = false;               // point order turned by 180 degrees (symmetric targets)
  std::string reason;                 // why the sample gave no target pose; empty when usable
  bool usable() const { return reason.empty(); }
};

struct DatasetDetection {
  std::vector<SampleDetection> samples;  // every sample of the dataset, in dataset order
  CameraIntrinsics camera;
  std::string camera_source;
  TargetSpec target;
  bool has_depth = false;
  double depth_scale_m_per_unit = 0;  // 16-bit depth images (0: not declared)
  double depth_float_unit_m = 0;      // float depth and XYZ images (0: not declared)
  // Half-turn-symmetric targets: how the 180-degree ambiguity was resolved.
  std::string orientation_note;
};

// ObservationError when the target or the intrinsics are unknown; io::IoError for file problems.
DatasetDetection DetectDataset(const io::Dataset& dataset, const ImageDetectionOptions& options = {});

// Targets that a half turn maps onto themselves (symmetric boards, cols + rows even; symmetric
// circle grids; asymmetric circle grids with an even number of rows): the detected point order may
// differ between views; DecideHalfTurns (observations.h) keeps, per sample, the order that matches
// the robot motion. Returns the note (how many turned; ambiguous samples, whose two mismatches
// differ by less than 1 degree, are dropped with a reason).
std::string ResolveSymmetricBoard(const io::Dataset& dataset, const TargetSpec& target,
                                  const CameraIntrinsics& camera, const detection::PoseOptions& pose,
                                  std::vector<SampleDetection>* samples);

// The detections as Observations (target_source "images", one ImageResult per image, every
// unusable sample dropped with its reason), for the solver inputs of compare.h.
Observations ObservationsFromDetection(const io::Dataset& dataset, const DatasetDetection& detection);
// Fixed points from depth (every sample without any dropped with its reason).
FixedPointObservations FixedPointsFromDetection(const io::Dataset& dataset, const DatasetDetection& detection);

// The usable samples as solver input.
std::vector<PoseSample> PoseSamples(const io::Dataset& dataset, const DatasetDetection& detection);
// Samples with at least one fixed point; cam_from_target set from the detected pose.
std::vector<FixedPointSample> FixedPointSamples(const io::Dataset& dataset,
                                                const DatasetDetection& detection);

}  // namespace handeye::evaluation
