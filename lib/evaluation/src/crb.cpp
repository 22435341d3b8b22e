#include "handeye/evaluation/crb.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <map>

#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/reprojection.h"
#include "handeye/solvers/validate.h"

namespace handeye::evaluation {

FixedPointCrb FixedPointCramerRao(const std::vector<FixedPointSample>& samples,
                                  const Pose& hand_from_cam, const SolverOptions& options) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  FixedPointCrb crb;
  std::map<int, int> count;
  for (const FixedPointSample& s : samples)
    for (const PointObservation& p : s.points) ++count[p.point_id];
  std::map<int, int> slot;
  for (const auto& [id, n] : count)
    if (n >= 2) slot.emplace(id, static_cast<int>(slot.size()));
  const std::size_t k = slot.size();
  // Fisher blocks: X-X (6x6), X-P (6x3 per point), P-P (3x3 per point, block diagonal).
  Eigen::Matrix<double, 6, 6> fxx = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<Eigen::Matrix<double, 6, 3>> fxp(k, Eigen::Matrix<double, 6, 3>::Zero());
  std::vector<Eigen::Matrix3d> fpp(k, Eigen::Matrix3d::Zero());
  const Eigen::Matrix3d r = hand_from_cam.linear();
  for (const FixedPointSample& s : samples) {
    const Pose w = WorldFromHand(s, options.setup);
    for (const PointObservation& p : s.points) {
      const auto it = slot.find(p.point_id);
      if (it == slot.end()) continue;
      const Eigen::Matrix3d info = PointCovarianceInCam(p.p_in_cam, *options.fixed_point).inverse();
      // d p_pred / d w = [p]x (R <- R Exp(w)), d / d t = -R^T, d / d P = R^T R_i^T.
      const Eigen::Vector3d& q = p.p_in_cam;
      Eigen::Matrix<double, 3, 6> jx;
      jx.leftCols<3>() << 0, -q.z(), q.y(), q.z(), 0, -q.x(), -q.y(), q.x(), 0;
      jx.rightCols<3>() = -r.transpose();
      const Eigen::Matrix3d jp = r.transpose() * w.linear().transpose();
      fxx += jx.transpose() * info * jx;
      fxp[it->second] += jx.transpose() * info * jp;
      fpp[it->second] += jp.transpose() * info * jp;
    }
  }
  Eigen::Matrix<double, 6, 6> schur = fxx;
  for (std::size_t j = 0; j < k; ++j) schur -= fxp[j] * fpp[j].inverse() * fxp[j].transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(schur);
  if (k == 0 || !(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(5))) {
    crb.message =
        "the Fisher information of the hand-eye transform is singular (too few samples "
        "or too little rotation)";
    return crb;
  }
  crb.covariance = schur.inverse();
  crb.rotation_rms_deg = std::sqrt(crb.covariance.topLeftCorner<3, 3>().trace()) * kDegPerRad;
  crb.translation_rms_m = std::sqrt(crb.covariance.bottomRightCorner<3, 3>().trace());
  crb.ok = true;
  crb.message = "ok";
  return crb;
}

ReprojectionCrb ReprojectionCramerRao(const CornerDataset& data, const Pose& hand_from_cam,
                                      const Pose& world_from_target, double pixel_sigma_px,
                                      Setup setup) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  ReprojectionCrb crb;
  if (!(pixel_sigma_px > 0.0)) {
    crb.message = "pixel_sigma_px must be > 0";
    return crb;
  }
  const Eigen::Matrix<double, 12, 12> fisher =
      ReprojectionNormalMatrix(data, hand_from_cam, world_from_target, setup) /
      (pixel_sigma_px * pixel_sigma_px);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(fisher);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(11))) {
    crb.message =
        "the Fisher information of the camera and target mounts is singular (too few samples or "
        "too little rotation)";
    return crb;
  }
  const Eigen::Matrix<double, 12, 12> inverse =
      eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
      eig.eigenvectors().transpose();
  crb.covariance = inverse.topLeftCorner<6, 6>();
  crb.rotation_rms_deg = std::sqrt(crb.covariance.topLeftCorner<3, 3>().trace()) * kDegPerRad;
  crb.translation_rms_m = std::sqrt(crb.covariance.bottomRightCorner<3, 3>().trace());
  crb.ok = true;
  crb.message = "ok";
  return crb;
}

}  // namespace handeye::evaluation
