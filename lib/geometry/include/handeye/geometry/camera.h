// Pinhole camera with OpenCV's distortion model (k1, k2, p1, p2, k3). ViSP's
// perspectiveProjWithDistortion (kud) is k1 = kud with the other terms zero.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace handeye {

struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  std::array<double, 5> distortion = {0, 0, 0, 0, 0};  // k1, k2, p1, p2, k3 (OpenCV order)

  Eigen::Matrix3d K() const;
  bool HasDistortion() const;
  // Projects a point in the camera frame (metres, z > 0) to distorted pixel coordinates.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_in_cam) const;
  // Inverse of the projection up to depth: undistorted normalised coordinates (x/z, y/z) of
  // distorted pixels (iterated to 1e-14, cv::undistortPoints; exact without distortion).
  std::vector<Eigen::Vector2d> Undistort(const std::vector<Eigen::Vector2d>& pixels_px) const;
  // The same lens with the image resized by `factor` (0.5: 1280x720 -> 640x360): size and focal
  // lengths scaled, pixel centres kept ((c + 0.5) * factor - 0.5), distortion unchanged.
  CameraIntrinsics Scaled(double factor) const;
};

}  // namespace handeye
