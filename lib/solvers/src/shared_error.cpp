#include "shared_error.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "handeye/solvers/fixed_point.h"

namespace handeye::point_problem {
namespace {

// One sample's raw (camera-frame) mean residual and the covariance of m times it in units of the
// per-point noise: sum_k C_ik (C_ik = (L^T L)^-1, the point's covariance under the noise model in
// use; I unweighted), less, for a weighted fit (`exact_leverage`), A_i H^-1 A_i^T with A_i =
// sum_k L_ik J_ik the sample's summed raw Jacobian (H^-1 by the block-arrow inverse).
struct SampleMean {
  double points = 0.0;
  Eigen::Vector3d mean_residual = Eigen::Vector3d::Zero();
  Eigen::Matrix3d per_point_part = Eigen::Matrix3d::Zero();
};

SampleMean SampleMeanOf(const Problem& problem, const FitResult& fit, const std::vector<std::size_t>& list,
                        const std::vector<Eigen::Matrix<double, 6, 3>>& bk, bool exact_leverage) {
  SampleMean sm;
  Eigen::Matrix<double, 3, 6> t = Eigen::Matrix<double, 3, 6>::Zero();
  Eigen::Matrix3d point_part = Eigen::Matrix3d::Zero();
  for (std::size_t j : list) {
    const Observation& o = problem.obs[j];
    const Eigen::Vector3d pred = Predict(o, fit.state);
    sm.mean_residual += pred - o.p_in_cam;
    sm.per_point_part += (o.whiten.transpose() * o.whiten).inverse();
    if (!exact_leverage) continue;
    Eigen::Matrix<double, 3, 6> j_x;
    Eigen::Matrix3d j_p;
    ObservationJacobian(o, fit.state, pred, &j_x, &j_p);
    const Eigen::Matrix3d l = o.whiten.inverse();
    const Eigen::Matrix3d a_p = l * j_p;
    t += l * j_x - a_p * bk[o.slot].transpose();
    point_part += a_p * fit.hpp_inv[o.slot] * a_p.transpose();
  }
  sm.points = static_cast<double>(list.size());
  sm.mean_residual /= sm.points;
  if (exact_leverage) sm.per_point_part -= t * fit.cov_xx * t.transpose() + point_part;
  return sm;
}

}  // namespace

std::map<std::size_t, std::vector<std::size_t>> ObservationsBySample(const Problem& problem) {
  std::map<std::size_t, std::vector<std::size_t>> by_sample;
  for (std::size_t j = 0; j < problem.obs.size(); ++j) by_sample[problem.obs[j].sample].push_back(j);
  return by_sample;
}

// B_k = Hxp_k Hpp_k^-1 per point slot, for the block-arrow inverse of the fit's normal matrix.
std::vector<Eigen::Matrix<double, 6, 3>> LeverageBlocks(const FitResult& fit) {
  std::vector<Eigen::Matrix<double, 6, 3>> bk(fit.hxp.size());
  for (std::size_t k = 0; k < fit.hxp.size(); ++k) bk[k] = fit.hxp[k] * fit.hpp_inv[k];
  return bk;
}

SharedError SharedSampleError(const Problem& problem, const FitResult& fit) {
  SharedError s;
  const auto by_sample = ObservationsBySample(problem);
  const int n = static_cast<int>(problem.obs.size());
  const int g = static_cast<int>(by_sample.size());
  s.samples = g;
  s.df_w = 3 * (n - g - problem.num_slots());
  s.df_b = 3 * (g - 2);
  if (s.df_w <= 0 || s.df_b <= 0) {
    s.why = "too few points per sample to separate a shared error (" + std::to_string(s.df_w) +
            " within-sample dof)";
    return s;
  }
  // Within: whitened residuals about their sample's whitened mean. Between: the raw (camera-frame)
  // mean residual of each sample, whose per-point part has covariance sigma_w^2 sum_k C_ik / m_i^2,
  // C_ik = (L^T L)^-1 the noise model's covariance of the point (I unweighted: the formulas above).
  // Weighted (closed-loop): the fit balances whitened residuals, so the raw means keep more of the
  // per-point noise than the unweighted (G - 2) / G says; their exact expectation is
  // sigma_w^2 (sum_k C_ik - A_i H^-1 A_i^T) / m_i^2 with A_i = sum_k L_ik J_ik (raw Jacobian sum of
  // the sample; H^-1 by the block-arrow inverse).
  bool weighted = false;
  for (const Observation& o : problem.obs) weighted = weighted || !o.whiten.isIdentity(0.0);
  const std::vector<Eigen::Matrix<double, 6, 3>> bk = LeverageBlocks(fit);
  double w = 0.0, sum_m2 = 0.0;
  Eigen::Matrix3d b = Eigen::Matrix3d::Zero(), noise = Eigen::Matrix3d::Zero();
  for (const auto& [sample, list] : by_sample) {
    std::vector<Eigen::Vector3d> e;
    Eigen::Vector3d mean_e = Eigen::Vector3d::Zero();
    for (std::size_t j : list) {
      const Observation& o = problem.obs[j];
      e.push_back(o.whiten * (Predict(o, fit.state) - o.p_in_cam));
      mean_e += e.back();
    }
    const SampleMean sm = SampleMeanOf(problem, fit, list, bk, weighted);
    const double m = sm.points;
    mean_e /= m;
    for (const Eigen::Vector3d& v : e) w += (v - mean_e).squaredNorm();
    b += m * sm.mean_residual * sm.mean_residual.transpose();
    noise += (weighted ? 1.0 : (g - 2.0) / g) * sm.per_point_part / m;
    sum_m2 += m * m;
  }
  s.sigma_w2 = w / s.df_w;
  const double n0 = (n - sum_m2 / n) * (g - 2.0) / (g - 1.0);
  const Eigen::Matrix3d raw = (b - s.sigma_w2 * noise) / n0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (raw + raw.transpose()));
  s.sigma_b = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
              eig.eigenvectors().transpose();
  s.identifiable = std::isfinite(s.sigma_w2) && s.sigma_b.allFinite();
  if (!s.identifiable) s.why = "the residuals are not finite";
  return s;
}

// Whether the residuals' sample means hold an error shared by a sample's points beyond the
// per-point noise model of the fit (its whitening): Q = sum_i rbar_i^T V_i^-1 rbar_i with rbar_i
// the raw (camera-frame) mean residual of sample i and V_i = sigma_w^2 (sum_k C_ik - A_i H^-1
// A_i^T) / m_i^2 its covariance when the points' errors are independent (the exact expectation of
// SharedSampleError, sample by sample; sigma_w^2 from the within-sample whitened residuals, which a
// shared error leaves alone). E[Q] = 3 G without a shared error; the test takes chi-square with
// 3 G dof (the samples' means are correlated through X by O(1 / G), which the test neglects).
void TestSharedError(const Problem& problem, const FitResult& fit, double false_alarm,
                     SharedErrorTest* c) {
  const SharedError shared = SharedSampleError(problem, fit);
  if (!shared.identifiable || !(shared.sigma_w2 > 0.0)) return;
  const std::vector<Eigen::Matrix<double, 6, 3>> bk = LeverageBlocks(fit);
  double q = 0.0;
  int dof = 0;
  for (const auto& [sample, list] : ObservationsBySample(problem)) {
    const SampleMean sm = SampleMeanOf(problem, fit, list, bk, true);
    const Eigen::Matrix3d v = shared.sigma_w2 * sm.per_point_part / (sm.points * sm.points);
    const Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (v + v.transpose()));
    if (llt.info() != Eigen::Success) continue;  // a sample the fit explains entirely
    q += sm.mean_residual.dot(llt.solve(sm.mean_residual));
    dof += 3;
  }
  if (dof == 0) return;
  c->tested = true;
  c->statistic = q;
  c->dof = dof;
  c->threshold = ChiSquareQuantile(dof, false_alarm);
  c->detected = q > c->threshold;
}

}  // namespace handeye::point_problem
