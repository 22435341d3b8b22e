#include "plan_space.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace handeye::evaluation::plan {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
// Numerical slack of the half-space tests (metres, radians).
constexpr double kSlack = 1e-9;

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo == hi ? lo : std::uniform_real_distribution<double>(lo, hi)(rng);
}

std::string Vec(const Eigen::Vector3d& v, double scale, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << "(" << scale * v.x() << ", " << scale * v.y() << ", " << scale * v.z() << ")";
  return os.str();
}

// Outward half-spaces n . y <= d of the convex hull of 2D or 3D points (coordinates 0..dim-1 of
// each y): every hyperplane through `dim` of the points with all points on one side. O(n^(dim+1)),
// for the few dozen recorded poses of a calibration.
std::vector<std::pair<Eigen::Vector3d, double>> HullFaces(const std::vector<Eigen::Vector3d>& y, int dim) {
  std::vector<std::pair<Eigen::Vector3d, double>> faces;
  const std::size_t n = y.size();
  double scale = 0.0;
  for (const Eigen::Vector3d& p : y) scale = std::max(scale, p.norm());
  const double tol = 1e-9 * std::max(scale, 1e-3);
  auto add = [&](Eigen::Vector3d normal, const Eigen::Vector3d& on) {
    const double len = normal.norm();
    if (len < 1e-12 * std::max(scale * scale, 1e-12)) return;
    normal /= len;
    double lo = 0.0, hi = 0.0;
    for (const Eigen::Vector3d& p : y) {
      const double s = normal.dot(p - on);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    if (hi <= tol) faces.push_back({normal, normal.dot(on)});
    else if (lo >= -tol) faces.push_back({-normal, -normal.dot(on)});
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (dim == 2) {
        const Eigen::Vector3d e = y[j] - y[i];
        add(Eigen::Vector3d(-e.y(), e.x(), 0.0), y[i]);
        continue;
      }
      for (std::size_t k = j + 1; k < n; ++k) add((y[j] - y[i]).cross(y[k] - y[i]), y[i]);
    }
  // Coplanar points give the same face many times: keep one of each.
  std::sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) {
    for (int c = 0; c < 3; ++c)
      if (a.first[c] != b.first[c]) return a.first[c] < b.first[c];
    return a.second < b.second;
  });
  std::vector<std::pair<Eigen::Vector3d, double>> unique;
  for (const auto& f : faces)
    if (unique.empty() || (unique.back().first - f.first).norm() > 1e-9 || std::abs(unique.back().second - f.second) > tol)
      unique.push_back(f);
  return unique;
}

Eigen::Matrix3d MeanRotation(const std::vector<Eigen::Matrix3d>& rotations) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& r : rotations) sum += r;
  return ProjectToSO3(sum);
}

// A uniformly random rotation by at most `max_angle_rad` about a uniformly random axis.
Eigen::Matrix3d SmallRotation(std::mt19937_64& rng, double max_angle_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  axis.normalize();
  return ExpSO3(axis * Uniform(rng, 0.0, max_angle_rad));
}

// The camera orientation (columns x, y, z in the world) whose optical axis z points along `dir`,
// rolled by `roll` about it.
Eigen::Matrix3d LookAlong(const Eigen::Vector3d& dir, double roll) {
  const Eigen::Vector3d z = dir.normalized();
  Eigen::Vector3d x0 = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x0.norm() < 1e-6) x0 = Eigen::Vector3d::UnitY() - z.y() * z;
  x0.normalize();
  const Eigen::Vector3d y0 = z.cross(x0);
  Eigen::Matrix3d r;
  r.col(0) = std::cos(roll) * x0 + std::sin(roll) * y0;
  r.col(2) = z;
  r.col(1) = z.cross(r.col(0));
  return r;
}

}  // namespace

Pose WorldFromCam(const Pose& base_from_flange, const Pose& hand_from_cam, Setup setup) {
  return (setup == Setup::kEyeInHand ? base_from_flange : base_from_flange.inverse()) * hand_from_cam;
}

Pose FlangeForCam(const Pose& world_from_cam, const Pose& hand_from_cam, Setup setup) {
  const Pose world_from_hand = world_from_cam * hand_from_cam.inverse();
  return setup == Setup::kEyeInHand ? world_from_hand : world_from_hand.inverse();
}

Pose NearbyPose(const Pose& base_from_flange, const Pose& hand_from_cam, Setup setup, const Eigen::Vector3d& centre,
                double angle_rad, double step_m, std::mt19937_64& rng) {
  const Pose cam = WorldFromCam(base_from_flange, hand_from_cam, setup);
  const Eigen::Matrix3d turn = SmallRotation(rng, angle_rad);
  Pose moved = Pose::Identity();
  moved.linear() = ProjectToSO3(turn * cam.linear() * ExpSO3(Eigen::Vector3d(0, 0, Uniform(rng, -angle_rad, angle_rad))));
  moved.translation() = centre + turn * (cam.translation() - centre);
  Pose t = FlangeForCam(moved, hand_from_cam, setup);
  for (int a = 0; a < 3; ++a) t.translation()[a] += Uniform(rng, -step_m, step_m);
  return t;
}

PositionRegion PositionRegion::Hull(const std::vector<Eigen::Vector3d>& points, double flat_m) {
  PositionRegion r;
  r.flat_m_ = flat_m;
  if (points.empty()) throw std::invalid_argument("the workspace needs at least one recorded position");
  for (const Eigen::Vector3d& p : points) r.centre_ += p;
  r.centre_ /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) centred.col(static_cast<Eigen::Index>(k)) = points[k] - r.centre_;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullU);
  r.axes_ = svd.matrixU();
  if (r.axes_.determinant() < 0) r.axes_.col(2) *= -1.0;
  r.dimension_ = 0;
  for (int a = 0; a < 3; ++a)
    if (svd.singularValues()(a) / std::sqrt(static_cast<double>(points.size())) > flat_m) r.dimension_ = a + 1;
  std::vector<Eigen::Vector3d> y;
  for (const Eigen::Vector3d& p : points) y.push_back(r.axes_.transpose() * (p - r.centre_));
  r.lo_ = r.hi_ = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : y) {
    r.lo_ = r.lo_.cwiseMin(q);
    r.hi_ = r.hi_.cwiseMax(q);
  }
  for (int a = r.dimension_; a < 3; ++a) {
    r.lo_[a] = -flat_m;
    r.hi_[a] = flat_m;
  }
  if (r.dimension_ >= 2) r.faces_ = HullFaces(y, r.dimension_);
  std::ostringstream os;
  const char* shape[] = {"a point", "a segment", "a polygon", "a polyhedron"};
  os << "convex hull of the " << points.size() << " recorded flange positions (" << shape[r.dimension_]
     << ", centre " << Vec(r.centre_, 1000.0, 1) << " mm, extent " << Vec(r.hi_ - r.lo_, 1000.0, 1)
     << " mm along its principal axes)";
  r.what_ = os.str();
  return r;
}

PositionRegion PositionRegion::Box(const PositionBox& box) {
  PositionRegion r;
  r.centre_ = Eigen::Vector3d::Zero();
  r.axes_ = Eigen::Matrix3d::Identity();
  r.lo_ = box.min;
  r.hi_ = box.max;
  r.dimension_ = -1;  // box: Contains tests the extents only
  r.what_ = "the box " + Vec(box.min, 1000.0, 1) + " - " + Vec(box.max, 1000.0, 1) + " mm (base frame)";
  return r;
}

bool PositionRegion::Contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d y = axes_.transpose() * (p - centre_);
  for (int a = 0; a < 3; ++a)
    if (y[a] < lo_[a] - kSlack || y[a] > hi_[a] + kSlack) return false;
  if (dimension_ == 1 || dimension_ < 0) return true;
  if (dimension_ == 0) return true;
  Eigen::Vector3d in_hull = y;
  if (dimension_ == 2) in_hull.z() = 0.0;
  for (const auto& [n, d] : faces_)
    if (n.dot(in_hull) > d + kSlack) return false;
  return true;
}

Eigen::Vector3d PositionRegion::Draw(std::mt19937_64& rng) const {
  Eigen::Vector3d y;
  for (int a = 0; a < 3; ++a) y[a] = Uniform(rng, lo_[a], hi_[a]);
  if (dimension_ >= 0)
    for (int a = std::max(dimension_, 0); a < 3; ++a) y[a] = 0.0;  // flat directions: on the recorded plane
  return centre_ + axes_ * y;
}

std::string PositionRegion::Describe() const { return what_; }

OrientationRange OrientationRange::Of(const std::vector<Eigen::Matrix3d>& rotations) {
  OrientationRange o;
  if (rotations.empty()) throw std::invalid_argument("the workspace needs at least one recorded orientation");
  o.mean_ = MeanRotation(rotations);
  o.lo_ = Eigen::Vector3d::Constant(kPi);
  o.hi_ = Eigen::Vector3d::Constant(-kPi);
  for (const Eigen::Matrix3d& r : rotations) {
    const Eigen::Vector3d w = LogSO3(o.mean_.transpose() * r);
    o.lo_ = o.lo_.cwiseMin(w);
    o.hi_ = o.hi_.cwiseMax(w);
  }
  return o;
}

bool OrientationRange::Contains(const Eigen::Matrix3d& r) const {
  const Eigen::Vector3d w = LogSO3(mean_.transpose() * r);
  for (int a = 0; a < 3; ++a)
    if (w[a] < lo_[a] - 1e-9 || w[a] > hi_[a] + 1e-9) return false;
  return true;
}

Eigen::Matrix3d OrientationRange::Draw(std::mt19937_64& rng) const {
  Eigen::Vector3d w;
  for (int a = 0; a < 3; ++a) w[a] = Uniform(rng, lo_[a], hi_[a]);
  return mean_ * ExpSO3(w);
}

std::string OrientationRange::Describe() const {
  return "flange orientations whose rotation vector from the recorded mean orientation lies in the recorded "
         "range per axis, " + Vec(lo_, kDegPerRad, 1) + " to " + Vec(hi_, kDegPerRad, 1) + " deg";
}

ViewModel ViewModel::FromRecording(const std::vector<Eigen::Vector3d>& points, const std::vector<Pose>& recorded,
                                   const std::optional<CameraIntrinsics>& camera, double border_px) {
  ViewModel v;
  if (points.empty()) throw std::invalid_argument("the view model needs the target's points");
  if (recorded.empty()) throw std::invalid_argument("the view model needs at least one recorded view");
  v.points_ = points;
  v.camera_ = camera;
  v.border_px_ = border_px;
  for (const Eigen::Vector3d& p : points) v.centroid_ += p;
  v.centroid_ /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) centred.col(static_cast<Eigen::Index>(k)) = points[k] - v.centroid_;
  v.extent_m_ = std::sqrt(centred.squaredNorm() / static_cast<double>(points.size()));
  if (points.size() >= 3) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullU);
    const Eigen::Vector3d s = svd.singularValues();
    // Planar: the thinnest direction holds under 5 % of the spread (a printed board: well under).
    if (s(2) < 0.05 * s(1)) {
      Eigen::Vector3d n = svd.matrixU().col(2);
      // Oriented towards the side the recorded cameras are on.
      if (n.dot(recorded.front().translation() - v.centroid_) < 0) n = -n;
      v.normal_ = n;
    }
  }
  v.min_distance_m_ = 1e300;
  for (const Pose& world_from_cam : recorded) {
    const Pose cam_from_world = world_from_cam.inverse();
    const Eigen::Vector3d c = cam_from_world * v.centroid_;
    v.min_distance_m_ = std::min(v.min_distance_m_, c.norm());
    v.max_distance_m_ = std::max(v.max_distance_m_, c.norm());
    if (v.normal_) {
      const Eigen::Vector3d to_camera = (world_from_cam.translation() - v.centroid_).normalized();
      v.max_tilt_deg_ = std::max(v.max_tilt_deg_, std::acos(std::clamp(v.normal_->dot(to_camera), -1.0, 1.0)) * kDegPerRad);
    }
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d q = cam_from_world * p;
      if (q.z() <= 0) continue;
      v.max_tan_x_ = std::max(v.max_tan_x_, std::abs(q.x() / q.z()));
      v.max_tan_y_ = std::max(v.max_tan_y_, std::abs(q.y() / q.z()));
    }
  }
  return v;
}

ViewCheck ViewModel::Check(const Pose& world_from_cam) const {
  ViewCheck c;
  const Pose cam_from_world = world_from_cam.inverse();
  c.distance_m = (cam_from_world * centroid_).norm();
  if (normal_) {
    const Eigen::Vector3d to_camera = (world_from_cam.translation() - centroid_).normalized();
    c.tilt_deg = std::acos(std::clamp(normal_->dot(to_camera), -1.0, 1.0)) * kDegPerRad;
  }
  if (c.distance_m < min_distance_m_ - kSlack || c.distance_m > max_distance_m_ + kSlack) {
    c.why = "distance to the target outside the recorded range";
    return c;
  }
  if (normal_ && c.tilt_deg > max_tilt_deg_ + 1e-9) {
    c.why = "target tilted more than in any recorded view";
    return c;
  }
  c.min_margin_px = 1e300;
  for (const Eigen::Vector3d& p : points_) {
    const Eigen::Vector3d q = cam_from_world * p;
    if (!(q.z() > 1e-3)) {
      c.why = "a target point behind the camera";
      return c;
    }
    if (!camera_) {
      if (std::abs(q.x() / q.z()) > max_tan_x_ + 1e-12 || std::abs(q.y() / q.z()) > max_tan_y_ + 1e-12) {
        c.why = "a target point outside the field of view the recording shows";
        return c;
      }
      continue;
    }
    // The distortion model is only meaningful near the image: test the undistorted direction first.
    const double tan_limit = 2.0 * std::max(camera_->width_px, camera_->height_px) / std::min(camera_->fx_px, camera_->fy_px);
    if (std::abs(q.x() / q.z()) > tan_limit || std::abs(q.y() / q.z()) > tan_limit) {
      c.why = "a target point outside the image";
      return c;
    }
    const Eigen::Vector2d u = camera_->Project(q);
    const double margin = std::min({u.x(), u.y(), camera_->width_px - 1.0 - u.x(), camera_->height_px - 1.0 - u.y()});
    c.min_margin_px = std::min(c.min_margin_px, margin);
    if (!(margin >= border_px_)) {
      c.why = "a target point outside the image (or within the border)";
      return c;
    }
  }
  if (!camera_) c.min_margin_px = 0.0;
  c.ok = true;
  return c;
}

std::string ViewModel::Describe() const {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(3);
  os << "every one of the " << points_.size() << " target points in front of the camera and ";
  if (camera_)
    os << "at least " << border_px_ << " px inside the " << camera_->width_px << "x" << camera_->height_px << " image";
  else
    os << "inside the field of view the recording shows (|x/z| <= " << max_tan_x_ << ", |y/z| <= " << max_tan_y_ << ")";
  os << "; the target centroid " << min_distance_m_ << "-" << max_distance_m_ << " m from the camera";
  os.precision(1);
  if (normal_) os << ", tilted at most " << max_tilt_deg_ << " deg (the recorded range)";
  return os.str();
}

CandidateDraws DrawCandidates(const PositionRegion& region, const OrientationRange& range, const ViewModel& view,
                              const std::vector<Pose>& reachable, const Pose& x, Setup setup, int wanted,
                              int max_draws, std::mt19937_64& rng) {
  CandidateDraws out;
  std::uniform_int_distribution<std::size_t> pick(0, reachable.size() - 1);
  while (static_cast<int>(out.candidates.size()) < wanted && out.draws < max_draws) {
    const int kind = out.draws % (setup == Setup::kEyeInHand ? 3 : 2);
    ++out.draws;
    Pose t = Pose::Identity();
    t.translation() = region.Draw(rng);
    if (kind == 0) {
      t.linear() = range.Draw(rng);
    } else if (kind == 1) {
      // Near a recorded orientation: a robot that reached it reaches its neighbourhood.
      t.linear() = ProjectToSO3(reachable[pick(rng)].linear() * SmallRotation(rng, 15.0 * kPi / 180.0));
    } else {
      // Eye-in-hand: the camera aimed at a point of the target, at any roll about its axis. The
      // camera centre depends on the flange orientation: a few fixed-point steps settle it.
      Eigen::Vector3d aim = view.centroid();
      std::normal_distribution<double> n(0.0, 0.3 * view.extent_m());
      aim += Eigen::Vector3d(n(rng), n(rng), n(rng));
      const double roll = Uniform(rng, -kPi, kPi);
      Eigen::Matrix3d r = reachable[pick(rng)].linear();
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d centre = t.translation() + r * x.translation();
        r = LookAlong(aim - centre, roll) * x.linear().transpose();
      }
      t.linear() = ProjectToSO3(r);
    }
    if (!region.Contains(t.translation()) || !range.Contains(t.linear())) {
      ++out.outside_workspace;
      continue;
    }
    const ViewCheck check = view.Check(WorldFromCam(t, x, setup));
    if (!check.ok) {
      ++out.out_of_view;
      out.last_view_problem = check.why;
      continue;
    }
    out.candidates.push_back({t, check});
  }
  return out;
}

}  // namespace handeye::evaluation::plan
