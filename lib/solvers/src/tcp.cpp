#include "handeye/solvers/tcp.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace handeye {

bool TcpOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (min_poses < 3) {
    os << "min_poses must be at least 3, got " << min_poses;
  } else if (!(min_rotation_spread_deg >= 0.0 && min_rotation_spread_deg < 180.0)) {
    os << "min_rotation_spread_deg must be in [0, 180), got " << min_rotation_spread_deg;
  } else if (!(rotation_tolerance > 0.0 && rotation_tolerance < 0.1)) {
    os << "rotation_tolerance must be in (0, 0.1), got " << rotation_tolerance;
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

TcpResult SolveTcp(const std::vector<Pose>& base_from_flange, const TcpOptions& options) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  TcpResult r;
  std::string why;
  if (!options.IsValid(&why)) {
    r.message = "invalid TCP options: " + why;
    return r;
  }
  const std::size_t n = base_from_flange.size();
  if (static_cast<int>(n) < options.min_poses) {
    r.message = "at least " + std::to_string(options.min_poses) + " flange poses are needed, got " +
                std::to_string(n);
    return r;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!IsFinite(base_from_flange[i])) {
      r.message = "pose " + std::to_string(i) + ": has a non-finite entry (NaN or inf)";
      return r;
    }
    if (!IsRotation(base_from_flange[i].linear(), options.rotation_tolerance, &why)) {
      r.message = "pose " + std::to_string(i) + ": " + why;
      return r;
    }
  }
  Eigen::Matrix3d r_mean = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t_mean = Eigen::Vector3d::Zero();
  for (const Pose& p : base_from_flange) {
    r_mean += p.linear();
    t_mean += p.translation();
  }
  r_mean /= static_cast<double>(n);
  t_mean /= static_cast<double>(n);
  Eigen::MatrixXd a(3 * n, 3);
  Eigen::VectorXd b(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    a.middleRows<3>(3 * i) = base_from_flange[i].linear() - r_mean;
    b.segment<3>(3 * i) = -(base_from_flange[i].translation() - t_mean);
  }
  const Eigen::Matrix3d m = a.transpose() * a / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const double lambda_min = std::max(0.0, eig.eigenvalues()(0));
  r.rotation_spread_deg = 2.0 * std::asin(std::min(1.0, std::sqrt(lambda_min))) * kDegPerRad;
  if (!(r.rotation_spread_deg >= options.min_rotation_spread_deg)) {
    std::ostringstream os;
    os << "degenerate TCP poses: the rotations do not span (rotation spread "
       << r.rotation_spread_deg << " deg < " << options.min_rotation_spread_deg
       << " deg about the least-excited direction [" << eig.eigenvectors().col(0).transpose()
       << "] of the flange): the tool offset along it is not observable; touch the point with the "
          "flange tilted about a second axis";
    r.status = SolveStatus::kDegenerate;
    r.message = os.str();
    return r;
  }
  r.p_in_flange = a.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
  std::vector<Eigen::Vector3d> tips;
  r.p_in_base.setZero();
  for (const Pose& p : base_from_flange) {
    tips.push_back(p * r.p_in_flange);
    r.p_in_base += tips.back();
  }
  r.p_in_base /= static_cast<double>(n);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r.residuals_m.push_back((tips[i] - r.p_in_base).norm());
    sum_sq += r.residuals_m.back() * r.residuals_m.back();
    for (std::size_t j = 0; j < i; ++j)
      r.spread_m = std::max(r.spread_m, (tips[i] - tips[j]).norm());
  }
  r.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  if (!r.p_in_flange.allFinite() || !r.p_in_base.allFinite()) {
    r.status = SolveStatus::kNumericalFailure;
    r.message = "TCP least squares returned a non-finite answer";
    return r;
  }
  r.status = SolveStatus::kConverged;
  std::ostringstream os;
  os << "TCP from " << n << " poses: RMS residual " << r.rms_m * 1e3 << " mm, spread "
     << r.spread_m * 1e3 << " mm";
  r.message = os.str();
  return r;
}

}  // namespace handeye
