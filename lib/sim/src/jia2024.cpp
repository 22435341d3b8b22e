#include "handeye/sim/jia2024.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "handeye/sim/pnp_noise.h"
#include "handeye/sim/random.h"
#include "handeye/sim/scene.h"

namespace handeye::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::Matrix3d R(double deg, int axis) {
  return Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// Draws of the robot's absolute-accuracy error field (jia2024.h).
struct RobotError {
  Eigen::Vector3d offset, rotation0;
  Eigen::Matrix3d gradient, rotation_gradient;
  Eigen::Vector3d ref;
};

Pose TrueFlange(const RobotError& e, const Pose& commanded, const Jia2024Options& o,
                std::mt19937_64& rng) {
  const Eigen::Vector3d dx = commanded.translation() - e.ref;
  const Eigen::Vector3d t_err = e.offset + e.gradient * dx;
  const Eigen::Vector3d w_err = e.rotation0 + e.rotation_gradient * dx;
  Pose out = MakePose(ExpSO3(w_err) * commanded.linear(), commanded.translation() + t_err);
  const Eigen::Vector3d rep_w = o.repeatability_deg * kDegToRad * StandardNormal3(rng);
  const Eigen::Vector3d rep_t = o.repeatability_m * StandardNormal3(rng);
  return out * MakePose(ExpSO3(rep_w), rep_t);
}

Jia2024Sample Observe(const std::string& id, const Pose& commanded, const RobotError& err,
                      const Jia2024Options& o, std::mt19937_64& rng) {
  Jia2024Sample s;
  s.id = id;
  s.base_from_flange = commanded;
  s.base_from_flange_true = TrueFlange(err, commanded, o, rng);
  s.cam_from_target_true =
      (s.base_from_flange_true * o.flange_from_cam).inverse() * o.base_from_target;
  const std::vector<Eigen::Vector3d> corners = o.board.CornersInTarget();
  std::vector<Eigen::Vector2d> noise(corners.size());
  for (auto& n : noise) {
    const double u = StandardNormal(rng);
    const double v = StandardNormal(rng);
    n = o.pixel_sigma_px * Eigen::Vector2d(u, v);
  }
  s.cam_from_target = FirstOrderPnp(o.camera, corners, s.cam_from_target_true, noise);
  return s;
}

// Intersection of the ray through pixel (u, v) (no distortion: the scenario's camera has none)
// with the plane z = 0 of the target, in the camera frame.
Eigen::Vector3d RayOnBoardPlane(const CameraIntrinsics& c, const Eigen::Vector2d& uv,
                                const Pose& cam_from_target) {
  const Eigen::Vector3d ray((uv.x() - c.cx_px) / c.fx_px, (uv.y() - c.cy_px) / c.fy_px, 1.0);
  const Eigen::Vector3d n = cam_from_target.linear().col(2);
  const Eigen::Vector3d o = cam_from_target.translation();
  return ray * (n.dot(o) / n.dot(ray));
}

}  // namespace

CameraIntrinsics Jia2024Camera() {
  CameraIntrinsics c;
  c.width_px = 1280;
  c.height_px = 1024;
  c.fx_px = c.fy_px = 2000.0;
  c.cx_px = 640.0;
  c.cy_px = 512.0;
  return c;
}

BoardSpec Jia2024Board() { return BoardSpec{9, 7, 0.012}; }

Pose Jia2024FlangeFromCam() {
  return MakePose(R(-94.0, 2) * R(-5.6, 1) * R(1.0, 0), Eigen::Vector3d(0.012, -0.1705, 0.0071));
}

Pose Jia2024BaseFromTarget() {
  return MakePose(R(10.0, 2) * R(180.0, 0), Eigen::Vector3d(0.5, 0.1, 0.0));
}

GridPlanOptions Jia2024Plan() {
  GridPlanOptions p;
  p.step_x_m = p.step_y_m = p.step_z_m = 0.02;
  p.grid_half_count = 1;
  p.beta_deg = 6.0;
  p.rotation_steps = 3;
  p.gamma_deg = 5.0;
  return p;
}

bool Jia2024Options::IsValid(std::string* why) const {
  std::ostringstream os;
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!(camera_height_m > 0.0)) os << "camera_height_m must be > 0";
  else if (!nonneg(start_jitter_deg) || !nonneg(start_jitter_m)) os << "start jitter must be >= 0";
  else if (!nonneg(pixel_sigma_px) || !nonneg(repeatability_m) || !nonneg(repeatability_deg) ||
           !nonneg(absolute_offset_m) || !nonneg(absolute_gradient) || !nonneg(absolute_rotation_deg))
    os << "noise sigmas must be finite and >= 0";
  else if (baseline_samples < 3) os << "baseline_samples must be at least 3";
  else if (touch_points < 1) os << "touch_points must be at least 1";
  else if (!first_estimate_error_m.allFinite()) os << "first_estimate_error_m must be finite";
  if (os.str().empty()) return true;
  if (why) *why = "invalid Jia2024Options: " + os.str();
  return false;
}

Eigen::Vector3d Jia2024Scene::AbsoluteError(const Eigen::Vector3d& commanded) const {
  return absolute_offset_m + absolute_gradient * (commanded - reference_position_m);
}

Jia2024Scene SynthesizeJia2024(const Jia2024Options& o, std::mt19937_64& rng) {
  std::string why;
  if (!o.IsValid(&why)) throw std::runtime_error(why);
  Jia2024Scene scene;
  scene.options = o;
  scene.flange_from_cam = o.flange_from_cam;
  scene.base_from_target = o.base_from_target;

  // Start pose: camera axes = board axes (board z points into the belt), above the board centre.
  const Eigen::Vector3d centre = o.base_from_target * o.board.Centre();
  const Pose base_from_cam =
      MakePose(o.base_from_target.linear(), centre + Eigen::Vector3d(0, 0, o.camera_height_m));
  Pose start = base_from_cam * o.flange_from_cam.inverse();
  const double jr = o.start_jitter_deg * kDegToRad;
  Eigen::Vector3d jw, jt;
  for (int k = 0; k < 3; ++k) jw(k) = UniformReal(rng, -jr, jr);
  for (int k = 0; k < 3; ++k) jt(k) = UniformReal(rng, -o.start_jitter_m, o.start_jitter_m);
  start = start * MakePose(ExpSO3(jw), jt);

  // Robot error field.
  RobotError err;
  err.offset = o.absolute_offset_m * StandardNormal3(rng);
  for (int r = 0; r < 3; ++r) err.gradient.row(r) = o.absolute_gradient * StandardNormal3(rng).transpose();
  err.rotation0 = o.absolute_rotation_deg * kDegToRad * StandardNormal3(rng);
  for (int r = 0; r < 3; ++r)
    err.rotation_gradient.row(r) =
        (o.absolute_rotation_deg * kDegToRad / 0.5) * StandardNormal3(rng).transpose();
  err.ref = start.translation();
  scene.absolute_offset_m = err.offset;
  scene.absolute_gradient = err.gradient;
  scene.reference_position_m = err.ref;

  // Plan, with the view check from the true mount and board (what a nominal mount gives).
  GridPlanOptions plan = o.plan;
  plan.base_from_flange_start = start;
  Pose first = o.flange_from_cam;
  first.translation() += o.first_estimate_error_m;
  plan.estimate = first;
  plan.view = GridViewCheck{o.flange_from_cam, o.base_from_target, o.camera, o.board, 10.0};
  scene.plan = MakeGridPlan(plan);
  scene.labels = scene.plan.Labels();
  for (const PlannedPose& p : scene.plan.poses)
    if (p.in_view) scene.grid.push_back(Observe(p.id, p.base_from_flange, err, o, rng));

  // Baseline session: random views spread over the board (section 2.1, Tsai "uniformly sampled in
  // the field of view, with some randomness"), observed through the same robot and camera.
  SceneOptions so;
  so.samples = o.baseline_samples;
  so.camera = o.camera;
  so.board = o.board;
  so.flange_from_cam = o.flange_from_cam;
  so.base_from_target = o.base_from_target;
  so.min_distance_m = 0.8 * o.camera_height_m;
  so.max_distance_m = 1.2 * o.camera_height_m;
  so.max_tilt_deg = o.baseline_max_tilt_deg;
  so.max_roll_deg = 180.0;
  so.border_px = 10.0;
  const Scene views = SynthesizeScene(so, rng);
  for (const SimSample& v : views.samples)
    scene.baseline.push_back(Observe("b" + v.id, v.base_from_flange_true, err, o, rng));

  // Touch points across the start view, on the belt plane.
  const Jia2024Sample view = Observe("view", start, err, o, rng);
  scene.view_base_from_flange = start;
  const int cols = 10, rows = (o.touch_points + cols - 1) / cols;
  for (int k = 0; k < o.touch_points; ++k) {
    const double fu = (k % cols + 0.5) / cols, fv = (k / cols + 0.5) / rows;
    const Eigen::Vector2d uv(o.camera.width_px * (0.1 + 0.8 * fu), o.camera.height_px * (0.1 + 0.8 * fv));
    const Eigen::Vector3d p_true_cam = RayOnBoardPlane(o.camera, uv, view.cam_from_target_true);
    TouchPoint t;
    t.p_in_base_true = view.base_from_flange_true * o.flange_from_cam * p_true_cam;
    const double nu = StandardNormal(rng);
    const double nv = StandardNormal(rng);
    const Eigen::Vector2d noisy = uv + o.pixel_sigma_px * Eigen::Vector2d(nu, nv);
    t.p_in_cam = RayOnBoardPlane(o.camera, noisy, view.cam_from_target);
    scene.touch.push_back(t);
  }
  return scene;
}

}  // namespace handeye::sim
