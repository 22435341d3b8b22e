// The target pose a PnP on noisy pixels returns, to first order: the Gauss-Newton step of the
// pixel noise from the true pose (shared by the seed 000 and seed 002 scenarios).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"

namespace handeye::sim {

// cam_from_target perturbed by delta = (J^T J)^-1 J^T noise, the pose perturbed as
// p -> Exp(w) p + dt in the camera frame; `pixel_noise_px[k]` is the noise of the projection of
// `points_in_target[k]` (same length). Distortion is ignored in the Jacobian (first order).
Pose FirstOrderPnp(const CameraIntrinsics& camera, const std::vector<Eigen::Vector3d>& points_in_target,
                   const Pose& cam_from_target, const std::vector<Eigen::Vector2d>& pixel_noise_px);

}  // namespace handeye::sim
