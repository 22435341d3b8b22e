// Camera intrinsics calibration from chessboard images (cv::calibrateCamera).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "handeye/detection/chessboard.h"
#include "handeye/detection/targets.h"
#include "handeye/geometry/camera.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::detection {

struct IntrinsicsOptions {
  // Estimate the full 5-coefficient model (k1, k2, p1, p2, k3) by default: it is OpenCV's default
  // and the model the rwhe-kuka1 authors used. Fix k3 = 0 for narrow lenses or few views, where
  // k3 is poorly determined and can make the model diverge outside the board's area.
  bool fix_k3 = false;
  // Force p1 = p2 = 0 (CALIB_ZERO_TANGENT_DIST). Off: tangential terms are cheap to estimate and
  // real lenses have small decentring.
  bool zero_tangential = false;
  // Fewer detected views than this give ok = false. 3 is the minimum for which calibrateCamera's
  // 4 + 5 intrinsic unknowns are determined by planar views (Zhang 2000).
  int min_views = 3;
  // A partial view (ChArUco, AprilTag grids) with fewer points than this is not used: each view
  // adds 6 pose unknowns, so a view needs well over 3 points to constrain the intrinsics.
  int min_points_per_view = 8;
  DetectorOptions detector;
};

struct IntrinsicsResult {
  bool ok = false;
  std::string message = "not calibrated";
  CameraIntrinsics camera;  // width/height from the images, K and distortion from the fit
  double rms_px = 0;        // calibrateCamera's RMS reprojection error over all used corners
  std::vector<std::pair<std::string, double>> per_image_rms_px;  // id, RMS; one per used image
  std::vector<std::string> used_ids;                             // input order
  std::vector<std::pair<std::string, std::string>> dropped;      // id, reason; input order
};

// Detects the board in every image and runs cv::calibrateCamera on the detected views. Images
// that cannot be read, where the board is not found, or whose size differs from the first usable
// image are dropped with the reason. Needs at least options.min_views views.
IntrinsicsResult CalibrateIntrinsics(const std::vector<ImageInput>& images,
                                     const BoardSpec& board, const IntrinsicsOptions& options = {});
// Any target (target_points.h): each view contributes the points it saw (a partial ChArUco view
// its corners; a view needs at least options.min_points_per_view of them).
IntrinsicsResult CalibrateIntrinsics(const std::vector<ImageInput>& images,
                                     const TargetSpec& target, const IntrinsicsOptions& options = {});

}  // namespace handeye::detection
