// Depth at a detected corner and its deprojection to p_in_cam (seed 000 eq. 2, with the lens
// distortion removed first), from aligned depth images: 16-bit (RealSense convention: the value
// times the depth scale is z, the distance along the optical axis; 0 = no measurement), 32-bit
// float depth maps and organized XYZ clouds (IsDepthImageType).
// User guide: docs/IMAGES_AND_DEPTH.md.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"

namespace handeye::detection {

struct DepthReadOptions {
  // Window of (2 h + 1)^2 pixels around the corner. 3 (7x7) holds enough pixels to survive holes
  // and to fit the local plane, and is smaller than a chessboard square at the usual ranges.
  int half_window_px = 3;
  // Fewer valid (non-zero) pixels than this in the window: "hole at the corner".
  int min_valid_pixels = 10;
  // Depth discontinuity: the valid depths of the window spread (10th to 90th percentile) by more
  // than this fraction of their median. 0.1 is 5 cm at 0.5 m: far above the noise of the model
  // (2.56 sigma = 6.4 mm at 0.5 m, docs/IMAGES_AND_DEPTH.md), far below a board edge against the
  // floor or a hand in front of the board.
  double max_spread_fraction = 0.1;
  // Robust plane fit: inverse depth 1/z is linear in the pixel coordinates for a plane seen by a
  // pinhole camera. After a first least-squares fit, pixels whose residual exceeds this many
  // robust sigmas (1.4826 MAD) are dropped and the plane is refitted. 3.5: Iglewicz-Hoaglin.
  double outlier_sigmas = 3.5;
};

struct DepthReading {
  bool ok = false;
  std::string reason = "not read";  // why not ok, empty when ok
  double z_m = 0;                   // depth of the fitted plane at the subpixel corner
  int valid_pixels = 0;             // non-zero pixels in the window
  int inliers = 0;                  // pixels kept by the plane fit
};

// The depth images ReadDepthAt reads: CV_16UC1 (RealSense-style 16-bit PNG, 0 = no data),
// CV_32FC1 (32-bit float TIFF depth map; 0, NaN or infinity = no data) and CV_32FC3 (organized
// XYZ point cloud, a 3-channel float TIFF whose samples are X, Y, Z: cv::imread returns them as
// channels Z, Y, X, and channel 0, Z, is read; same no-data values).
bool IsDepthImageType(int cv_type);

// Reads the depth at subpixel `corner_px` of one frame (IsDepthImageType): z = value times
// `scale_m_per_unit` (16-bit: the depth scale; float: 1 for metres, 0.001 for millimetres). The
// image must be aligned with the colour image in which the corner was found.
DepthReading ReadDepthAt(const cv::Mat& depth, double scale_m_per_unit,
                         const Eigen::Vector2d& corner_px, const DepthReadOptions& options = {});

struct AveragedDepth {
  bool ok = false;
  std::string reason = "not read";
  double z_m = 0;            // mean of the per-frame readings that are ok
  int frames_used = 0;
  int frames_total = 0;
  double frame_std_m = 0;    // sample std of the per-frame readings (0 for one frame)
  std::vector<DepthReading> frames;  // one per input frame
};

// Seed 000 averages several depth readings (5) of the same corner. The frames that give no
// reading are skipped; ok = false when fewer than min_frames give one (the reason names the first
// frame's problem).
AveragedDepth AverageDepthAt(const std::vector<cv::Mat>& frames, double scale_m_per_unit,
                             const Eigen::Vector2d& corner_px, int min_frames = 1,
                             const DepthReadOptions& options = {});

// p_in_cam of a (distorted) pixel at depth z: the pixel is undistorted with the camera's model,
// then x = x_n z, y = y_n z (seed 000 eq. 2 on undistorted normalised coordinates).
Eigen::Vector3d DeprojectPixel(const CameraIntrinsics& camera, const Eigen::Vector2d& pixel_px,
                               double z_m);

}  // namespace handeye::detection
