#include "handeye/detection/depth.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace handeye::detection {
namespace {

struct WindowPixel {
  double du, dv, z;
};

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

// Least squares 1/z = a + b du + c dv over `px` (rows with keep[i]); false when degenerate.
bool FitInversePlane(const std::vector<WindowPixel>& px, const std::vector<bool>& keep,
                     Eigen::Vector3d* abc) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!keep[i]) continue;
    const Eigen::Vector3d row(1.0, px[i].du, px[i].dv);
    ata += row * row.transpose();
    atb += row / px[i].z;
    ++n;
  }
  if (n < 3) return false;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  if (lu.rank() < 3) return false;
  *abc = lu.solve(atb);
  return abc->allFinite();
}

// Depth in metres of pixel (u, v), false for no data: 16-bit 0, float 0, NaN or infinity.
bool DepthValue(const cv::Mat& depth, int u, int v, double scale, double* z) {
  double raw = 0;
  switch (depth.type()) {
    case CV_16UC1:
      raw = depth.ptr<std::uint16_t>(v)[u];
      break;
    case CV_32FC1:
      raw = depth.ptr<float>(v)[u];
      break;
    case CV_32FC3:  // cv::imread's order for a TIFF of samples X, Y, Z: Z, Y, X
      raw = depth.ptr<cv::Vec3f>(v)[u][0];
      break;
    default:
      return false;
  }
  if (!std::isfinite(raw) || raw == 0) return false;
  *z = raw * scale;
  return true;
}

}  // namespace

bool IsDepthImageType(int type) { return type == CV_16UC1 || type == CV_32FC1 || type == CV_32FC3; }

DepthReading ReadDepthAt(const cv::Mat& depth, double scale, const Eigen::Vector2d& corner,
                         const DepthReadOptions& o) {
  DepthReading r;
  if (depth.empty() || !IsDepthImageType(depth.type())) {
    r.reason = "depth image is not 16-bit or 32-bit float single-channel, nor a 3-channel float XYZ image";
    return r;
  }
  if (!(scale > 0) || !std::isfinite(scale)) {
    r.reason = "depth scale must be positive";
    return r;
  }
  if (!corner.allFinite()) {
    r.reason = "corner is not finite";
    return r;
  }
  const int cu = static_cast<int>(std::lround(corner.x())), cv_ = static_cast<int>(std::lround(corner.y()));
  const int h = std::max(1, o.half_window_px);
  if (cu - h < 0 || cv_ - h < 0 || cu + h >= depth.cols || cv_ + h >= depth.rows) {
    r.reason = "depth window leaves the image";
    return r;
  }
  std::vector<WindowPixel> px;
  std::vector<double> zs;
  for (int v = cv_ - h; v <= cv_ + h; ++v) {
    for (int u = cu - h; u <= cu + h; ++u) {
      double z = 0;
      if (!DepthValue(depth, u, v, scale, &z)) continue;
      px.push_back({u - corner.x(), v - corner.y(), z});
      zs.push_back(z);
    }
  }
  r.valid_pixels = static_cast<int>(px.size());
  std::ostringstream where;
  where << " at pixel (" << cu << ", " << cv_ << ")";
  if (r.valid_pixels < o.min_valid_pixels) {
    r.reason = (r.valid_pixels == 0 ? "zero depth (no measurement)" : "hole in the depth") + where.str() +
               ": " + std::to_string(r.valid_pixels) + " of " + std::to_string((2 * h + 1) * (2 * h + 1)) +
               " pixels valid, need " + std::to_string(o.min_valid_pixels);
    return r;
  }
  const double median = Percentile(zs, 0.5);
  const double spread = Percentile(zs, 0.9) - Percentile(zs, 0.1);
  if (spread > o.max_spread_fraction * median) {
    std::ostringstream os;
    os << "depth discontinuity" << where.str() << ": depths " << Percentile(zs, 0.1) << " to "
       << Percentile(zs, 0.9) << " m in the window (board edge or occlusion)";
    r.reason = os.str();
    return r;
  }
  std::vector<bool> keep(px.size(), true);
  Eigen::Vector3d abc;
  if (!FitInversePlane(px, keep, &abc)) {
    r.reason = "depth plane fit failed" + where.str();
    return r;
  }
  std::vector<double> res(px.size());
  for (std::size_t i = 0; i < px.size(); ++i)
    res[i] = px[i].z - 1.0 / (abc(0) + abc(1) * px[i].du + abc(2) * px[i].dv);
  std::vector<double> abs_res(res.size());
  for (std::size_t i = 0; i < res.size(); ++i) abs_res[i] = std::abs(res[i]);
  const double sigma = 1.4826 * Percentile(abs_res, 0.5);
  // The quantisation step of 16-bit depth is the smallest meaningful residual scale; float depth
  // has none (1e-9 of the range keeps noise-free depth from dropping pixels by rounding).
  const double quantum = depth.type() == CV_16UC1 ? scale : 1e-9 * median;
  const double limit = o.outlier_sigmas * std::max(sigma, quantum);
  int inliers = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    keep[i] = std::abs(res[i]) <= limit;
    inliers += keep[i] ? 1 : 0;
  }
  if (inliers < o.min_valid_pixels || !FitInversePlane(px, keep, &abc)) {
    r.reason = "too few consistent depth pixels" + where.str();
    return r;
  }
  r.inliers = inliers;
  r.z_m = 1.0 / abc(0);  // at du = dv = 0: the subpixel corner
  if (!(r.z_m > 0) || !std::isfinite(r.z_m)) {
    r.reason = "non-positive fitted depth" + where.str();
    return r;
  }
  r.ok = true;
  r.reason.clear();
  return r;
}

AveragedDepth AverageDepthAt(const std::vector<cv::Mat>& frames, double scale,
                             const Eigen::Vector2d& corner, int min_frames, const DepthReadOptions& o) {
  AveragedDepth a;
  a.frames_total = static_cast<int>(frames.size());
  std::vector<double> z;
  for (const cv::Mat& f : frames) {
    a.frames.push_back(ReadDepthAt(f, scale, corner, o));
    if (a.frames.back().ok) z.push_back(a.frames.back().z_m);
  }
  a.frames_used = static_cast<int>(z.size());
  if (frames.empty()) {
    a.reason = "no depth frames";
    return a;
  }
  if (a.frames_used < std::max(1, min_frames)) {
    a.reason = a.frames.front().ok ? "too few depth frames with a reading" : a.frames.front().reason;
    a.reason += " (" + std::to_string(a.frames_used) + " of " + std::to_string(a.frames_total) +
                " frames usable, need " + std::to_string(std::max(1, min_frames)) + ")";
    return a;
  }
  double sum = 0;
  for (double v : z) sum += v;
  a.z_m = sum / static_cast<double>(z.size());
  double ss = 0;
  for (double v : z) ss += (v - a.z_m) * (v - a.z_m);
  a.frame_std_m = z.size() > 1 ? std::sqrt(ss / static_cast<double>(z.size() - 1)) : 0.0;
  a.ok = true;
  a.reason.clear();
  return a;
}

Eigen::Vector3d DeprojectPixel(const CameraIntrinsics& camera, const Eigen::Vector2d& pixel, double z) {
  const Eigen::Vector2d xy = camera.Undistort({pixel}).front();
  return {xy.x() * z, xy.y() * z, z};
}

}  // namespace handeye::detection
