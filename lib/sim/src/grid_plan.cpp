#include "handeye/sim/grid_plan.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace handeye::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error("invalid GridPlanOptions: " + what);
}

std::string Signed(int v) { return v > 0 ? "+" + std::to_string(v) : std::to_string(v); }

std::string Deg(double v) {
  std::ostringstream os;
  os << (v > 0 ? "+" : "") << v << " deg";
  return os.str();
}

void CheckView(const GridViewCheck& view, PlannedPose* p) {
  const Pose cam_from_target =
      (p->base_from_flange * view.flange_from_cam).inverse() * view.base_from_target;
  double margin = std::numeric_limits<double>::infinity();
  const double max_u = view.camera.width_px - 1.0, max_v = view.camera.height_px - 1.0;
  for (const Eigen::Vector3d& c : view.board.CornersInTarget()) {
    const Eigen::Vector3d q = cam_from_target * c;
    if (!(q.z() > 0.0)) {
      margin = -std::numeric_limits<double>::infinity();
      break;
    }
    const Eigen::Vector2d uv = view.camera.Project(q);
    margin = std::min({margin, uv.x(), max_u - uv.x(), uv.y(), max_v - uv.y()});
  }
  p->min_margin_px = margin;
  p->in_view = margin >= view.border_px;
}

}  // namespace

Pose RotateFlangeAbout(const Pose& base_from_flange, const Eigen::Vector3d& centre_in_flange,
                       const Eigen::Matrix3d& rotation) {
  // flange_from_flange' = [R, c - R c]: the point c (flange frame) stays where it is.
  return base_from_flange * MakePose(rotation, centre_in_flange - rotation * centre_in_flange);
}

void ValidateGridPlanOptions(const GridPlanOptions& o) {
  std::string why;
  if (!IsFinite(o.base_from_flange_start) ||
      !IsRotation(o.base_from_flange_start.linear(), 1e-6, &why))
    Fail("base_from_flange_start is not a finite rigid transform " + why);
  for (double s : {o.step_x_m, o.step_y_m, o.step_z_m})
    if (!(std::isfinite(s) && s > 0.0)) Fail("the grid steps must be finite and > 0 metres");
  if (o.grid_half_count < 1 || o.grid_half_count > 10)
    Fail("grid_half_count must be in [1, 10], got " + std::to_string(o.grid_half_count));
  if (!(o.beta_deg > 0.0 && o.beta_deg < 90.0)) Fail("beta_deg must be in (0, 90)");
  if (o.rotation_steps < 1 || o.rotation_steps > 20)
    Fail("rotation_steps must be in [1, 20], got " + std::to_string(o.rotation_steps));
  if (!(o.gamma_deg > 0.0 && o.gamma_deg < 90.0)) Fail("gamma_deg must be in (0, 90)");
  if (o.estimate && (!IsFinite(*o.estimate) || !IsRotation(o.estimate->linear(), 1e-6, &why)))
    Fail("estimate is not a finite rigid transform " + why);
  if (o.view) {
    if (!o.view->board.IsValid(&why)) Fail("view.board: " + why);
    if (o.view->camera.width_px < 1 || !(o.view->camera.fx_px > 0.0))
      Fail("view.camera has no image size or focal length");
  }
}

GridPlan MakeGridPlan(const GridPlanOptions& o) {
  ValidateGridPlanOptions(o);
  GridPlan plan;
  auto add = [&](GridRole role, int group, const std::string& motion, const Pose& pose) {
    PlannedPose p;
    p.id = std::to_string(plan.poses.size() + 1);
    p.role = role;
    p.group = group;
    p.motion = motion;
    p.base_from_flange = pose;
    if (o.view) CheckView(*o.view, &p);
    plan.poses.push_back(p);
  };
  const Pose& start = o.base_from_flange_start;
  add(GridRole::kTranslation, 0, "reference", start);
  const int n = o.grid_half_count;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Eigen::Vector3d d(i * o.step_x_m, j * o.step_y_m, k * o.step_z_m);
        add(GridRole::kTranslation, 0, "grid x=" + Signed(i) + " y=" + Signed(j) + " z=" + Signed(k),
            start * MakePose(Eigen::Matrix3d::Identity(), d));
      }
  const char* names[3] = {"X", "Y", "Z"};
  for (int axis = 0; axis < 3; ++axis)
    for (int s = -o.rotation_steps; s <= o.rotation_steps; ++s) {
      if (s == 0) continue;
      const double angle = o.beta_deg * s / o.rotation_steps;
      const Eigen::Matrix3d r =
          Eigen::AngleAxisd(angle * kDegToRad, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      add(GridRole::kRotation, axis, std::string("rot ") + names[axis] + " " + Deg(angle),
          RotateFlangeAbout(start, Eigen::Vector3d::Zero(), r));
    }
  if (o.estimate) {
    const Pose& x = *o.estimate;
    const Eigen::Vector3d c = x.translation();
    add(GridRole::kCompensation, 0, "comp reference", start);
    const Eigen::Vector3d axes[4] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitZ(),
                                     Eigen::Vector3d(1, 1, 0).normalized()};
    const double signs[4] = {1, 1, 1, -1};
    const char* comp_names[4] = {"X", "Y", "Z", "XY"};
    for (int k = 0; k < 4; ++k) {
      // A rotation about camera axis a is, in the flange frame, about R_fc a through c.
      const double angle = signs[k] * o.gamma_deg;
      const Eigen::Matrix3d r_cam =
          Eigen::AngleAxisd(angle * kDegToRad, axes[k]).toRotationMatrix();
      const Eigen::Matrix3d r_flange = x.linear() * r_cam * x.linear().transpose();
      add(GridRole::kCompensation, 0, std::string("comp cam ") + comp_names[k] + " " + Deg(angle),
          RotateFlangeAbout(start, c, r_flange));
    }
  }
  return plan;
}

std::vector<GridLabel> GridPlan::Labels() const {
  std::vector<GridLabel> labels;
  if (poses.empty()) return labels;
  // The start pose first as the reference of each rotation group, so it leads every group.
  labels.push_back({poses[0].id, GridRole::kTranslation, 0});
  for (int axis = 0; axis < 3; ++axis) labels.push_back({poses[0].id, GridRole::kRotation, axis});
  for (std::size_t i = 1; i < poses.size(); ++i) labels.push_back({poses[i].id, poses[i].role, poses[i].group});
  return labels;
}

int GridPlan::FlaggedCount() const {
  return static_cast<int>(std::count_if(poses.begin(), poses.end(),
                                        [](const PlannedPose& p) { return !p.in_view; }));
}

}  // namespace handeye::sim
