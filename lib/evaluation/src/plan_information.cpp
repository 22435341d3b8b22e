#include "plan_information.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/reprojection.h"

namespace handeye::evaluation::plan {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Pose WorldFromHandOf(const Pose& base_from_flange, Setup setup) {
  return setup == Setup::kEyeInHand ? base_from_flange : base_from_flange.inverse();
}

// U with U U^T = f (f symmetric positive semi-definite): its eigenvectors scaled by the root of
// their eigenvalues, the null space dropped.
Eigen::MatrixXd Factor(const Eigen::MatrixXd& f) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(f);
  const double top = eig.eigenvalues().maxCoeff();
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < f.rows(); ++k)
    if (eig.eigenvalues()(k) > 1e-12 * top && eig.eigenvalues()(k) > 0) keep.push_back(k);
  Eigen::MatrixXd u(f.rows(), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t c = 0; c < keep.size(); ++c)
    u.col(static_cast<Eigen::Index>(c)) = eig.eigenvectors().col(keep[c]) * std::sqrt(eig.eigenvalues()(keep[c]));
  return u;
}

}  // namespace

Information::Information(const PlanModel& model) : model_(model) {
  if (model.kind == PlanModel::Kind::kReprojection) {
    if (model.points_in_target.size() < 3) throw std::invalid_argument("the reprojection model needs at least 3 target points");
    if (!(model.pixel_sigma_px > 0.0)) throw std::invalid_argument("the reprojection model needs a pixel sigma > 0");
  } else {
    if (model.points_in_world.empty()) throw std::invalid_argument("the fixed-point model needs the points");
    if (!(model.noise_scale > 0.0)) throw std::invalid_argument("the fixed-point model needs a noise scale > 0");
  }
}

StationInfo Information::Station(const Pose& base_from_flange, const std::vector<int>& point_ids) const {
  const Pose world_from_hand = WorldFromHandOf(base_from_flange, model_.setup);
  return Arrow() ? FixedPoints(world_from_hand, point_ids) : Reprojection(world_from_hand);
}

StationInfo Information::Reprojection(const Pose& wh) const {
  const PlanModel& m = model_;
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  Mat12 a = Mat12::Zero();
  Eigen::Matrix<double, 12, 6> b = Eigen::Matrix<double, 12, 6>::Zero();
  Matrix6d c = Matrix6d::Zero();
  const Eigen::Matrix3d& r = m.hand_from_cam.linear();
  const Eigen::Vector3d& t = m.hand_from_cam.translation();
  const Eigen::Matrix3d& rw = m.world_from_target.linear();
  const Eigen::Vector3d& tw = m.world_from_target.translation();
  const bool robot = m.robot_rotation_sigma_rad > 0.0 || m.robot_translation_sigma_m > 0.0;
  for (const Eigen::Vector3d& q : m.points_in_target) {
    const Eigen::Matrix<double, 2, 12> j = ReprojectionJacobian(m.camera, wh, m.hand_from_cam, m.world_from_target, q, nullptr);
    a.noalias() += j.transpose() * j;
    if (!robot) continue;
    // The pixel by the robot pose correction d = (a, b). Hand frame, Wh -> Wh (Exp(a), b): X is
    // replaced by (Exp(a), b) X = (R Exp(R^T a), t + a x t + b). World frame, Wh -> (Exp(a), b) Wh:
    // W is replaced by (Exp(a), b)^-1 W = (R_W Exp(-R_W^T a), t_W - a x t_W - b).
    Eigen::Matrix<double, 2, 6> jd;
    if (m.robot_noise_frame == RobotNoiseFrame::kHand) {
      jd.leftCols<3>() = j.block<2, 3>(0, 0) * r.transpose() - j.block<2, 3>(0, 3) * Skew(t);
      jd.rightCols<3>() = j.block<2, 3>(0, 3);
    } else {
      jd.leftCols<3>() = -j.block<2, 3>(0, 6) * rw.transpose() + j.block<2, 3>(0, 9) * Skew(tw);
      jd.rightCols<3>() = -j.block<2, 3>(0, 9);
    }
    b.noalias() += j.transpose() * jd;
    c.noalias() += jd.transpose() * jd;
  }
  const double s2 = m.pixel_sigma_px * m.pixel_sigma_px;
  Mat12 f = a / s2;
  if (robot) {
    // Only the parts of the correction with a non-zero sigma are unknowns.
    std::vector<int> active;
    for (int k = 0; k < 6; ++k)
      if ((k < 3 ? m.robot_rotation_sigma_rad : m.robot_translation_sigma_m) > 0.0) active.push_back(k);
    const int na = static_cast<int>(active.size());
    Eigen::MatrixXd bb(12, na), cc(na, na);
    for (int i = 0; i < na; ++i) {
      bb.col(i) = b.col(active[static_cast<std::size_t>(i)]) / s2;
      for (int k = 0; k < na; ++k) cc(i, k) = c(active[static_cast<std::size_t>(i)], active[static_cast<std::size_t>(k)]) / s2;
      const double sigma = active[static_cast<std::size_t>(i)] < 3 ? m.robot_rotation_sigma_rad : m.robot_translation_sigma_m;
      cc(i, i) += 1.0 / (sigma * sigma);
    }
    f -= bb * cc.llt().solve(bb.transpose());
  }
  StationInfo info;
  info.factor = Factor(0.5 * (f + f.transpose()));
  return info;
}

StationInfo Information::FixedPoints(const Pose& wh, const std::vector<int>& point_ids) const {
  const PlanModel& m = model_;
  std::vector<int> seen;
  if (point_ids.empty()) {
    for (int k = 0; k < Points(); ++k) seen.push_back(k);
  } else {
    std::map<int, int> index;
    for (std::size_t k = 0; k < m.points_in_world.size(); ++k) index[m.points_in_world[k].first] = static_cast<int>(k);
    for (int id : point_ids) {
      const auto it = index.find(id);
      if (it != index.end()) seen.push_back(it->second);
    }
  }
  const Eigen::Matrix3d& r = m.hand_from_cam.linear();
  const Pose cam_from_world = m.hand_from_cam.inverse() * wh.inverse();
  const Eigen::Matrix3d jp = r.transpose() * wh.linear().transpose();
  StationInfo info;
  for (int k : seen) {
    const Eigen::Vector3d q = cam_from_world * m.points_in_world[static_cast<std::size_t>(k)].second;
    // d p / d w = [q]x (R <- R Exp(w)), d p / d t = -R^T, d p / d P = R^T Wh_R^T (FixedPointCramerRao).
    Eigen::Matrix<double, 3, 6> jx;
    jx.leftCols<3>() = Skew(q);
    jx.rightCols<3>() = -r.transpose();
    const Eigen::Matrix3d w = (m.noise_scale * m.noise_scale * PointCovarianceInCam(q, m.point_noise)).inverse();
    info.xx += jx.transpose() * w * jx;
    info.points.push_back(k);
    info.xp.push_back(jx.transpose() * w * jp);
    info.pp.push_back(jp.transpose() * w * jp);
  }
  return info;
}

PlanSigma SigmaOfCovariance(const Matrix6d& covariance) {
  PlanSigma s;
  s.covariance = covariance;
  s.rotation_deg = std::sqrt(covariance.topLeftCorner<3, 3>().trace()) * kDegPerRad;
  s.translation_m = std::sqrt(covariance.bottomRightCorner<3, 3>().trace());
  s.observable = std::isfinite(s.rotation_deg) && std::isfinite(s.translation_m);
  return s;
}

PlanSigma SigmaOfXInformation(const Matrix6d& information) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (information + information.transpose()));
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(5))) return {};
  return SigmaOfCovariance(eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose());
}

namespace {

// The X block of the pseudo-inverse of a dense information matrix; unobservable when a direction
// without information has a component on X.
PlanSigma SigmaOfDense(const Eigen::MatrixXd& information) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (information + information.transpose()));
  if (eig.info() != Eigen::Success) return {};
  const double top = eig.eigenvalues().maxCoeff();
  if (!(top > 0)) return {};
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(information.rows());
  for (Eigen::Index k = 0; k < information.rows(); ++k) {
    if (eig.eigenvalues()(k) > 1e-12 * top) inverse(k) = 1.0 / eig.eigenvalues()(k);
    else if (eig.eigenvectors().col(k).head<6>().norm() > 1e-6) return {};
  }
  const Eigen::MatrixXd cov = eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
  return SigmaOfCovariance(cov.topLeftCorner<6, 6>());
}

// A point's term F_xp F_pp^-1 F_px of the Schur complement (zero while the point has no information).
Matrix6d PointTerm(const Matrix63& xp, const Eigen::Matrix3d& pp) {
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(pp);
  if (pp.isZero(0.0) || ldlt.info() != Eigen::Success) return Matrix6d::Zero();
  return xp * ldlt.solve(xp.transpose());
}

}  // namespace

Greedy::Greedy(const Information& information, const std::vector<StationInfo>& recorded, const GreedyWeights& weights)
    : arrow_(information.Arrow()), weights_(weights) {
  if (arrow_) {
    xp_.assign(static_cast<std::size_t>(information.Points()), Matrix63::Zero());
    pp_.assign(static_cast<std::size_t>(information.Points()), Eigen::Matrix3d::Zero());
    term_.assign(static_cast<std::size_t>(information.Points()), Matrix6d::Zero());
    for (const StationInfo& s : recorded) Add(s);
    ridge_ = 1e-12 * std::max(xx_.diagonal().maxCoeff(), 1.0);
    return;
  }
  information_ = Eigen::MatrixXd::Zero(12, 12);
  for (const StationInfo& s : recorded) information_ += s.factor * s.factor.transpose();
  // A small ridge keeps the covariance finite where the recording leaves a direction unobserved.
  Eigen::MatrixXd f = 0.5 * (information_ + information_.transpose());
  f.diagonal().array() += 1e-12 * std::max(f.diagonal().maxCoeff(), 1.0);
  covariance_ = f.llt().solve(Eigen::MatrixXd::Identity(12, 12));
}

double Greedy::Criterion(const Matrix6d& xx) const {
  if (weights_.criterion == PlanOptions::Criterion::kA)
    return weights_.rotation * xx.topLeftCorner<3, 3>().trace() + weights_.translation * xx.bottomRightCorner<3, 3>().trace();
  const Eigen::LLT<Matrix6d> llt(0.5 * (xx + xx.transpose()));
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

Matrix6d Greedy::Schur() const { return schur_; }

double Greedy::Score(const StationInfo& s) const {
  if (arrow_) {
    Matrix6d schur = schur_ + s.xx;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(s.points[i]);
      schur += term_[k] - PointTerm(xp_[k] + s.xp[i], pp_[k] + s.pp[i]);
    }
    schur.diagonal().array() += ridge_;
    const Eigen::LLT<Matrix6d> llt(0.5 * (schur + schur.transpose()));
    if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    if (weights_.criterion != PlanOptions::Criterion::kA) return -2.0 * llt.matrixLLT().diagonal().array().log().sum();
    return Criterion(llt.solve(Matrix6d::Identity()));
  }
  const Eigen::MatrixXd& u = s.factor;
  if (u.cols() == 0) return Criterion(covariance_.topLeftCorner<6, 6>());
  const Eigen::MatrixXd pu = covariance_ * u;
  Eigen::MatrixXd sm = u.transpose() * pu;
  sm.diagonal().array() += 1.0;
  const Eigen::MatrixXd g = pu.topRows(6);
  const Matrix6d xx = covariance_.topLeftCorner<6, 6>() - g * sm.llt().solve(g.transpose());
  return Criterion(xx);
}

void Greedy::Add(const StationInfo& s) {
  if (arrow_) {
    xx_ += s.xx;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(s.points[i]);
      xp_[k] += s.xp[i];
      pp_[k] += s.pp[i];
      term_[k] = PointTerm(xp_[k], pp_[k]);
    }
    schur_ = xx_;
    for (const Matrix6d& t : term_) schur_ -= t;
    return;
  }
  const Eigen::MatrixXd& u = s.factor;
  if (u.cols() == 0) return;
  information_ += u * u.transpose();
  const Eigen::MatrixXd pu = covariance_ * u;
  Eigen::MatrixXd sm = u.transpose() * pu;
  sm.diagonal().array() += 1.0;
  covariance_ -= pu * sm.llt().solve(pu.transpose());
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
}

int Greedy::BestOf(const std::vector<StationInfo>& candidates, const std::vector<bool>& taken) const {
  int best = -1;
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (taken[k]) continue;
    const double score = Score(candidates[k]);
    if (best < 0 || score < best_score) {
      best_score = score;
      best = static_cast<int>(k);
    }
  }
  return best;
}

PlanSigma Greedy::Sigma() const { return arrow_ ? SigmaOfXInformation(schur_) : SigmaOfDense(information_); }

}  // namespace handeye::evaluation::plan
