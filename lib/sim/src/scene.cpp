#include "handeye/sim/scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "handeye/sim/random.h"

namespace handeye::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

Eigen::Matrix3d Rx(double deg) {
  return Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d Ry(double deg) {
  return Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d Rz(double deg) {
  return Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

[[noreturn]] void Fail(const std::string& message) { throw std::runtime_error(message); }

void CheckPose(const Pose& pose, const char* name) {
  std::string why;
  if (!IsFinite(pose)) Fail(std::string("SceneOptions::") + name + " has a non-finite entry");
  if (!IsRotation(pose.linear(), 1e-9, &why))
    Fail(std::string("SceneOptions::") + name + ": " + why);
}

// Pose of a fixed rotation applied about a point: x -> point + rotation * (x - point).
Pose RotationAbout(const Eigen::Vector3d& point, const Eigen::Matrix3d& rotation) {
  return MakePose(rotation, point - rotation * point);
}

// Moves the board along the ray through its centre so that the centre is at `distance_m`.
Pose WithDistance(const Pose& cam_from_target, const Eigen::Vector3d& centre_in_target,
                  double distance_m) {
  const Eigen::Vector3d q = cam_from_target * centre_in_target;
  Pose out = cam_from_target;
  out.translation() += q * (distance_m / q.norm()) - q;
  return out;
}

// One random view: camera centre on a sphere around the board centre (tilt from the normal on the
// viewer's side, i.e. -z of the target), optical axis through an aim point near the centre, roll
// about the optical axis relative to the board x axis.
Pose DrawView(const SceneOptions& o, std::mt19937_64& rng) {
  const Eigen::Vector3d m = o.board.Centre();
  const double d = UniformReal(rng, o.min_distance_m, o.max_distance_m);
  const double tilt = UniformReal(rng, 0.0, o.max_tilt_deg * kDegToRad);
  const double azimuth = UniformReal(rng, 0.0, 2.0 * kPi);
  const double roll = UniformReal(rng, -o.max_roll_deg * kDegToRad, o.max_roll_deg * kDegToRad);
  const double aim_x = UniformReal(rng, -o.max_aim_offset_m, o.max_aim_offset_m);
  const double aim_y = UniformReal(rng, -o.max_aim_offset_m, o.max_aim_offset_m);

  const Eigen::Vector3d centre_in_target =
      m + d * Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                              -std::cos(tilt));
  const Eigen::Vector3d aim = m + Eigen::Vector3d(aim_x, aim_y, 0.0);
  const Eigen::Vector3d z = (aim - centre_in_target).normalized();
  // Roll reference: the board x axis projected on the image plane (never parallel to z, because
  // the tilt is below 90 deg and the camera looks at the board plane from outside it).
  Eigen::Vector3d x0 = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x0.norm() < 1e-9) x0 = Eigen::Vector3d::UnitY() - z.y() * z;
  x0.normalize();
  const Eigen::Vector3d y0 = z.cross(x0);
  const Eigen::Vector3d x = std::cos(roll) * x0 + std::sin(roll) * y0;
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d target_r_cam;
  target_r_cam.col(0) = x;
  target_r_cam.col(1) = y;
  target_r_cam.col(2) = z;
  return MakePose(target_r_cam, centre_in_target).inverse();
}

// Robot pose that closes the chain for this view.
Pose RobotPoseFor(const SceneOptions& o, const Pose& cam_from_target) {
  if (o.setup == Setup::kEyeInHand)
    return o.base_from_target * cam_from_target.inverse() * o.flange_from_cam.inverse();
  return o.base_from_cam * cam_from_target * o.flange_from_target.inverse();
}

std::vector<Eigen::Vector2d> ProjectCorners(const SceneOptions& o, const Pose& cam_from_target) {
  std::vector<Eigen::Vector2d> px;
  const std::vector<Eigen::Vector3d> corners = o.board.CornersInTarget();
  px.reserve(corners.size());
  for (const Eigen::Vector3d& c : corners) px.push_back(o.camera.Project(cam_from_target * c));
  return px;
}

Scene EmptyScene(const SceneOptions& o) {
  Scene scene;
  scene.options = o;
  if (o.setup == Setup::kEyeInHand) {
    scene.flange_from_cam = o.flange_from_cam;
    scene.base_from_target = o.base_from_target;
  } else {
    scene.base_from_cam = o.base_from_cam;
    scene.flange_from_target = o.flange_from_target;
  }
  return scene;
}

void AppendSample(const SceneOptions& o, const Pose& cam_from_target, Scene* scene) {
  SimSample s;
  s.id = std::to_string(scene->samples.size() + 1);
  s.cam_from_target_true = cam_from_target;
  s.cam_from_target = cam_from_target;
  s.base_from_flange_true = RobotPoseFor(o, cam_from_target);
  s.base_from_flange = s.base_from_flange_true;
  s.corners_px_true = ProjectCorners(o, cam_from_target);
  s.corners_px = s.corners_px_true;
  scene->samples.push_back(std::move(s));
}

// Rejection sampling of one view from `draw`; throws with a summary of the rejections.
Pose DrawValid(const SceneOptions& o, const std::string& what, int sample_index,
               const std::function<Pose()>& draw) {
  std::map<std::string, int> reasons;
  for (int attempt = 0; attempt < o.max_attempts_per_sample; ++attempt) {
    const Pose candidate = draw();
    const std::string violation = ViewViolation(o, candidate);
    if (violation.empty()) return candidate;
    ++reasons[violation];
  }
  std::ostringstream os;
  os << what << ": cannot place the camera for sample " << sample_index + 1 << " after "
     << o.max_attempts_per_sample << " attempts: the constraints (distance " << o.min_distance_m
     << "-" << o.max_distance_m << " m, tilt <= " << o.max_tilt_deg << " deg, border "
     << o.border_px << " px, " << o.board.cols << "x" << o.board.rows << " board of "
     << o.board.square_m << " m squares, " << o.camera.width_px << "x" << o.camera.height_px
     << " image) cannot be met. Rejections:";
  for (const auto& [reason, count] : reasons) os << " " << count << "x " << reason << ";";
  Fail(os.str());
}

Eigen::Vector3d CheckedAxis(const Eigen::Vector3d& axis) {
  const double n = axis.norm();
  if (!axis.allFinite() || !(n > 1e-12))
    Fail("SynthesizeSingleAxisScene: the rotation axis must be finite and non-zero");
  return axis / n;
}

}  // namespace

CameraIntrinsics DefaultCamera() {
  CameraIntrinsics c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx_px = 600.0;
  c.fy_px = 600.0;
  c.cx_px = 320.0;
  c.cy_px = 240.0;
  return c;
}

BoardSpec EnvelopeBoard(const TargetSpec& target) {
  if (target.type == TargetType::kChessboard) return target.AsBoard();
  Eigen::Vector2d lo, hi;
  target.PatternExtent(&lo, &hi);
  // Inner corners from the origin in steps of the pitch, up to the pattern's far corner; the part
  // of the pattern at negative coordinates (half a circle) is within the scene's image border.
  BoardSpec b;
  b.square_m = target.pitch_m;
  b.cols = std::max(2, static_cast<int>(std::ceil(hi.x() / b.square_m - 1e-9)) + 1);
  b.rows = std::max(2, static_cast<int>(std::ceil(hi.y() / b.square_m - 1e-9)) + 1);
  return b;
}

BoardSpec DefaultBoard() {
  BoardSpec b;
  b.cols = 9;
  b.rows = 6;
  b.square_m = 0.025;
  return b;
}

Pose DefaultFlangeFromCam() {
  return MakePose(Rz(90.0) * Ry(-3.0) * Rx(5.0), Eigen::Vector3d(0.03, -0.05, 0.04));
}

Pose DefaultBaseFromTarget() {
  return MakePose(Rz(20.0) * Rx(180.0), Eigen::Vector3d(0.5, 0.0, 0.0));
}

Pose DefaultBaseFromCam() {
  return MakePose(Rz(-90.0) * Rx(170.0), Eigen::Vector3d(0.6, 0.1, 0.9));
}

Pose DefaultFlangeFromTarget() {
  return MakePose(Rz(4.0) * Rx(180.0), Eigen::Vector3d(-0.10, 0.05, 0.02));
}

Pose HandEyeTruth(const Scene& scene) {
  return scene.options.setup == Setup::kEyeInHand ? scene.flange_from_cam : scene.base_from_cam;
}

ViewGeometry MeasureView(const SceneOptions& o, const Pose& cam_from_target) {
  ViewGeometry g;
  const Eigen::Vector3d q = cam_from_target * o.board.Centre();
  g.distance_m = q.norm();
  const Eigen::Vector3d normal = cam_from_target.linear().col(2);
  const double c = std::clamp(q.dot(normal) / g.distance_m, -1.0, 1.0);
  g.tilt_deg = std::acos(c) / kDegToRad;
  g.all_in_front = true;
  g.min_margin_px = std::numeric_limits<double>::infinity();
  const double max_u = o.camera.width_px - 1.0, max_v = o.camera.height_px - 1.0;
  for (const Eigen::Vector3d& corner : o.board.CornersInTarget()) {
    const Eigen::Vector3d p = cam_from_target * corner;
    if (!(p.z() > 0.0)) {
      g.all_in_front = false;
      g.min_margin_px = -std::numeric_limits<double>::infinity();
      continue;
    }
    const Eigen::Vector2d uv = o.camera.Project(p);
    const double margin = std::min({uv.x(), max_u - uv.x(), uv.y(), max_v - uv.y()});
    g.min_margin_px = std::min(g.min_margin_px, margin);
  }
  return g;
}

std::string ViewViolation(const SceneOptions& o, const Pose& cam_from_target) {
  const ViewGeometry g = MeasureView(o, cam_from_target);
  // Small slack on the drawn quantities: they are exact by construction up to rounding.
  constexpr double kSlack = 1e-9;
  if (!g.all_in_front) return "corner behind the camera";
  if (g.distance_m < o.min_distance_m - kSlack) return "distance below min_distance_m";
  if (g.distance_m > o.max_distance_m + kSlack) return "distance above max_distance_m";
  if (g.tilt_deg > o.max_tilt_deg + kSlack) return "tilt above max_tilt_deg";
  if (!(g.min_margin_px >= o.border_px)) return "corner outside the image border";
  return {};
}

void ValidateSceneOptions(const SceneOptions& o) {
  std::string why;
  std::ostringstream os;
  if (o.samples < 1) os << "samples must be at least 1, got " << o.samples;
  else if (!o.board.IsValid(&why)) os << "board: " << why;
  else if (o.camera.width_px < 1 || o.camera.height_px < 1)
    os << "camera image size must be positive, got " << o.camera.width_px << "x"
       << o.camera.height_px;
  else if (!(std::isfinite(o.camera.fx_px) && o.camera.fx_px > 0 && std::isfinite(o.camera.fy_px) &&
             o.camera.fy_px > 0 && std::isfinite(o.camera.cx_px) && std::isfinite(o.camera.cy_px)))
    os << "camera focal lengths must be positive and the principal point finite";
  else if (!(std::isfinite(o.min_distance_m) && o.min_distance_m > 0.0))
    os << "min_distance_m must be positive, got " << o.min_distance_m;
  else if (!(std::isfinite(o.max_distance_m) && o.max_distance_m >= o.min_distance_m))
    os << "max_distance_m (" << o.max_distance_m << ") must be finite and >= min_distance_m ("
       << o.min_distance_m << ")";
  else if (!(o.max_tilt_deg >= 0.0 && o.max_tilt_deg < 90.0))
    os << "max_tilt_deg must be in [0, 90), got " << o.max_tilt_deg;
  else if (!(o.max_roll_deg >= 0.0 && o.max_roll_deg <= 180.0))
    os << "max_roll_deg must be in [0, 180], got " << o.max_roll_deg;
  else if (!(std::isfinite(o.max_aim_offset_m) && o.max_aim_offset_m >= 0.0))
    os << "max_aim_offset_m must be >= 0, got " << o.max_aim_offset_m;
  else if (!(std::isfinite(o.border_px) && o.border_px >= 0.0))
    os << "border_px must be >= 0, got " << o.border_px;
  else if (o.max_attempts_per_sample < 1)
    os << "max_attempts_per_sample must be at least 1, got " << o.max_attempts_per_sample;
  if (!os.str().empty()) Fail("invalid SceneOptions: " + os.str());
  if (o.setup == Setup::kEyeInHand) {
    CheckPose(o.flange_from_cam, "flange_from_cam");
    CheckPose(o.base_from_target, "base_from_target");
  } else {
    CheckPose(o.base_from_cam, "base_from_cam");
    CheckPose(o.flange_from_target, "flange_from_target");
  }
}

Scene SynthesizeScene(const SceneOptions& o, std::mt19937_64& rng) {
  ValidateSceneOptions(o);
  Scene scene = EmptyScene(o);
  scene.samples.reserve(static_cast<std::size_t>(o.samples));
  for (int i = 0; i < o.samples; ++i) {
    const Pose view = DrawValid(o, "SynthesizeScene", i, [&] { return DrawView(o, rng); });
    AppendSample(o, view, &scene);
  }
  return scene;
}

Scene SynthesizeSingleAxisScene(const SceneOptions& o, const Eigen::Vector3d& axis,
                                std::mt19937_64& rng) {
  ValidateSceneOptions(o);
  const Eigen::Vector3d a = CheckedAxis(axis);
  const Eigen::Vector3d m = o.board.Centre();
  const Pose reference =
      DrawValid(o, "SynthesizeSingleAxisScene", 0, [&] { return DrawView(o, rng); });
  // Axis in the target frame such that the flange turns about `a` (flange frame); see scene.h.
  // Eye-in-hand: R_flange_i = R_flange_ref * Exp(-theta * a) for a_t = R_ct_ref^T R_fc^T a.
  // Eye-to-hand: R_flange_i = R_flange_ref * Exp(theta * a) for a_t = R_ft^T a.
  const Eigen::Vector3d a_t =
      o.setup == Setup::kEyeInHand
          ? Eigen::Vector3d(reference.linear().transpose() * o.flange_from_cam.linear().transpose() *
                            a)
          : Eigen::Vector3d(o.flange_from_target.linear().transpose() * a);
  const double max_angle = o.max_tilt_deg * kDegToRad;
  Scene scene = EmptyScene(o);
  scene.samples.reserve(static_cast<std::size_t>(o.samples));
  for (int i = 0; i < o.samples; ++i) {
    const Pose view = DrawValid(o, "SynthesizeSingleAxisScene", i, [&] {
      const double theta = UniformReal(rng, -max_angle, max_angle);
      const double d = UniformReal(rng, o.min_distance_m, o.max_distance_m);
      const Pose turned = reference * RotationAbout(m, ExpSO3(theta * a_t));
      return WithDistance(turned, m, d);
    });
    AppendSample(o, view, &scene);
  }
  return scene;
}

Scene SynthesizePureTranslationScene(const SceneOptions& o, std::mt19937_64& rng) {
  ValidateSceneOptions(o);
  const Eigen::Vector3d m = o.board.Centre();
  const Pose reference =
      DrawValid(o, "SynthesizePureTranslationScene", 0, [&] { return DrawView(o, rng); });
  // Board centre directions uniform on the spherical cap inside the narrower half field of view.
  const double half_fov =
      std::atan(std::min(0.5 * o.camera.width_px / o.camera.fx_px,
                         0.5 * o.camera.height_px / o.camera.fy_px));
  Scene scene = EmptyScene(o);
  scene.samples.reserve(static_cast<std::size_t>(o.samples));
  for (int i = 0; i < o.samples; ++i) {
    const Pose view = DrawValid(o, "SynthesizePureTranslationScene", i, [&] {
      const double cos_angle = UniformReal(rng, std::cos(half_fov), 1.0);
      const double azimuth = UniformReal(rng, 0.0, 2.0 * kPi);
      const double d = UniformReal(rng, o.min_distance_m, o.max_distance_m);
      const double sin_angle = std::sqrt(std::max(0.0, 1.0 - cos_angle * cos_angle));
      const Eigen::Vector3d q =
          d * Eigen::Vector3d(sin_angle * std::cos(azimuth), sin_angle * std::sin(azimuth),
                              cos_angle);
      Pose view_pose = reference;  // same rotation matrix, bit for bit
      view_pose.translation() = q - reference.linear() * m;
      return view_pose;
    });
    AppendSample(o, view, &scene);
  }
  return scene;
}

}  // namespace handeye::sim
