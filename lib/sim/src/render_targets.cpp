// Rendering of the targets other than the chessboard (render.h RenderTargetRadiance): the printed
// pattern is ink (convex polygons: circles as fine regular polygons, squares, marker and tag
// cells) on a paper rectangle, both rasterised by exact area coverage; each pixel gets
// ink area x ink albedo + (paper area - ink area) x paper albedo + the rest x background albedo.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "handeye/sim/render.h"
#include "render_internal.h"
#include "target_print.h"

namespace handeye::sim {
namespace {

using namespace internal;

// x-range of the convex polygon `p` on the horizontal line y = c; false when the line misses it.
bool RowInterval(const Polygon& p, double c, double* lo, double* hi) {
  *lo = 1e300;
  *hi = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& a = p[i];
    const Eigen::Vector2d& b = p[(i + 1) % p.size()];
    if ((a.y() - c) * (b.y() - c) > 0) continue;
    double x;
    if (a.y() == b.y()) {
      *lo = std::min({*lo, a.x(), b.x()});
      *hi = std::max({*hi, a.x(), b.x()});
      continue;
    }
    x = a.x() + (b.x() - a.x()) * (c - a.y()) / (b.y() - a.y());
    *lo = std::min(*lo, x);
    *hi = std::max(*hi, x);
  }
  return *lo <= *hi;
}

// Adds the area of the convex polygon `poly` in every pixel to `coverage` (CV_64F), row by row:
// the pixels between the polygon's edges on both lines bounding the row get area 1, the others
// the area of the polygon clipped to them.
void RasteriseConvex(const Polygon& poly, cv::Mat* coverage) {
  double v0 = 1e300, v1 = -1e300;
  for (const Eigen::Vector2d& p : poly) {
    v0 = std::min(v0, p.y());
    v1 = std::max(v1, p.y());
  }
  const int iv0 = std::max(0, static_cast<int>(std::floor(v0 + 0.5)));
  const int iv1 = std::min(coverage->rows - 1, static_cast<int>(std::floor(v1 + 0.5)));
  Polygon band, tmp, cell, cell_tmp;
  for (int v = iv0; v <= iv1; ++v) {
    ClipHalfPlane(poly, 1, v - 0.5, -1.0, &tmp);
    ClipHalfPlane(tmp, 1, v + 0.5, 1.0, &band);
    if (band.size() < 3) continue;
    double u0 = 1e300, u1 = -1e300;
    for (const Eigen::Vector2d& p : band) {
      u0 = std::min(u0, p.x());
      u1 = std::max(u1, p.x());
    }
    const int iu0 = std::max(0, static_cast<int>(std::floor(u0 + 0.5)));
    const int iu1 = std::min(coverage->cols - 1, static_cast<int>(std::floor(u1 + 0.5)));
    double l0, r0, l1, r1;
    double full_lo = 1e300, full_hi = -1e300;
    if (RowInterval(poly, v - 0.5, &l0, &r0) && RowInterval(poly, v + 0.5, &l1, &r1)) {
      full_lo = std::max(l0, l1);
      full_hi = std::min(r0, r1);
    }
    double* row = coverage->ptr<double>(v);
    for (int u = iu0; u <= iu1; ++u) {
      if (u - 0.5 >= full_lo && u + 0.5 <= full_hi) {
        row[u] += 1.0;
        continue;
      }
      ClipHalfPlane(band, 0, u - 0.5, -1.0, &cell_tmp);
      ClipHalfPlane(cell_tmp, 0, u + 0.5, 1.0, &cell);
      if (cell.size() >= 3) row[u] += PolygonArea(cell);
    }
  }
}

// Rasterises the convex target-plane polygon `in_target` (z = 0), split into n x n pieces along
// its bounding parallelogram when it is a quadrilateral and the lens distorts, so curved edges
// stay within 1e-3 px of their chords. Pieces with a vertex behind the camera are skipped.
void RasteriseTargetPolygon(const CameraIntrinsics& camera, const Pose& cam_from_target, const Polygon& in_target,
                            int n, cv::Mat* coverage) {
  auto project = [&](const std::vector<Eigen::Vector2d>& pts, Polygon* out) {
    out->resize(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector3d p = cam_from_target * Eigen::Vector3d(pts[k].x(), pts[k].y(), 0.0);
      if (p.z() < 1e-6) return false;
      (*out)[k] = camera.Project(p);
    }
    return true;
  };
  Polygon image;
  if (in_target.size() != 4 || n <= 1) {
    if (project(in_target, &image)) RasteriseConvex(image, coverage);
    return;
  }
  // Bilinear split of the quadrilateral (for squares and cells: exact sub-squares).
  const Eigen::Vector2d &p00 = in_target[0], &p10 = in_target[1], &p11 = in_target[2], &p01 = in_target[3];
  auto at = [&](double a, double b) { return (1 - a) * (1 - b) * p00 + a * (1 - b) * p10 + a * b * p11 + (1 - a) * b * p01; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double a0 = static_cast<double>(i) / n, a1 = (i + 1.0) / n;
      const double b0 = static_cast<double>(j) / n, b1 = (j + 1.0) / n;
      if (project({at(a0, b0), at(a1, b0), at(a1, b1), at(a0, b1)}, &image)) RasteriseConvex(image, coverage);
    }
  }
}

}  // namespace

cv::Mat RenderTargetRadiance(const CameraIntrinsics& camera, const TargetSpec& target, const Pose& cam_from_target,
                             const ImageRenderOptions& o) {
  if (target.type == TargetType::kChessboard) return RenderBoardRadiance(camera, target.AsBoard(), cam_from_target, o);
  CheckCamera(camera);
  ValidateRenderOptions(o);
  std::string why;
  if (!target.IsValid(&why)) Fail("render: invalid target: " + why);
  CheckPose(cam_from_target);
  const TargetPrint print = PrintTarget(target, o.margin_squares);
  const double centre_depth = std::max((cam_from_target * target.Centre()).z(), 1e-3);
  const double px_per_m = std::max(camera.fx_px, camera.fy_px) / centre_depth;
  cv::Mat paper = cv::Mat::zeros(camera.height_px, camera.width_px, CV_64F);
  cv::Mat ink = cv::Mat::zeros(camera.height_px, camera.width_px, CV_64F);
  const int n_paper = o.subdivisions > 0 ? o.subdivisions : AutoSubdivisions(camera, px_per_m * print.cell_m);
  // The paper in cells of the pattern's pitch, each tessellated like a chessboard square.
  const Eigen::Vector2d size = print.paper_max - print.paper_min;
  const int cells_x = std::max(1, static_cast<int>(std::ceil(size.x() / print.cell_m)));
  const int cells_y = std::max(1, static_cast<int>(std::ceil(size.y() / print.cell_m)));
  for (int j = 0; j < cells_y; ++j) {
    for (int i = 0; i < cells_x; ++i) {
      const double x0 = print.paper_min.x() + size.x() * i / cells_x, x1 = print.paper_min.x() + size.x() * (i + 1) / cells_x;
      const double y0 = print.paper_min.y() + size.y() * j / cells_y, y1 = print.paper_min.y() + size.y() * (j + 1) / cells_y;
      RasteriseTargetPolygon(camera, cam_from_target, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, n_paper, &paper);
    }
  }
  // Circles: regular polygons fine enough that the chord of each side stays within 1e-3 px of the
  // arc (sagitta r (1 - cos(pi / N))), with the circle's area (radius scaled up accordingly).
  for (const TargetPrint::Circle& c : print.circles) {
    const double r_px = px_per_m * c.radius_m;
    const int sides = std::clamp(static_cast<int>(std::ceil(M_PI / std::acos(std::max(-1.0, 1.0 - 1e-3 / std::max(r_px, 1e-3))))), 32, 4096);
    const double r = c.radius_m * std::sqrt(2.0 * M_PI / (sides * std::sin(2.0 * M_PI / sides)));
    Polygon poly;
    for (int k = 0; k < sides; ++k) {
      const double a = 2.0 * M_PI * k / sides;
      poly.emplace_back(c.centre.x() + r * std::cos(a), c.centre.y() + r * std::sin(a));
    }
    RasteriseTargetPolygon(camera, cam_from_target, poly, 1, &ink);
  }
  for (const Polygon& q : print.quads) {
    const double side_px = px_per_m * (q[1] - q[0]).norm();
    const int n = o.subdivisions > 0 ? o.subdivisions : AutoSubdivisions(camera, side_px);
    RasteriseTargetPolygon(camera, cam_from_target, q, n, &ink);
  }
  const double paper_albedo = print.light_paper ? o.light_albedo : o.dark_albedo;
  const double ink_albedo = print.light_paper ? o.dark_albedo : o.light_albedo;
  cv::Mat albedo(camera.height_px, camera.width_px, CV_64F);
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) {
      const double a_paper = std::min(1.0, paper.at<double>(v, u));
      const double a_ink = std::min(a_paper, ink.at<double>(v, u));
      albedo.at<double>(v, u) = a_ink * ink_albedo + (a_paper - a_ink) * paper_albedo + (1.0 - a_paper) * o.background_albedo;
    }
  }
  return Shade(albedo, camera, o);
}

cv::Mat RenderTargetImage(const CameraIntrinsics& camera, const TargetSpec& target, const Pose& cam_from_target,
                          const ImageRenderOptions& o, std::mt19937_64& rng) {
  return QuantiseWithSensorNoise(RenderTargetRadiance(camera, target, cam_from_target, o), o.noise_sigma_dn, rng);
}

}  // namespace handeye::sim
