#include "handeye/sim/yang2025.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "handeye/sim/pnp_noise.h"
#include "handeye/sim/random.h"

namespace handeye::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// Range at which depth_noise_fraction is stated, metres.
constexpr double kDepthReferenceM = 0.5;

Eigen::Matrix3d Rx(double deg) {
  return Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d Ry(double deg) {
  return Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d Rz(double deg) {
  return Eigen::AngleAxisd(deg * kDegToRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

[[noreturn]] void Fail(const std::string& message) {
  throw std::runtime_error("invalid Yang2025Options: " + message);
}

void CheckPose(const Pose& pose, const char* name) {
  std::string why;
  if (!IsFinite(pose)) Fail(std::string(name) + " has a non-finite entry");
  if (!IsRotation(pose.linear(), 1e-9, &why)) Fail(std::string(name) + ": " + why);
}

// One view from station `station` (0 overhead, 1 east, 2 south, 3 west, 4 north): cam_from_base.
Pose DrawView(const Yang2025Options& o, int station, std::mt19937_64& rng) {
  const Eigen::Vector3d centre = o.base_from_target * o.board.Centre();
  const Eigen::Matrix3d rt = o.base_from_target.linear();
  // One draw per statement: the operands of + are unsequenced, and gcc and clang evaluate them in
  // opposite orders, so one expression with both draws gave a different scene per compiler (the
  // x and y offsets swapped). The order here (y first) is the one gcc used, so scenes made with
  // gcc are unchanged. Test: Yang2025Scenario.AimOffsetsAreDrawnInAFixedOrder.
  const double offset_y = UniformReal(rng, -o.max_aim_offset_m, o.max_aim_offset_m);
  const double offset_x = UniformReal(rng, -o.max_aim_offset_m, o.max_aim_offset_m);
  const Eigen::Vector3d aim = centre + rt.col(0) * offset_x + rt.col(1) * offset_y;
  const double distance = UniformReal(rng, o.min_distance_m, o.max_distance_m);
  double tilt_deg = 0.0, azimuth_deg = 0.0;
  if (station == 0) {
    tilt_deg = UniformReal(rng, 0.0, o.overhead_max_tilt_deg);
    azimuth_deg = UniformReal(rng, -180.0, 180.0);
  } else {
    tilt_deg = UniformReal(rng, o.side_min_tilt_deg, o.side_max_tilt_deg);
    // East 0, south 270 (= -90), west 180, north 90 degrees from base x towards base y.
    static const double kCompass[5] = {0.0, 0.0, -90.0, 180.0, 90.0};
    azimuth_deg = kCompass[station] + UniformReal(rng, -o.azimuth_jitter_deg, o.azimuth_jitter_deg);
  }
  const double tilt = tilt_deg * kDegToRad, azimuth = azimuth_deg * kDegToRad;
  const Eigen::Vector3d to_camera(std::sin(tilt) * std::cos(azimuth),
                                  std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
  const Eigen::Vector3d position = aim + distance * to_camera;
  const Eigen::Vector3d z = -to_camera;
  const Eigen::Vector3d ref = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x0 = (ref - ref.dot(z) * z).normalized();
  const Eigen::Vector3d y0 = z.cross(x0);
  Eigen::Matrix3d base_r_cam;
  base_r_cam << x0, y0, z;
  const double roll = UniformReal(rng, -o.max_roll_deg, o.max_roll_deg);
  base_r_cam = base_r_cam * Rz(roll);
  return MakePose(base_r_cam, position).inverse();
}

bool InView(const Yang2025Options& o, const Pose& cam_from_target) {
  for (const Eigen::Vector3d& c : o.board.CornersInTarget()) {
    const Eigen::Vector3d p = cam_from_target * c;
    if (!(p.z() > 0.0)) return false;
    const Eigen::Vector2d uv = o.camera.Project(p);
    if (uv.x() < o.border_px || uv.x() > o.camera.width_px - 1 - o.border_px ||
        uv.y() < o.border_px || uv.y() > o.camera.height_px - 1 - o.border_px)
      return false;
  }
  return true;
}

// One sample: draw a valid view, then the noise of every corner, and fill measured and true
// samples.
void AddSample(const Yang2025Options& o, const std::string& id, int station, std::mt19937_64& rng,
               FixedPointSample* measured, FixedPointSample* truth,
               std::vector<Eigen::Vector2d>* corners_px) {
  Pose cam_from_base;
  Pose cam_from_target;
  int attempt = 0;
  for (; attempt < o.max_attempts_per_sample; ++attempt) {
    cam_from_base = DrawView(o, station, rng);
    cam_from_target = cam_from_base * o.base_from_target;
    if (InView(o, cam_from_target)) break;
  }
  if (attempt == o.max_attempts_per_sample) {
    std::ostringstream os;
    os << "SynthesizeYang2025: sample " << id << ": no view with every corner at least "
       << o.border_px << " px inside the image after " << o.max_attempts_per_sample
       << " draws (distance, tilt or aim offset too large for the camera)";
    throw std::runtime_error(os.str());
  }
  const Pose base_from_flange = cam_from_base.inverse() * o.flange_from_cam.inverse();
  const std::vector<Eigen::Vector3d> corners = o.board.CornersInTarget();
  const std::size_t n = corners.size();
  std::vector<Eigen::Vector2d> pixel_noise(n);
  std::vector<double> depth_noise(n);
  for (std::size_t c = 0; c < n; ++c) {
    pixel_noise[c].x() = o.pixel_sigma_px * StandardNormal(rng);
    pixel_noise[c].y() = o.pixel_sigma_px * StandardNormal(rng);
    depth_noise[c] = StandardNormal(rng);
  }
  // First-order PnP on the same noisy pixels (pnp_noise.h).
  const Pose cam_from_target_measured = FirstOrderPnp(o.camera, corners, cam_from_target, pixel_noise);

  corners_px->resize(n);
  for (std::size_t c = 0; c < n; ++c)
    (*corners_px)[c] = o.camera.Project(cam_from_target * corners[c]) + pixel_noise[c];
  measured->id = truth->id = id;
  measured->base_from_flange = truth->base_from_flange = base_from_flange;
  measured->cam_from_target = cam_from_target_measured;
  truth->cam_from_target = cam_from_target;
  for (int point_id : o.point_ids) {
    const std::size_t c = static_cast<std::size_t>(point_id);
    const Eigen::Vector3d p = cam_from_target * corners[c];
    const Eigen::Vector2d uv = o.camera.Project(p);
    const double sigma_z = o.depth_noise_fraction * p.z() * (p.z() / kDepthReferenceM);
    const double z = p.z() + sigma_z * depth_noise[c];
    const Eigen::Vector2d uv_meas = uv + pixel_noise[c];
    // Seed 000 eq. (2): deprojection with the measured depth.
    const Eigen::Vector3d p_meas((uv_meas.x() - o.camera.cx_px) * z / o.camera.fx_px,
                                 (uv_meas.y() - o.camera.cy_px) * z / o.camera.fy_px, z);
    measured->points.push_back({point_id, p_meas});
    truth->points.push_back({point_id, p});
  }
}

}  // namespace

CameraIntrinsics D405ColourCamera() {
  CameraIntrinsics c;
  c.width_px = 1280;
  c.height_px = 720;
  c.fx_px = c.fy_px = 650.0;
  c.cx_px = 639.5;
  c.cy_px = 359.5;
  return c;
}

BoardSpec Yang2025Board() { return BoardSpec{11, 8, 0.025}; }

Pose Yang2025FlangeFromCam() {
  return MakePose(Rz(-90.0) * Ry(4.0) * Rx(-3.0), Eigen::Vector3d(0.06, 0.015, 0.04));
}

Pose Yang2025BaseFromTarget() {
  return MakePose(Rz(15.0) * Rx(180.0), Eigen::Vector3d(0.45, -0.05, 0.02));
}

std::vector<int> AllCornerIds(const BoardSpec& board) {
  std::vector<int> ids(static_cast<std::size_t>(std::max(0, board.CornerCount())));
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<int>(k);
  return ids;
}

void ValidateYang2025Options(const Yang2025Options& o) {
  std::string why;
  std::ostringstream os;
  if (o.train_samples < 0 || o.test_samples < 0)
    os << "train_samples and test_samples must be >= 0, got " << o.train_samples << " and "
       << o.test_samples;
  else if (!o.board.IsValid(&why))
    os << "board: " << why;
  else if (o.camera.width_px < 1 || o.camera.height_px < 1 || !(o.camera.fx_px > 0.0) ||
           !(o.camera.fy_px > 0.0) || !std::isfinite(o.camera.cx_px) ||
           !std::isfinite(o.camera.cy_px))
    os << "camera: image size and focal lengths must be positive, the principal point finite";
  else if (o.camera.HasDistortion())
    os << "camera: distortion is not modelled by the deprojection of seed 000 eq. (2); use an "
          "undistorted camera";
  else if (o.point_ids.empty())
    os << "point_ids must not be empty";
  else if (!(std::isfinite(o.min_distance_m) && o.min_distance_m > 0.0 &&
             std::isfinite(o.max_distance_m) && o.max_distance_m >= o.min_distance_m))
    os << "need 0 < min_distance_m <= max_distance_m, got " << o.min_distance_m << ", "
       << o.max_distance_m;
  else if (!(o.overhead_max_tilt_deg >= 0.0 && o.side_min_tilt_deg >= 0.0 &&
             o.side_max_tilt_deg >= o.side_min_tilt_deg && o.side_max_tilt_deg < 80.0 &&
             o.overhead_max_tilt_deg < 80.0))
    os << "tilts must satisfy 0 <= overhead_max_tilt_deg < 80 and 0 <= side_min_tilt_deg <= "
          "side_max_tilt_deg < 80";
  else if (!(o.azimuth_jitter_deg >= 0.0 && o.azimuth_jitter_deg <= 180.0))
    os << "azimuth_jitter_deg must be in [0, 180], got " << o.azimuth_jitter_deg;
  else if (!(o.max_roll_deg >= 0.0 && o.max_roll_deg <= 180.0))
    os << "max_roll_deg must be in [0, 180], got " << o.max_roll_deg;
  else if (!(std::isfinite(o.max_aim_offset_m) && o.max_aim_offset_m >= 0.0))
    os << "max_aim_offset_m must be >= 0, got " << o.max_aim_offset_m;
  else if (!(std::isfinite(o.border_px) && o.border_px >= 0.0))
    os << "border_px must be >= 0, got " << o.border_px;
  else if (o.max_attempts_per_sample < 1)
    os << "max_attempts_per_sample must be at least 1, got " << o.max_attempts_per_sample;
  else if (!(std::isfinite(o.depth_noise_fraction) && o.depth_noise_fraction >= 0.0))
    os << "depth_noise_fraction must be >= 0, got " << o.depth_noise_fraction;
  else if (!(std::isfinite(o.pixel_sigma_px) && o.pixel_sigma_px >= 0.0))
    os << "pixel_sigma_px must be >= 0, got " << o.pixel_sigma_px;
  else if (o.outlier_count < 0 || o.outlier_count > o.train_samples)
    os << "outlier_count must be in [0, train_samples], got " << o.outlier_count;
  else if (!(std::isfinite(o.outlier_min_m) && o.outlier_min_m >= 0.0 &&
             std::isfinite(o.outlier_max_m) && o.outlier_max_m >= o.outlier_min_m))
    os << "need 0 <= outlier_min_m <= outlier_max_m, got " << o.outlier_min_m << ", "
       << o.outlier_max_m;
  if (os.str().empty()) {
    std::set<int> seen;
    for (int id : o.point_ids) {
      if (id < 0 || id >= o.board.CornerCount()) {
        os << "point id " << id << " is not a corner of the " << o.board.cols << "x" << o.board.rows
           << " board";
        break;
      }
      if (!seen.insert(id).second) {
        os << "point id " << id << " appears twice";
        break;
      }
    }
  }
  if (!os.str().empty()) Fail(os.str());
  CheckPose(o.flange_from_cam, "flange_from_cam");
  CheckPose(o.base_from_target, "base_from_target");
}

Yang2025Scene SynthesizeYang2025(const Yang2025Options& o, std::mt19937_64& rng) {
  ValidateYang2025Options(o);
  Yang2025Scene scene;
  scene.options = o;
  scene.flange_from_cam = o.flange_from_cam;
  scene.base_from_target = o.base_from_target;
  const std::vector<Eigen::Vector3d> corners = o.board.CornersInTarget();
  for (int id : o.point_ids)
    scene.points_in_base.push_back(
        {id, o.base_from_target * corners[static_cast<std::size_t>(id)]});
  scene.train.resize(static_cast<std::size_t>(o.train_samples));
  scene.train_true.resize(scene.train.size());
  scene.train_corners_px.resize(scene.train.size());
  for (int i = 0; i < o.train_samples; ++i)
    AddSample(o, std::to_string(i + 1), i % 5, rng, &scene.train[i], &scene.train_true[i],
              &scene.train_corners_px[i]);
  scene.test.resize(static_cast<std::size_t>(o.test_samples));
  scene.test_true.resize(scene.test.size());
  scene.test_corners_px.resize(scene.test.size());
  for (int i = 0; i < o.test_samples; ++i)
    AddSample(o, "t" + std::to_string(i + 1), i % 5, rng, &scene.test[i], &scene.test_true[i],
              &scene.test_corners_px[i]);
  // Outliers: a partial Fisher-Yates shuffle picks outlier_count distinct training samples.
  std::vector<std::size_t> order(scene.train.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  // Per training sample: which of its points got the error (empty: none).
  std::vector<std::vector<std::size_t>> hit(order.size());
  for (int k = 0; k < o.outlier_count; ++k) {
    const std::size_t pick = static_cast<std::size_t>(k) + UniformIndex(rng, order.size() - k);
    std::swap(order[k], order[pick]);
    // Sequenced draws (see DrawView): the size first, as both gcc and clang evaluated it.
    const double size = UniformReal(rng, o.outlier_min_m, o.outlier_max_m);
    const Eigen::Vector3d error = RandomUnitVector(rng) * size;
    std::vector<PointObservation>& points = scene.train[order[k]].points;
    std::vector<std::size_t>& h = hit[order[k]];
    if (o.outlier_scope == OutlierScope::kOnePoint)
      h.push_back(UniformIndex(rng, points.size()));
    else
      for (std::size_t p = 0; p < points.size(); ++p) h.push_back(p);
    for (std::size_t p : h) points[p].p_in_cam += error;
  }
  for (std::size_t i = 0; i < scene.train.size(); ++i) {
    if (hit[i].empty()) continue;
    scene.outlier_ids.push_back(scene.train[i].id);
    for (std::size_t p : hit[i])
      scene.outlier_points.push_back({scene.train[i].id, scene.train[i].points[p].point_id});
  }
  return scene;
}

}  // namespace handeye::sim
