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

}  // namespace handeye::evaluation
