// The motion plan of seed 002 (Jia et al., docs/METHOD_JIA2024.md): which flange poses to record
// for the space-grid method. Frames: docs/FRAMES.md; metres and radians inside, degrees only in
// names ending in _deg. Invalid options throw std::runtime_error naming the option.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/grid_types.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"

namespace handeye::sim {

// What the view check needs: a nominal (or estimated) camera mount, the board pose in the base,
// the camera and the board. A planned pose is flagged when a board corner would leave the image
// (closer than border_px to its edge) or fall behind the camera.
struct GridViewCheck {
  Pose flange_from_cam = Pose::Identity();
  Pose base_from_target = Pose::Identity();
  CameraIntrinsics camera;
  BoardSpec board;
  double border_px = 10.0;
};

struct GridPlanOptions {
  // Start pose of the flange, near the centre of the view (seed 002 section 2.1).
  Pose base_from_flange_start = Pose::Identity();
  // Translation grid (eq. 1-6): offsets i * step along the flange's own X, Y, Z for i in
  // [-grid_half_count, grid_half_count] on each axis: (2n+1)^3 poses, all with the start
  // orientation. 20 mm and n = 1 (27 poses) keep a 0.2-m board in view at 0.35 m.
  double step_x_m = 0.02;
  double step_y_m = 0.02;
  double step_z_m = 0.02;
  int grid_half_count = 1;
  // Rotations about the flange's X, Y and Z axes through its origin (section 1.2): angles
  // k * beta / rotation_steps for k = +-1 .. +-rotation_steps, plus the start pose as reference.
  // 10 deg keeps a camera 0.35 m away on the board; 1 step = the paper's two-point data.
  double beta_deg = 10.0;
  int rotation_steps = 1;
  // Compensation (section 1.3), planned when `estimate` (flange_from_cam of a first calibration)
  // is given: the start pose and four rotations by gamma about the estimated camera centre, about
  // camera X, Y, Z and (X + Y) / sqrt(2) (-gamma): four distinct axes so the five camera positions
  // are not coplanar for most offsets. 5 deg.
  std::optional<Pose> estimate;
  double gamma_deg = 5.0;
  // Flag poses that leave the board out of view (none when unset).
  std::optional<GridViewCheck> view;
};

struct PlannedPose {
  std::string id;  // "1", "2", ... in visiting order (ViSP file names pose_fPe_<id>.yaml)
  GridRole role = GridRole::kTranslation;
  int group = 0;
  // What the pose is, e.g. "grid x=+1 y=0 z=-1", "rot X +10 deg", "comp cam Y +5 deg",
  // "reference" (the start pose as a group's reference).
  std::string motion;
  Pose base_from_flange = Pose::Identity();
  bool in_view = true;       // false when the view check flags it
  double min_margin_px = 0;  // smallest corner distance to the image edge (view check only)
};

struct GridPlan {
  std::vector<PlannedPose> poses;
  // Labels for SolveGrid: one per pose, plus the grid reference (pose "1") as the reference of
  // every rotation group.
  std::vector<GridLabel> Labels() const;
  int FlaggedCount() const;
};

// Throws std::runtime_error naming the first invalid option.
void ValidateGridPlanOptions(const GridPlanOptions& options);

// Order: the translation grid (start pose first, group 0), then per axis X, Y, Z the rotations
// (groups 0, 1, 2; the start pose is their reference through Labels()), then the compensation.
GridPlan MakeGridPlan(const GridPlanOptions& options);

// Flange pose turned by `rotation` (flange frame axes) about the point `centre_in_flange`.
Pose RotateFlangeAbout(const Pose& base_from_flange, const Eigen::Vector3d& centre_in_flange,
                       const Eigen::Matrix3d& rotation);

}  // namespace handeye::sim
