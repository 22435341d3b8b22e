// The experiment of seed 002 (Jia et al., docs/METHOD_JIA2024.md "Simulation"): a UR5-like arm
// with an industrial camera on the flange over a conveyor belt; a chessboard lies on the belt.
// The robot visits the grid plan (grid_plan.h) from a start pose near the view centre that
// differs a little from run to run (section 2.1), then the compensation poses planned from a
// first estimate; a Tsai-style session of random poses over the same board is drawn for the
// baselines. Frames: docs/FRAMES.md.
//
// Robot model: the controller reports the commanded pose (what a pose file holds); the flange
// really is at commanded * E, with E = the absolute-accuracy error, a smooth function of the
// flange position (a fixed offset plus a gradient, drawn once per scene: pose-dependent like a
// kinematic calibration error, 1.8 mm over the workspace for the UR5 of the paper [16]), times an
// independent repeatability error per visit (0.03 mm, section 2.3).
// Camera: the target pose is a first-order PnP of the board corners with iid pixel noise
// (pnp_noise.h). Touch points (section 2.2): points on the belt plane across the field of view
// of the start pose, located by intersecting the noisy pixel ray with the belt plane from the
// measured board pose, then touched by the robot (with its absolute-accuracy error).
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/grid_types.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"
#include "handeye/sim/grid_plan.h"

namespace handeye::sim {

// 1280x1024 industrial camera with a 12-mm lens on 6-um pixels: fx = fy = 2000 px; at 0.35 m it
// sees 0.22 x 0.18 m of the belt.
CameraIntrinsics Jia2024Camera();
// 9x7 inner corners of 12 mm (0.096 x 0.072 m): in view from every grid and rotation pose.
BoardSpec Jia2024Board();
// The mount magnitudes of the paper's Tables 1-2 (x 12 mm, y -170.5 mm, z 7 mm, camera looking
// along the flange axis, turned by -94 deg about it with a few degrees of tilt):
// R = Rz(-94 deg) * Ry(-5.6 deg) * Rx(1.0 deg), t = (0.012, -0.1705, 0.0071) m.
Pose Jia2024FlangeFromCam();
// Board on the belt 0.5 m in front of the robot, face up: R = Rz(10 deg) * Rx(180 deg),
// t = (0.5, 0.1, 0.0) m.
Pose Jia2024BaseFromTarget();

// 20-mm grid, n = 1 (27 poses); rotations of +-6 deg in 3 steps per axis (7 points per circle:
// a camera 0.17 m off the flange axis keeps the board in view); compensation gamma 5 deg.
GridPlanOptions Jia2024Plan();

struct Jia2024Options {
  CameraIntrinsics camera = Jia2024Camera();
  BoardSpec board = Jia2024Board();
  Pose flange_from_cam = Jia2024FlangeFromCam();
  Pose base_from_target = Jia2024BaseFromTarget();
  // Start pose: the camera looks straight down at the board centre from this height, then the
  // start flange pose is perturbed by a rotation uniform in +-start_jitter_deg per axis and a
  // translation uniform in +-start_jitter_m per axis (section 2.1: "pose slightly different").
  double camera_height_m = 0.35;
  double start_jitter_deg = 2.0;
  double start_jitter_m = 0.005;
  // Plan (grid_plan.h); base_from_flange_start, estimate and view are filled in here. Poses the
  // view check flags are not visited (not in `grid`).
  GridPlanOptions plan = Jia2024Plan();
  // Compensation poses: planned from a first estimate that is the truth plus this error in the
  // camera position (flange frame, metres), a stand-in for a first calibration's error.
  Eigen::Vector3d first_estimate_error_m = Eigen::Vector3d(0.0015, -0.001, 0.002);
  // Noise.
  double pixel_sigma_px = 0.1;            // corner detection after subpixel refinement
  double repeatability_m = 0.03e-3;       // UR5 datasheet, 1 sigma per axis here
  double repeatability_deg = 0.001;
  double absolute_offset_m = 1.0e-3;      // constant part of the absolute error, 1 sigma per axis
  // Metres of error per metre of travel, 1 sigma per entry of the 3x3 gradient: about 0.6 mm of
  // change between the camera view and a point 0.35 m below it, inside the 1.8 mm of [16].
  double absolute_gradient = 1.0e-3;
  double absolute_rotation_deg = 0.02;    // constant rotation error, 1 sigma per axis
  // Baseline session (Tsai, Park): random views of the board, spread as the paper asks.
  int baseline_samples = 20;
  double baseline_max_tilt_deg = 25.0;
  // Touch points on the belt plane across the start view (section 2.2: 50).
  int touch_points = 50;
  bool IsValid(std::string* why) const;
};

struct Jia2024Sample {
  std::string id;
  Pose base_from_flange;       // reported by the controller (commanded)
  Pose base_from_flange_true;  // where the flange really was
  Pose cam_from_target;        // measured (first-order PnP)
  Pose cam_from_target_true;
};

struct TouchPoint {
  Eigen::Vector3d p_in_base_true = Eigen::Vector3d::Zero();  // on the belt plane
  Eigen::Vector3d p_in_cam = Eigen::Vector3d::Zero();        // measured (ray x belt plane)
};

struct Jia2024Scene {
  Jia2024Options options;
  GridPlan plan;                         // grid + rotations + compensation (ids = sample ids)
  std::vector<Jia2024Sample> grid;       // one per planned pose, same ids
  std::vector<Jia2024Sample> baseline;   // random session for the AX = XB baselines ("b1"...)
  std::vector<GridLabel> labels;         // plan.Labels()
  Pose view_base_from_flange;            // reported pose of the touch-point view (the start pose)
  std::vector<TouchPoint> touch;
  // Ground truth.
  Pose flange_from_cam;
  Pose base_from_target;
  // The robot's absolute-accuracy error at a commanded position (what the robot adds when it
  // touches a commanded point), metres.
  Eigen::Vector3d absolute_offset_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d absolute_gradient = Eigen::Matrix3d::Zero();
  Eigen::Vector3d reference_position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d AbsoluteError(const Eigen::Vector3d& commanded_in_base) const;
};

// Throws std::runtime_error naming the first invalid option (or a planned pose out of view).
Jia2024Scene SynthesizeJia2024(const Jia2024Options& options, std::mt19937_64& rng);

}  // namespace handeye::sim
