#include "handeye/geometry/camera.h"
#include "handeye/geometry/camera_jacobian.h"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace handeye {

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx_px, 0, cx_px, 0, fy_px, cy_px, 0, 0, 1;
  return k;
}

bool CameraIntrinsics::HasDistortion() const {
  for (double d : distortion)
    if (d != 0.0) return true;
  return false;
}

Eigen::Vector2d CameraIntrinsics::Project(const Eigen::Vector3d& p) const {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3],
               k3 = distortion[4];
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {fx_px * xd + cx_px, fy_px * yd + cy_px};
}

ProjectionJacobian ProjectWithJacobian(const CameraIntrinsics& c, const Eigen::Vector3d& p) {
  const double iz = 1.0 / p.z();
  const double x = p.x() * iz, y = p.y() * iz;
  const double r2 = x * x + y * y;
  const double k1 = c.distortion[0], k2 = c.distortion[1], p1 = c.distortion[2],
               p2 = c.distortion[3], k3 = c.distortion[4];
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double d_radial = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);  // d radial / d r2
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  Eigen::Matrix2d d_distorted;  // d(xd, yd) / d(x, y)
  d_distorted(0, 0) = radial + 2.0 * x * x * d_radial + 2.0 * p1 * y + 6.0 * p2 * x;
  d_distorted(0, 1) = 2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y;
  d_distorted(1, 0) = d_distorted(0, 1);
  d_distorted(1, 1) = radial + 2.0 * y * y * d_radial + 6.0 * p1 * y + 2.0 * p2 * x;
  Eigen::Matrix<double, 2, 3> d_normalised;  // d(x, y) / d p
  d_normalised << iz, 0, -x * iz, 0, iz, -y * iz;
  ProjectionJacobian out;
  out.px = {c.fx_px * xd + c.cx_px, c.fy_px * yd + c.cy_px};
  out.d_point = Eigen::DiagonalMatrix<double, 2>(c.fx_px, c.fy_px) * d_distorted * d_normalised;
  out.d_intrinsics << xd, 0, 1, 0, c.fx_px * x * r2, c.fx_px * x * r2 * r2,  //
      0, yd, 0, 1, c.fy_px * y * r2, c.fy_px * y * r2 * r2;
  return out;
}

CameraIntrinsics CameraIntrinsics::Scaled(double factor) const {
  CameraIntrinsics c = *this;
  c.width_px = static_cast<int>(std::lround(width_px * factor));
  c.height_px = static_cast<int>(std::lround(height_px * factor));
  c.fx_px *= factor;
  c.fy_px *= factor;
  c.cx_px = (cx_px + 0.5) * factor - 0.5;
  c.cy_px = (cy_px + 0.5) * factor - 0.5;
  return c;
}

std::vector<Eigen::Vector2d> CameraIntrinsics::Undistort(const std::vector<Eigen::Vector2d>& pixels) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(pixels.size());
  if (!HasDistortion()) {
    for (const Eigen::Vector2d& p : pixels) out.emplace_back((p.x() - cx_px) / fx_px, (p.y() - cy_px) / fy_px);
    return out;
  }
  const cv::Mat k = (cv::Mat_<double>(3, 3) << fx_px, 0, cx_px, 0, fy_px, cy_px, 0, 0, 1);
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = distortion[static_cast<std::size_t>(i)];
  std::vector<cv::Point2d> in, und;
  in.reserve(pixels.size());
  for (const Eigen::Vector2d& p : pixels) in.emplace_back(p.x(), p.y());
  cv::undistortPoints(in, und, k, d, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (const cv::Point2d& p : und) out.emplace_back(p.x, p.y);
  return out;
}

}  // namespace handeye
