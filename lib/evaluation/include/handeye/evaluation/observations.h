// From a loaded dataset to solver input: the target pose of every sample, from its pose_cPo file
// or from its image (chessboard detection + PnP), with every dropped sample accounted for by id.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "handeye/detection/intrinsics.h"
#include "handeye/detection/targets.h"
#include "handeye/io/dataset.h"
#include "handeye/geometry/corner_types.h"
#include "handeye/geometry/fixed_point_types.h"
#include "handeye/geometry/target_spec.h"
#include "handeye/solvers/types.h"

namespace handeye::evaluation {

// The dataset cannot be turned into observations (no intrinsics, no board size, ...).
class ObservationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ObservationOptions {
  // Ignore pose_cPo files and detect the target in the images.
  bool from_images = false;
  // Intrinsics to use instead of the dataset's camera file.
  std::optional<CameraIntrinsics> camera;
  // Calibrate the intrinsics from the dataset's own images first (datasets without a camera file,
  // such as rwhe-kuka1). Used when no camera is given and the dataset has none, or when forced.
  bool calibrate_intrinsics = false;
  detection::DetectorOptions detector;
  // Seed 000's corner path (Harris maximum + saddle-point refinement, harris.h) instead of the
  // OpenCV detector's cornerSubPix corners; implies from_images. PrepareInputs (compare.h) then
  // detects through DetectDataset (image_observations.h), as it always does for datasets with
  // depth images and no point files (the fixed points then come from the depth images).
  bool harris = false;
};

struct Observations {
  std::vector<PoseSample> samples;            // usable samples, in dataset (id) order
  std::vector<RejectedSample> dropped;        // samples without a target pose, and why
  std::string target_source;                  // "pose_cPo files" | "images" | "pose_cPo files + images"
  std::vector<detection::ImageResult> images; // one per image that was processed
  std::optional<CameraIntrinsics> camera;     // intrinsics used for the images
  std::string camera_source;                  // file, "--intrinsics", or "calibrated from N images"
  std::optional<detection::IntrinsicsResult> intrinsics;  // when calibrated here
};

Observations BuildObservations(const io::Dataset& dataset, const ObservationOptions& options = {});

// Input of the fixed-point methods: per sample, the robot pose and 3D points in the camera frame.
struct FixedPointObservations {
  std::vector<FixedPointSample> samples;       // usable samples, in dataset (id) order
  std::vector<RejectedSample> dropped;         // samples without points, and why
  // "point files" (points_<i>.txt, jin3d pointUndistort) or "board corners from target poses
  // (<target_source>)".
  std::string point_source;
  // True when every sample carries cam_from_target (what Method A needs besides the points).
  bool all_have_target_pose = false;
};

// Samples of a dataset with point files (Dataset::samples_with_points > 0): their points, and
// cam_from_target from pose_cPo files where there are some. Samples without points are dropped
// by id.
FixedPointObservations FixedPointsFromFiles(const io::Dataset& dataset);

// Target datasets: the target points in the camera frame, p_in_cam = cam_from_target *
// point_in_target, point_id = the target's id (TargetSpec::Point; a chessboard's corner index),
// for every sample of `target` (its dropped samples are carried over): the points its image showed
// (every point of a full-grid target; the corners a partial ChArUco view saw), or every point when
// the pose came from a pose_cPo file. The methods choose which ids they use (the paper's single
// point P is point 0). ObservationError when the target is unknown.
FixedPointObservations FixedPointsFromTargetPoses(const Observations& target,
                                                  const std::optional<TargetSpec>& spec);

// Either of the two above: point files when the dataset has them, else the board corners of
// BuildObservations(dataset, options).
FixedPointObservations BuildFixedPointObservations(const io::Dataset& dataset,
                                                   const ObservationOptions& options = {});

// Input of the reprojection method (MethodInput::kCorners): every usable sample of `target` whose
// target was detected in an image, with the points it saw (pixels and ids), its PnP pose and robot
// pose; the intrinsics the images were detected with and the target's points. Samples whose target
// pose came from a pose_cPo file carry no pixels: they are dropped by id, as are the samples
// `target` dropped. ObservationError when no image was processed (no intrinsics) or the target is
// unknown.
struct CornerObservations {
  CornerDataset data;
  std::vector<RejectedSample> dropped;
};
CornerObservations CornersFromImages(const Observations& target,
                                     const std::optional<TargetSpec>& spec);

// Targets that a half turn maps onto themselves (TargetSpec::HalfTurnSymmetric): the detected
// point order may differ between views. The rotation angle of every relative camera motion must
// equal that of the robot motion (AX = XB; eye-in-hand: angle(C_0 C_j^-1) = angle(F_0^-1 F_j);
// eye-to-hand: angle(C_0^-1 C_j)); per sample j the order (as detected or turned, cam_from_target *
// HalfTurn()) that matches the first usable sample better is kept. `cam_from_target[j]` is the
// pose of sample `ids[j]` (nullopt: not usable, left alone).
struct HalfTurnDecision {
  enum Action { kKeep, kTurn, kAmbiguous, kReference, kUnusable } action = kUnusable;
  double keep_mismatch_deg = 0;  // rotation-angle mismatch as detected
  double turn_mismatch_deg = 0;  // ... and turned; kAmbiguous when they differ by under 1 degree
};
std::vector<HalfTurnDecision> DecideHalfTurns(const io::Dataset& dataset, const TargetSpec& target,
                                              const std::vector<std::string>& ids,
                                              const std::vector<std::optional<Pose>>& cam_from_target,
                                              std::string* reference_id);

}  // namespace handeye::evaluation
