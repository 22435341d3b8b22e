// The derivatives of CameraIntrinsics::Project (camera.h): by the camera-frame point and by the
// intrinsics (fx, fy, cx, cy, k1, k2), for the reprojection method's analytic Jacobians. Checked
// against numeric differences in tests/solvers/reprojection_test.cpp.
#pragma once

#include <Eigen/Core>

#include "handeye/geometry/camera.h"

namespace handeye {

struct ProjectionJacobian {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();                       // the pixel (Project)
  Eigen::Matrix<double, 2, 3> d_point = Eigen::Matrix<double, 2, 3>::Zero();  // d px / d p_in_cam
  // d px / d (fx, fy, cx, cy, k1, k2); p1, p2 and k3 are not refined.
  Eigen::Matrix<double, 2, 6> d_intrinsics = Eigen::Matrix<double, 2, 6>::Zero();
};

// Pixel of a camera-frame point (z > 0) with OpenCV's distortion model, and its derivatives.
ProjectionJacobian ProjectWithJacobian(const CameraIntrinsics& camera,
                                       const Eigen::Vector3d& p_in_cam);

}  // namespace handeye
