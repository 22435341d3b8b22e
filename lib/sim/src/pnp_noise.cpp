#include "handeye/sim/pnp_noise.h"

#include <Eigen/Cholesky>

namespace handeye::sim {

Pose FirstOrderPnp(const CameraIntrinsics& camera, const std::vector<Eigen::Vector3d>& points_in_target,
                   const Pose& cam_from_target, const std::vector<Eigen::Vector2d>& pixel_noise_px) {
  Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> jtn = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t c = 0; c < points_in_target.size(); ++c) {
    const Eigen::Vector3d p = cam_from_target * points_in_target[c];
    Eigen::Matrix<double, 2, 3> j_proj;
    j_proj << camera.fx_px / p.z(), 0, -camera.fx_px * p.x() / (p.z() * p.z()), 0,
        camera.fy_px / p.z(), -camera.fy_px * p.y() / (p.z() * p.z());
    Eigen::Matrix<double, 3, 6> j_pose;
    j_pose.leftCols<3>() << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;  // -[p]x
    j_pose.rightCols<3>().setIdentity();
    const Eigen::Matrix<double, 2, 6> j = j_proj * j_pose;
    jtj += j.transpose() * j;
    jtn += j.transpose() * pixel_noise_px[c];
  }
  const Eigen::Matrix<double, 6, 1> delta = jtj.ldlt().solve(jtn);
  const Eigen::Matrix3d dr = ExpSO3(delta.head<3>());
  return MakePose(dr * cam_from_target.linear(), dr * cam_from_target.translation() + delta.tail<3>());
}

}  // namespace handeye::sim
