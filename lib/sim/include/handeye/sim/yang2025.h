// The fixed-point experiment of seed 000 (Yang et al. 2025, section 5): an EC66-like arm with an
// Intel RealSense D405 on the flange looks at a 12x9-square chessboard (25 mm squares, 11x8 inner
// corners) lying on the table, from the east, south, west, north and from overhead. Each sample
// measures the 3D position in the camera frame of one or more inner corners, by deprojecting the
// detected pixel with the measured depth (seed 000 eq. 2). Frames and names: docs/FRAMES.md.
// Noise model and defaults: docs/METHOD_YANG2025.md ("Simulation").
//
// Noise of one measured point p_in_cam = ((u - cx) z / fx, (v - cy) z / fy, z):
//   depth:   z = z_true + sigma_z * n,  sigma_z = depth_noise_fraction * z_true * (z_true / 0.5 m)
//            (a fraction of the range at 0.5 m, growing with the range squared, like stereo depth);
//   pixels:  u = u_true + pixel_sigma_px * n (same for v), every corner of the board independently;
//   outliers: outlier_count training samples, chosen uniformly without replacement, get one
//            gross error, a uniformly random direction times a magnitude uniform in
//            [outlier_min_m, outlier_max_m], added to every measured point of the sample
//            (OutlierScope::kSample: "lighting", a wrong depth frame or pose) or to one of its
//            points chosen uniformly (kOnePoint: a corner whose depth or pixel is wrong).
// The target pose cam_from_target of each sample is what a PnP on the same noisy pixels of all
// corners returns, to first order: the true pose perturbed by the Gauss-Newton step of the pixel
// noise (no depth, so the outlier error is not in it).
//
// Every draw goes through the std::mt19937_64 passed in (lib/sim/random.h helpers); nothing seeds a
// generator or prints. Invalid options throw std::runtime_error naming the option.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/fixed_point_types.h"

namespace handeye::sim {

// D405 colour stream at 1280x720 (seed 000 Table 1): fx = fy = 650 px, principal point at the image
// centre, no distortion. 650 px is a horizontal field of view of 89 deg, inside the datasheet's
// 87 +- 3 deg, and close to the factory intrinsics D405 units report (640-655 px at 1280x720).
CameraIntrinsics D405ColourCamera();
// 12x9 squares of 25 mm (seed 000 Table 1): 11x8 inner corners.
BoardSpec Yang2025Board();
// A D405 on a flange adapter: 6 cm off the flange axis, 4 cm out, looking along the flange z axis
// with a few degrees of mounting error: R = Rz(-90 deg) * Ry(4 deg) * Rx(-3 deg),
// t = (0.06, 0.015, 0.04) m. No axis aligned, no zero component.
Pose Yang2025FlangeFromCam();
// Board on the table 0.45 m in front of the robot, face up: R = Rz(15 deg) * Rx(180 deg),
// t = (0.45, -0.05, 0.02) m (the first inner corner, point id 0, seed 000's P).
Pose Yang2025BaseFromTarget();
// Every inner-corner id of `board`: 0 .. cols*rows-1.
std::vector<int> AllCornerIds(const BoardSpec& board);

// Where the gross error of an outlier sample goes (Yang2025Options::outlier_scope).
enum class OutlierScope {
  kSample,    // every measured point of the sample, the same error
  kOnePoint,  // one measured point of the sample, chosen uniformly; the others stay good
};

struct Yang2025Options {
  // 20 training images (seed 000 section 5.2) and 20 more for evaluation.
  int train_samples = 20;
  int test_samples = 20;
  CameraIntrinsics camera = D405ColourCamera();
  BoardSpec board = Yang2025Board();
  Pose flange_from_cam = Yang2025FlangeFromCam();
  Pose base_from_target = Yang2025BaseFromTarget();
  // Corner ids (BoardSpec::CornersInTarget order) measured in every sample. {0}: the paper's single
  // fixed point P. AllCornerIds(board): the multi-point extension.
  std::vector<int> point_ids = {0};

  // Views. Samples cycle through the stations overhead, east, south, west, north (base x = east,
  // base y = north). Overhead: the optical axis within overhead_max_tilt_deg of straight down;
  // the four sides: tilted from straight down by a tilt uniform in [side_min_tilt_deg,
  // side_max_tilt_deg], towards an azimuth within +-azimuth_jitter_deg of the compass direction.
  // 0.30-0.50 m from the camera to the board centre: the D405's best range (7-50 cm) with the
  // whole board in view.
  double min_distance_m = 0.30;
  double max_distance_m = 0.50;
  double overhead_max_tilt_deg = 10.0;
  double side_min_tilt_deg = 20.0;
  double side_max_tilt_deg = 40.0;
  double azimuth_jitter_deg = 20.0;
  // Rotation of the camera about its optical axis, uniform in [-max_roll_deg, max_roll_deg]: an
  // operator turns the wrist between shots.
  double max_roll_deg = 60.0;
  // The optical axis meets the board plane within +-max_aim_offset_m of the board centre.
  double max_aim_offset_m = 0.03;
  // Every board corner projects at least border_px inside the image (draws are rejected otherwise,
  // at most max_attempts_per_sample times before std::runtime_error).
  double border_px = 20.0;
  int max_attempts_per_sample = 10000;

  // Depth noise, 1 sigma, as a fraction of the range at 0.5 m, growing with the range squared:
  // sigma_z = depth_noise_fraction * z * (z / 0.5 m). 0.005: 2.5 mm at 0.5 m, which is the
  // datasheet's "+-2 % at 50 cm" read as a ~2-sigma bound after averaging 5 frames (seed 000
  // section 5.2 averages 5 depth readings). In the solvers' terms (FixedPointOptions):
  // depth_sigma_at_1m_m = depth_noise_fraction / 0.5 m * 1 m^2 = 2 * depth_noise_fraction.
  double depth_noise_fraction = 0.005;
  // Corner detection noise, pixels, 1 sigma per coordinate (Harris + subpixel refinement).
  double pixel_sigma_px = 0.3;
  // Gross errors on P_C of training samples (test samples never get one): how many samples, the
  // range of the error's size, and whether it moves all the sample's points or one of them.
  int outlier_count = 2;
  double outlier_min_m = 0.005;
  double outlier_max_m = 0.015;
  OutlierScope outlier_scope = OutlierScope::kSample;
};

struct Yang2025Scene {
  Yang2025Options options;
  // Measured samples (ids "1".."n" for train, "t1".."tn" for test), with noise and outliers, and
  // the same samples noise-free (p_in_cam and cam_from_target exact). Each sample carries
  // cam_from_target (the first-order PnP pose described above; exact in the *_true vectors).
  std::vector<FixedPointSample> train;
  std::vector<FixedPointSample> test;
  std::vector<FixedPointSample> train_true;
  std::vector<FixedPointSample> test_true;
  // Measured pixels of every board corner (BoardSpec::CornersInTarget order) of each sample, in the
  // order of `train` / `test`: the same pixel noise as the points and the PnP pose (never the
  // outlier error, which is in the depth points only). Input of the reprojection method
  // (lib/sim/corners.h, Yang2025Corners).
  std::vector<std::vector<Eigen::Vector2d>> train_corners_px;
  std::vector<std::vector<Eigen::Vector2d>> test_corners_px;
  // Ids of the training samples that got a gross error, in the order of `train`.
  std::vector<std::string> outlier_ids;
  // Every observation that got the gross error, (sample id, point id), in the order of `train`:
  // all the points of each outlier sample (kSample) or the one point (kOnePoint).
  std::vector<std::pair<std::string, int>> outlier_points;
  // Ground truth.
  Pose flange_from_cam = Pose::Identity();
  Pose base_from_target = Pose::Identity();
  // (point id, p_in_base) for every id of options.point_ids, in that order.
  std::vector<std::pair<int, Eigen::Vector3d>> points_in_base;
};

// Throws std::runtime_error naming the first invalid option.
void ValidateYang2025Options(const Yang2025Options& options);

// Draws the scene: per training sample, then per test sample: the view (rejection sampled), then
// per board corner two pixel normals and one depth normal (drawn for every corner, so the noise of
// one corner does not depend on which ids are measured), then the outliers (per outlier sample:
// the sample, the size, the direction and, for kOnePoint only, the point). A zero sigma still
// draws, so for one generator state the noise scales linearly with the sigmas.
Yang2025Scene SynthesizeYang2025(const Yang2025Options& options, std::mt19937_64& rng);

}  // namespace handeye::sim
