#include "handeye/sim/render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "handeye/sim/random.h"
#include "render_internal.h"

namespace handeye::sim {
namespace internal {

void Fail(const std::string& what) { throw std::runtime_error(what); }

bool FiniteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

void CheckCamera(const CameraIntrinsics& c) {
  if (c.width_px <= 0 || c.height_px <= 0 || c.width_px > 20000 || c.height_px > 20000)
    Fail("render: camera image size must be 1..20000 px, got " + std::to_string(c.width_px) + "x" +
         std::to_string(c.height_px));
  if (!(c.fx_px > 0) || !(c.fy_px > 0) || !std::isfinite(c.fx_px) || !std::isfinite(c.fy_px) ||
      !std::isfinite(c.cx_px) || !std::isfinite(c.cy_px))
    Fail("render: camera fx, fy must be positive and cx, cy finite");
  for (double d : c.distortion)
    if (!std::isfinite(d)) Fail("render: camera distortion has a non-finite coefficient");
}

// Sutherland-Hodgman clip of `poly` against the half-plane sign * (p[axis] - bound) <= 0.
void ClipHalfPlane(const Polygon& in, int axis, double bound, double sign, Polygon* out) {
  out->clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = in[i];
    const Eigen::Vector2d& b = in[(i + 1) % n];
    const double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
    if (da <= 0) out->push_back(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) out->push_back(a + (b - a) * (da / (da - db)));
  }
}

double PolygonArea(const Polygon& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& q = p[i];
    const Eigen::Vector2d& r = p[(i + 1) % p.size()];
    a += q.x() * r.y() - r.x() * q.y();
  }
  return 0.5 * std::abs(a);
}

// Adds the area-weighted albedo of polygon `quad` to every pixel it covers.
void Rasterise(const Polygon& quad, double albedo, cv::Mat* coverage, cv::Mat* value) {
  double u0 = quad[0].x(), u1 = u0, v0 = quad[0].y(), v1 = v0;
  for (const Eigen::Vector2d& p : quad) {
    u0 = std::min(u0, p.x());
    u1 = std::max(u1, p.x());
    v0 = std::min(v0, p.y());
    v1 = std::max(v1, p.y());
  }
  const int iu0 = std::max(0, static_cast<int>(std::floor(u0 + 0.5)));
  const int iu1 = std::min(coverage->cols - 1, static_cast<int>(std::floor(u1 + 0.5)));
  const int iv0 = std::max(0, static_cast<int>(std::floor(v0 + 0.5)));
  const int iv1 = std::min(coverage->rows - 1, static_cast<int>(std::floor(v1 + 0.5)));
  // A convex polygon (a projected square, or a small piece of a distorted one) covers a pixel
  // whole when the four pixel corners are inside every edge: area 1, no clipping needed (the
  // clipped area would be 1 to rounding). Signed area > 0: counter-clockwise in (u, v).
  double signed_area = 0;
  for (std::size_t i = 0; i < quad.size(); ++i) {
    const Eigen::Vector2d& q = quad[i];
    const Eigen::Vector2d& r = quad[(i + 1) % quad.size()];
    signed_area += q.x() * r.y() - r.x() * q.y();
  }
  const double orientation = signed_area > 0 ? 1.0 : -1.0;
  auto inside = [&](double u, double v) {
    for (std::size_t i = 0; i < quad.size(); ++i) {
      const Eigen::Vector2d& q = quad[i];
      const Eigen::Vector2d& r = quad[(i + 1) % quad.size()];
      if (orientation * ((r.x() - q.x()) * (v - q.y()) - (r.y() - q.y()) * (u - q.x())) < 0) return false;
    }
    return true;
  };
  Polygon a, b;
  for (int v = iv0; v <= iv1; ++v) {
    for (int u = iu0; u <= iu1; ++u) {
      if (inside(u - 0.5, v - 0.5) && inside(u + 0.5, v - 0.5) && inside(u - 0.5, v + 0.5) &&
          inside(u + 0.5, v + 0.5)) {
        coverage->at<double>(v, u) += 1.0;
        value->at<double>(v, u) += albedo;
        continue;
      }
      ClipHalfPlane(quad, 0, u - 0.5, -1.0, &a);
      ClipHalfPlane(a, 0, u + 0.5, 1.0, &b);
      ClipHalfPlane(b, 1, v - 0.5, -1.0, &a);
      ClipHalfPlane(a, 1, v + 0.5, 1.0, &b);
      if (b.size() < 3) continue;
      const double area = PolygonArea(b);
      coverage->at<double>(v, u) += area;
      value->at<double>(v, u) += area * albedo;
    }
  }
}

// Tessellation that keeps curved (distorted) square edges within ~1e-3 px of their chords: the
// sagitta of an arc of length L and curvature k is k L^2 / 8; the curvature of a distorted line
// is bounded here by |distortion| * 10 / f (a generous bound for |k| up to about 0.5).
int AutoSubdivisions(const CameraIntrinsics& camera, double square_px) {
  if (!camera.HasDistortion()) return 1;
  double sum = 0;
  for (double d : camera.distortion) sum += std::abs(d);
  const double curvature = 10.0 * sum / std::min(camera.fx_px, camera.fy_px);
  const double max_len = std::sqrt(8.0 * 1e-3 / std::max(curvature, 1e-12));
  return std::clamp(static_cast<int>(std::ceil(square_px / max_len)), 1, 64);
}

cv::Mat Shade(const cv::Mat& albedo, const CameraIntrinsics& camera, const ImageRenderOptions& o) {
  const int channels = o.colour ? 3 : 1;
  cv::Mat radiance(camera.height_px, camera.width_px, CV_MAKETYPE(CV_64F, channels));
  const double cu = 0.5 * (camera.width_px - 1), cv_ = 0.5 * (camera.height_px - 1);
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) {
      const double a = albedo.at<double>(v, u);
      const double shade = o.lighting.gain *
                           (1.0 + o.lighting.gradient_per_px.x() * (u - cu) +
                            o.lighting.gradient_per_px.y() * (v - cv_));
      double* px = radiance.ptr<double>(v) + static_cast<std::ptrdiff_t>(u) * channels;
      for (int c = 0; c < channels; ++c) {
        const double tint = o.colour ? o.lighting.channel_gain[static_cast<std::size_t>(c)] : 1.0;
        px[c] = 255.0 * a * std::max(0.0, shade) * tint + o.lighting.offset_dn;
      }
    }
  }
  if (o.blur_sigma_px > 0) cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), o.blur_sigma_px);
  return radiance;
}

void CheckPose(const Pose& cam_from_target) {
  std::string why;
  if (!IsFinite(cam_from_target) || !IsRotation(cam_from_target.linear(), 1e-9, &why))
    Fail("render: cam_from_target is not a finite rigid transform: " + why);
}

}  // namespace internal
namespace {

using namespace internal;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDepthReferenceM = 0.5;

// z of the plane of the board (target z = 0) along the ray through normalised (x, y); 0 if none.
double PlaneDepth(const Pose& cam_from_target, double x, double y) {
  const Eigen::Vector3d n = cam_from_target.linear().col(2);
  const Eigen::Vector3d ray(x, y, 1.0);
  const double denom = n.dot(ray);
  if (std::abs(denom) < 1e-12) return 0.0;
  const double z = n.dot(cam_from_target.translation()) / denom;
  return z > 0 ? z : 0.0;
}

}  // namespace

Lighting DrawLighting(const LightingRange& r, std::mt19937_64& rng) {
  Lighting l;
  l.gain = UniformReal(rng, 1.0 - r.gain_spread, 1.0 + r.gain_spread);
  l.offset_dn = UniformReal(rng, -r.offset_spread_dn, r.offset_spread_dn);
  const double angle = UniformReal(rng, -kPi, kPi);
  const double magnitude = UniformReal(rng, 0.0, r.max_gradient_per_px);
  l.gradient_per_px = magnitude * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  for (double& g : l.channel_gain) g = UniformReal(rng, 1.0 - r.tint_spread, 1.0 + r.tint_spread);
  return l;
}

void ValidateRenderOptions(const ImageRenderOptions& o) {
  for (double a : {o.dark_albedo, o.light_albedo, o.background_albedo})
    if (!(a >= 0.0 && a <= 1.0)) Fail("render: albedos must be in [0, 1]");
  if (!(o.light_albedo > o.dark_albedo)) Fail("render: light_albedo must exceed dark_albedo");
  if (o.margin_squares < 0 || o.margin_squares > 10) Fail("render: margin_squares must be 0..10");
  if (!(o.lighting.gain > 0) || !std::isfinite(o.lighting.gain)) Fail("render: lighting gain must be positive");
  if (!std::isfinite(o.lighting.offset_dn) || !o.lighting.gradient_per_px.allFinite())
    Fail("render: lighting offset and gradient must be finite");
  for (double g : o.lighting.channel_gain)
    if (!(g > 0) || !std::isfinite(g)) Fail("render: lighting channel gains must be positive");
  if (!FiniteNonNegative(o.blur_sigma_px) || o.blur_sigma_px > 50) Fail("render: blur_sigma_px must be in [0, 50]");
  if (!FiniteNonNegative(o.noise_sigma_dn)) Fail("render: noise_sigma_dn must be >= 0");
  if (o.subdivisions < 0 || o.subdivisions > 64) Fail("render: subdivisions must be 0..64");
}

void ValidateDepthOptions(const DepthRenderOptions& o) {
  if (!(o.scale_m_per_unit > 0) || !std::isfinite(o.scale_m_per_unit))
    Fail("render: depth scale_m_per_unit must be positive");
  if (!FiniteNonNegative(o.noise_fraction_at_half_m)) Fail("render: depth noise fraction must be >= 0");
  if (!FiniteNonNegative(o.noise_correlation_px) || o.noise_correlation_px > 50)
    Fail("render: depth noise_correlation_px must be in [0, 50]");
  if (!(o.hole_fraction >= 0 && o.hole_fraction < 1)) Fail("render: depth hole_fraction must be in [0, 1)");
  if (!(o.min_range_m >= 0) || !(o.max_range_m > o.min_range_m) || !std::isfinite(o.max_range_m))
    Fail("render: depth range must satisfy 0 <= min_range_m < max_range_m");
  if (o.format == DepthRenderOptions::Format::kUint16 && o.max_range_m / o.scale_m_per_unit > 65535.0)
    Fail("render: max_range_m does not fit 16 bit at this depth scale");
  if (!(o.float_unit_m > 0) || !std::isfinite(o.float_unit_m)) Fail("render: depth float_unit_m must be positive");
}

double DepthSigmaM(const DepthRenderOptions& o, double z_m) {
  return o.noise_fraction_at_half_m * z_m * (z_m / kDepthReferenceM);
}

cv::Mat RenderBoardImage(const CameraIntrinsics& camera, const BoardSpec& board,
                         const Pose& cam_from_target, const ImageRenderOptions& o,
                         std::mt19937_64& rng) {
  return QuantiseWithSensorNoise(RenderBoardRadiance(camera, board, cam_from_target, o), o.noise_sigma_dn, rng);
}

cv::Mat RenderBoardRadiance(const CameraIntrinsics& camera, const BoardSpec& board,
                            const Pose& cam_from_target, const ImageRenderOptions& o) {
  CheckCamera(camera);
  ValidateRenderOptions(o);
  std::string why;
  if (!board.IsValid(&why)) Fail("render: invalid board: " + why);
  if (!IsFinite(cam_from_target) || !IsRotation(cam_from_target.linear(), 1e-9, &why))
    Fail("render: cam_from_target is not a finite rigid transform: " + why);

  const double s = board.square_m;
  const int m = o.margin_squares;
  // Squares i = 0..cols (x in [(i-1)s, i s]), j = 0..rows; dark when i + j is even, so the square
  // between corners 0, 1, cols, cols + 1 (i = j = 1) is dark (chessboard.h's convention). The
  // margin squares (i < 0 or i > cols, same for j) are white paper.
  const double centre_depth = (cam_from_target * board.Centre()).z();
  const double square_px = std::max(camera.fx_px, camera.fy_px) * s / std::max(centre_depth, 1e-3);
  const int n = o.subdivisions > 0 ? o.subdivisions : AutoSubdivisions(camera, square_px);
  cv::Mat coverage = cv::Mat::zeros(camera.height_px, camera.width_px, CV_64F);
  cv::Mat value = cv::Mat::zeros(camera.height_px, camera.width_px, CV_64F);
  Polygon quad(4);
  for (int j = -m; j <= board.rows + m; ++j) {
    for (int i = -m; i <= board.cols + m; ++i) {
      const bool inner = i >= 0 && i <= board.cols && j >= 0 && j <= board.rows;
      const double albedo = inner && (i + j) % 2 == 0 ? o.dark_albedo : o.light_albedo;
      for (int b = 0; b < n; ++b) {
        for (int a = 0; a < n; ++a) {
          bool in_front = true;
          const double x0 = (i - 1 + static_cast<double>(a) / n) * s, x1 = (i - 1 + (a + 1.0) / n) * s;
          const double y0 = (j - 1 + static_cast<double>(b) / n) * s, y1 = (j - 1 + (b + 1.0) / n) * s;
          const Eigen::Vector3d corners[4] = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
          for (int k = 0; k < 4; ++k) {
            const Eigen::Vector3d p = cam_from_target * corners[k];
            if (p.z() < 1e-6) {
              in_front = false;
              break;
            }
            quad[static_cast<std::size_t>(k)] = camera.Project(p);
          }
          if (in_front) Rasterise(quad, albedo, &coverage, &value);
        }
      }
    }
  }

  cv::Mat albedo(camera.height_px, camera.width_px, CV_64F);
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) {
      const double cov = std::min(1.0, coverage.at<double>(v, u));
      albedo.at<double>(v, u) = value.at<double>(v, u) + (1.0 - cov) * o.background_albedo;
    }
  }
  return Shade(albedo, camera, o);
}

cv::Mat QuantiseWithSensorNoise(const cv::Mat& radiance, double noise_sigma_dn, std::mt19937_64& rng) {
  if (radiance.depth() != CV_64F || (radiance.channels() != 1 && radiance.channels() != 3))
    Fail("render: radiance must be CV_64FC1 or CV_64FC3 (RenderBoardRadiance)");
  if (!FiniteNonNegative(noise_sigma_dn)) Fail("render: noise_sigma_dn must be >= 0");
  cv::Mat noisy = radiance.clone();
  if (noise_sigma_dn > 0) {
    for (int v = 0; v < noisy.rows; ++v) {
      double* row = noisy.ptr<double>(v);
      for (int k = 0; k < noisy.cols * noisy.channels(); ++k) row[k] += noise_sigma_dn * StandardNormal(rng);
    }
  }
  cv::Mat out;
  noisy.convertTo(out, CV_MAKETYPE(CV_8U, noisy.channels()));  // rounds and saturates
  return out;
}

double TrueDepthM(const CameraIntrinsics& camera, const Pose& cam_from_target, double u_px,
                  double v_px) {
  const Eigen::Vector2d xy = camera.Undistort({Eigen::Vector2d(u_px, v_px)}).front();
  return PlaneDepth(cam_from_target, xy.x(), xy.y());
}

cv::Mat RenderDepthImage(const CameraIntrinsics& camera, const Pose& cam_from_target,
                         const DepthRenderOptions& o, std::mt19937_64& rng) {
  ValidateDepthOptions(o);
  return RenderDepthFrame(RenderTrueDepth(camera, cam_from_target), o, rng);
}

cv::Mat RenderTrueDepth(const CameraIntrinsics& camera, const Pose& cam_from_target) {
  CheckCamera(camera);
  std::string why;
  if (!IsFinite(cam_from_target) || !IsRotation(cam_from_target.linear(), 1e-9, &why))
    Fail("render: cam_from_target is not a finite rigid transform: " + why);
  const int w = camera.width_px, h = camera.height_px;
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) pixels.emplace_back(u, v);
  const std::vector<Eigen::Vector2d> xy = camera.Undistort(pixels);
  cv::Mat z(h, w, CV_64F);
  for (int v = 0; v < h; ++v) {
    double* row = z.ptr<double>(v);
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d& p = xy[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u)];
      row[u] = PlaneDepth(cam_from_target, p.x(), p.y());
    }
  }
  return z;
}

cv::Mat RenderDepthFrame(const cv::Mat& true_depth_m, const DepthRenderOptions& o, std::mt19937_64& rng) {
  ValidateDepthOptions(o);
  if (true_depth_m.type() != CV_64FC1 || true_depth_m.empty())
    Fail("render: true depth must be a non-empty CV_64FC1 image (RenderTrueDepth)");
  const int w = true_depth_m.cols, h = true_depth_m.rows;

  // Unit-variance noise field: iid normals, smoothed by a Gaussian of sigma c and rescaled by the
  // kernel's norm (the smoothed field's variance is sum(k^2) for unit-sum kernel k).
  cv::Mat field(h, w, CV_64F);
  for (int v = 0; v < h; ++v) {
    double* row = field.ptr<double>(v);
    for (int u = 0; u < w; ++u) row[u] = StandardNormal(rng);
  }
  if (o.noise_correlation_px > 0) {
    const int radius = static_cast<int>(std::ceil(4.0 * o.noise_correlation_px));
    const cv::Mat k1 = cv::getGaussianKernel(2 * radius + 1, o.noise_correlation_px, CV_64F);
    cv::sepFilter2D(field, field, CV_64F, k1, k1, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    const double sum_sq_1d = k1.dot(k1);  // separable: sum of squares of the 2D kernel = (sum k1^2)^2
    field /= sum_sq_1d;                   // std of the smoothed field is sum_sq_1d
  }
  const bool as_float = o.format == DepthRenderOptions::Format::kFloat32;
  cv::Mat depth(h, w, as_float ? CV_32F : CV_16U);
  for (int v = 0; v < h; ++v) {
    const double* nrow = field.ptr<double>(v);
    const double* zrow = true_depth_m.ptr<double>(v);
    for (int u = 0; u < w; ++u) {
      const double z_true = zrow[u];
      const bool hole = Uniform01(rng) < o.hole_fraction;
      const double z = z_true + DepthSigmaM(o, z_true) * nrow[u];
      const bool none = hole || z_true <= 0 || z < o.min_range_m || z > o.max_range_m;
      if (as_float)
        depth.ptr<float>(v)[u] = none ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(z / o.float_unit_m);
      else
        depth.ptr<std::uint16_t>(v)[u] =
            none ? 0 : static_cast<std::uint16_t>(std::clamp(std::lround(z / o.scale_m_per_unit), 1L, 65535L));
    }
  }
  return depth;
}

cv::Mat DepthToXyz(const CameraIntrinsics& camera, const cv::Mat& depth) {
  CheckCamera(camera);
  if (depth.type() != CV_32FC1 || depth.cols != camera.width_px || depth.rows != camera.height_px)
    Fail("render: DepthToXyz needs a CV_32FC1 depth map of the camera's size");
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(depth.total());
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) pixels.emplace_back(u, v);
  const std::vector<Eigen::Vector2d> xy = camera.Undistort(pixels);
  cv::Mat xyz(depth.size(), CV_32FC3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.ptr<float>(v)[u];
      const Eigen::Vector2d& p = xy[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.cols) + static_cast<std::size_t>(u)];
      xyz.ptr<cv::Vec3f>(v)[u] = std::isfinite(z) && z != 0
                                     ? cv::Vec3f(z, static_cast<float>(p.y() * z), static_cast<float>(p.x() * z))
                                     : cv::Vec3f(nan, nan, nan);
    }
  }
  return xyz;
}

}  // namespace handeye::sim
