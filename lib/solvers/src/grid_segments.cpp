// The space-grid method's segments (seed 002: pure translations, rotations about one point,
// compensation poses) recognised from the robot poses, and its geometric building blocks.
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "grid_internal.h"
#include "handeye/solvers/grid.h"

namespace handeye {

namespace grid_internal {

double CommonFixedPoint(const std::vector<PoseSample>& samples, const std::vector<std::size_t>& idx,
                        Eigen::Vector3d* c) {
  const std::size_t n = idx.size();
  Eigen::MatrixXd a(3 * (n - 1), 3);
  Eigen::VectorXd b(3 * (n - 1));
  const Pose& p0 = samples[idx[0]].base_from_flange;
  for (std::size_t k = 1; k < n; ++k) {
    const Pose& pk = samples[idx[k]].base_from_flange;
    a.block<3, 3>(3 * (k - 1), 0) = pk.linear() - p0.linear();
    b.segment<3>(3 * (k - 1)) = p0.translation() - pk.translation();
  }
  *c = a.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k : idx) mean += samples[k].base_from_flange * *c;
  mean /= static_cast<double>(n);
  double ss = 0.0;
  for (std::size_t k : idx) ss += (samples[k].base_from_flange * *c - mean).squaredNorm();
  return std::sqrt(ss / static_cast<double>(n));
}

}  // namespace grid_internal

namespace {

using grid_internal::CommonFixedPoint;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

// Sample ids in visiting order: numeric ids ("2" < "10") by value, before any other id, which
// sort as strings. The recognised segments follow this order, not the order of the input, so that
// permuting the samples cannot change a group's reference (its first member, the start pose "1" of
// a plan) and with it the answer (solvers/properties GridMethodProperties.SampleOrder).
bool IdBefore(const std::string& a, const std::string& b) {
  auto numeric = [](const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  };
  const bool na = numeric(a), nb = numeric(b);
  if (na != nb) return na;
  if (!na) return a < b;
  const std::string sa = a.substr(std::min(a.find_first_not_of('0'), a.size()));
  const std::string sb = b.substr(std::min(b.find_first_not_of('0'), b.size()));
  if (sa.size() != sb.size()) return sa.size() < sb.size();
  return sa != sb ? sa < sb : a < b;
}

}  // namespace

GridSegments RecogniseGridSegments(const std::vector<PoseSample>& samples, const GridOptions& grid) {
  GridSegments seg;
  seg.source = "recognised from robot poses";
  const double max_rot = grid.max_translation_rotation_deg * kDegToRad;
  std::vector<bool> used(samples.size(), false);
  std::vector<std::size_t> order(samples.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return IdBefore(samples[a].id, samples[b].id);
  });
  auto same_orientation = [&](std::size_t a, std::size_t b) {
    return RotationDistanceRad(samples[a].base_from_flange.linear(),
                               samples[b].base_from_flange.linear()) < max_rot;
  };
  auto same_origin = [&](std::size_t a, std::size_t b) {
    return (samples[a].base_from_flange.translation() - samples[b].base_from_flange.translation())
               .norm() < grid.max_origin_motion_m;
  };
  // Greedy clustering: each sample, in id order (IdBefore), joins the first group whose reference
  // (first sample) it `matches`; it is kept there unless it `repeats` a member. Groups of two or
  // more are returned.
  auto cluster = [&](const std::function<bool(std::size_t, std::size_t)>& matches,
                     const std::function<bool(std::size_t, std::size_t)>& repeats) {
    std::vector<std::vector<std::size_t>> groups, out;
    for (std::size_t i : order) {
      auto it = std::find_if(groups.begin(), groups.end(),
                             [&](const std::vector<std::size_t>& g) { return matches(g[0], i); });
      if (it == groups.end()) {
        groups.push_back({i});
      } else if (std::none_of(it->begin(), it->end(), [&](std::size_t k) { return repeats(k, i); })) {
        it->push_back(i);
      }
    }
    for (auto& g : groups)
      if (g.size() >= 2) {
        out.push_back(g);
        for (std::size_t i : g) used[i] = true;
      }
    return out;
  };
  // Translation groups: the orientation of the group's first sample. Rotation groups: its flange
  // origin, distinct orientations (a repeated orientation is dropped).
  seg.translation_groups = cluster(same_orientation, [](std::size_t, std::size_t) { return false; });
  seg.rotation_groups = cluster(same_origin, same_orientation);
  // Compensation: the remaining samples, if at least four turn about one point off the origin.
  std::vector<std::size_t> rest;
  for (std::size_t i : order)
    if (!used[i]) rest.push_back(i);
  if (rest.size() >= 4) {
    Eigen::Vector3d c;
    if (CommonFixedPoint(samples, rest, &c) < grid.max_compensation_fixed_point_m &&
        c.norm() > grid.max_origin_motion_m)
      seg.compensation = rest;
  }
  return seg;
}

// ---- building blocks ----------------------------------------------------------------------

Eigen::Vector3d TwoPointCentre(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                               const Eigen::Vector3d& axis, double beta_rad) {
  const Eigen::Vector3d s = p2 - p1;
  return 0.5 * (p1 + p2 - axis.cross(s) / std::tan(0.5 * beta_rad));
}

bool FitCircle3d(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* centre,
                 Eigen::Vector3d* normal, double* radius) {
  const std::size_t n = points.size();
  if (n < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(n);
  Eigen::MatrixXd d(n, 3);
  for (std::size_t i = 0; i < n; ++i) d.row(i) = (points[i] - mean).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(d, Eigen::ComputeThinV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(1) > 1e-12 * std::max(1.0, sv(0)))) return false;  // collinear or coincident
  const Eigen::Vector3d e1 = svd.matrixV().col(0), e2 = svd.matrixV().col(1);
  // Kasa fit in the plane: x^2 + y^2 = 2 a x + 2 b y + k.
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (points[i] - mean).dot(e1), y = (points[i] - mean).dot(e2);
    a.row(i) << 2.0 * x, 2.0 * y, 1.0;
    b(i) = x * x + y * y;
  }
  const Eigen::Vector3d sol = a.colPivHouseholderQr().solve(b);
  *centre = mean + sol(0) * e1 + sol(1) * e2;
  *normal = svd.matrixV().col(2);
  *radius = std::sqrt(std::max(0.0, sol(2) + sol(0) * sol(0) + sol(1) * sol(1)));
  return centre->allFinite();
}

bool ClosestPointOfLines(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<Eigen::Vector3d>& directions, Eigen::Vector3d* closest) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - directions[k] * directions[k].transpose();
    a += proj;
    b += proj * points[k];
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  if (!(eig.eigenvalues()(0) > 1e-12)) return false;
  *closest = a.ldlt().solve(b);
  return closest->allFinite();
}

bool FitSphere(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* centre, double* radius,
               double* condition) {
  const std::size_t n = points.size();
  if (n < 4) return false;
  // Centred for conditioning: |p|^2 = 2 p.c + k, k = r^2 - |c|^2.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(n);
  Eigen::MatrixXd a(n, 4);
  Eigen::VectorXd b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = points[i] - mean;
    a.row(i) << 2.0 * p.transpose(), 1.0;
    b(i) = p.squaredNorm();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector4d sv = svd.singularValues();
  *condition = sv(3) > 0.0 ? sv(0) / sv(3) : std::numeric_limits<double>::infinity();
  if (!(sv(3) > 1e-12 * sv(0))) return false;
  const Eigen::Vector4d sol = svd.solve(b);
  *centre = mean + sol.head<3>();
  *radius = std::sqrt(std::max(0.0, sol(3) + sol.head<3>().squaredNorm()));
  return centre->allFinite();
}

const char* ToString(GridRotationFrom v) {
  return v == GridRotationFrom::kDirections ? "directions" : "registration";
}
const char* ToString(GridPositionFrom v) {
  return v == GridPositionFrom::kCircle ? "circle" : "two-point";
}
const char* ToString(GridCompensation v) {
  switch (v) {
    case GridCompensation::kNone: return "none";
    case GridCompensation::kSphere: return "sphere";
    case GridCompensation::kLinear: return "linear";
  }
  return "?";
}
bool GridOptions::IsValid(std::string* why) const {
  auto bad = [&](const char* name) {
    if (why) *why = std::string("invalid GridOptions: ") + name + " must be finite and > 0";
    return false;
  };
  auto ok = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!ok(max_translation_rotation_deg)) return bad("max_translation_rotation_deg");
  if (!ok(max_origin_motion_m)) return bad("max_origin_motion_m");
  if (!ok(min_translation_m)) return bad("min_translation_m");
  if (!ok(min_rotation_deg) || min_rotation_deg >= 180.0) return bad("min_rotation_deg (< 180)");
  if (!ok(axis_tolerance_deg)) return bad("axis_tolerance_deg");
  if (!ok(min_axis_angle_deg) || min_axis_angle_deg > 90.0) return bad("min_axis_angle_deg (<= 90)");
  if (!ok(max_compensation_fixed_point_m)) return bad("max_compensation_fixed_point_m");
  return true;
}

}  // namespace handeye
