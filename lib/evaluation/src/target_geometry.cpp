#include "handeye/evaluation/target_geometry.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <algorithm>
#include <iomanip>
#include <sstream>

namespace handeye::evaluation {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
// Below these a difference is rounding, whatever its standard error (noise-free data).
constexpr double kTinyRad = 1e-9, kTinyM = 1e-9, kTinyScale = 1e-9;

struct MeanSe {
  double mean = 0, se = 0;
};

MeanSe Summarise(const std::vector<double>& v) {
  MeanSe m;
  const double n = static_cast<double>(v.size());
  for (double x : v) m.mean += x / n;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.se = v.size() > 1 ? std::sqrt(ss / (n - 1.0) / n) : 0.0;
  return m;
}

bool Beyond(double value, double se, double sigmas, double tiny) {
  return std::abs(value) > tiny && std::abs(value) > sigmas * se;
}

double Ratio(double value, double se) { return se > 0 ? std::abs(value) / se : std::abs(value) > 0 ? INFINITY : 0.0; }

void Summary(const TargetGeometryOptions& o, TargetGeometryReport* r) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  if (!r->enough) {
    os << "image against depth: " << r->views.size() << " views with both (" << o.min_views
       << " needed), the target geometries are not compared";
    r->summary = os.str();
    return;
  }
  const double tilt_deg = r->mean_tilt_rad.norm() * kDegPerRad;
  const double tilt_se_deg = r->tilt_se_rad.norm() * kDegPerRad;
  os << (r->Disagrees() ? "image and depth DISAGREE on the target (" : "image and depth agree on the target (")
     << r->views.size() << " views): tilt " << std::setprecision(3) << tilt_deg << " +- " << tilt_se_deg << " deg, offset "
     << std::setprecision(2) << 1e3 * r->mean_offset_m << " +- " << 1e3 * r->offset_se_m << " mm along the normal, scale "
     << std::setprecision(5) << r->mean_scale << " +- " << r->scale_se;
  if (!r->Disagrees()) {
    os << ", each within " << std::setprecision(0) << o.sigmas << " standard errors";
  } else {
    os << std::setprecision(1) << " (";
    const char* sep = "";
    if (r->tilt_differs) {
      os << "tilt " << Ratio(r->mean_tilt_rad.norm(), r->tilt_se_rad.norm()) << " se";
      sep = ", ";
    }
    if (r->offset_differs) {
      os << sep << "offset " << Ratio(r->mean_offset_m, r->offset_se_m) << " se";
      sep = ", ";
    }
    if (r->scale_differs) os << sep << "scale " << Ratio(r->mean_scale - 1.0, r->scale_se) << " se";
    os << "): the depth sensor and the colour camera do not measure the same board, so methods that use the "
          "depth points and methods that use the image poses will differ by more than their uncertainties; "
          "check the depth-to-colour alignment and the depth unit";
  }
  r->summary = os.str();
}

}  // namespace

bool CompareViewGeometry(const std::vector<Eigen::Vector3d>& image_points, const std::vector<Eigen::Vector3d>& depth_points,
                         const Eigen::Vector3d& image_normal, ViewGeometry* view) {
  const std::size_t n = image_points.size();
  if (n < 3 || depth_points.size() != n) return false;
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (std::size_t k = 0; k < n; ++k) {
    src.col(static_cast<Eigen::Index>(k)) = image_points[k];
    dst.col(static_cast<Eigen::Index>(k)) = depth_points[k];
  }
  if (!src.allFinite() || !dst.allFinite() || !image_normal.allFinite()) return false;
  const Eigen::Matrix3Xd centred = src.colwise() - src.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  if (!(sv(1) > 1e-9 * sv(0))) return false;  // on one line: the tilt about it is undetermined
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, true);
  const Eigen::Matrix3d sr = t.topLeftCorner<3, 3>();
  view->scale = std::cbrt(sr.determinant());
  if (!(view->scale > 0)) return false;
  const Eigen::Vector3d ni = image_normal.normalized();
  const Eigen::Vector3d nd = (sr / view->scale) * ni;
  const Eigen::Vector3d c = ni.cross(nd);
  view->tilt_rad = Eigen::Vector3d::Zero();
  if (c.norm() > 0) view->tilt_rad = std::atan2(c.norm(), ni.dot(nd)) * c.normalized();
  view->offset_m = ni.dot(dst.rowwise().mean() - src.rowwise().mean());
  const Eigen::Matrix3Xd residual = dst - ((sr * src).colwise() + t.topRightCorner<3, 1>());
  view->residual_rms_m = std::sqrt(residual.squaredNorm() / static_cast<double>(n));
  view->points = static_cast<int>(n);
  return true;
}

TargetGeometryReport CompareTargetGeometry(const DatasetDetection& det, const TargetGeometryOptions& o) {
  TargetGeometryReport r;
  for (const SampleDetection& s : det.samples) {
    if (!s.usable() || !s.pose.ok || s.points.empty()) continue;
    std::vector<Eigen::Vector3d> image, depth;
    for (const PointObservation& p : s.points) {
      if (p.point_id < 0 || p.point_id >= det.target.PointCount()) continue;
      image.push_back(s.pose.cam_from_target * det.target.Point(p.point_id));
      depth.push_back(p.p_in_cam);
    }
    ViewGeometry v;
    v.id = s.id;
    if (static_cast<int>(image.size()) < std::max(3, o.min_points) ||
        !CompareViewGeometry(image, depth, s.pose.cam_from_target.linear().col(2), &v)) {
      ++r.views_skipped;
      continue;
    }
    r.views.push_back(v);
  }
  r.enough = static_cast<int>(r.views.size()) >= std::max(2, o.min_views);
  if (!r.views.empty()) {
    std::vector<double> offset, scale, tilt[3];
    for (const ViewGeometry& v : r.views) {
      offset.push_back(v.offset_m);
      scale.push_back(v.scale);
      for (int j = 0; j < 3; ++j) tilt[j].push_back(v.tilt_rad(j));
    }
    const MeanSe mo = Summarise(offset), ms = Summarise(scale);
    r.mean_offset_m = mo.mean;
    r.offset_se_m = mo.se;
    r.mean_scale = ms.mean;
    r.scale_se = ms.se;
    for (int j = 0; j < 3; ++j) {
      const MeanSe mt = Summarise(tilt[j]);
      r.mean_tilt_rad(j) = mt.mean;
      r.tilt_se_rad(j) = mt.se;
    }
  }
  if (r.enough) {
    for (int j = 0; j < 3; ++j)
      r.tilt_differs = r.tilt_differs || Beyond(r.mean_tilt_rad(j), r.tilt_se_rad(j), o.sigmas, kTinyRad);
    r.offset_differs = Beyond(r.mean_offset_m, r.offset_se_m, o.sigmas, kTinyM);
    r.scale_differs = Beyond(r.mean_scale - 1.0, r.scale_se, o.sigmas, kTinyScale);
  }
  Summary(o, &r);
  return r;
}

}  // namespace handeye::evaluation
