#include "point_uncertainty.h"

#include <Eigen/Core>
#include <cmath>
#include <sstream>

#include "handeye/solvers/fixed_point_options.h"
#include "shared_error.h"

namespace handeye::point_problem {
namespace {

// The shared-error part of H^-1 J^T V J H^-1, V = sigma_w^2 I + per sample 1 1^T (x) Sigma_b.
// With A = [I, -B] the X rows of H^-1 times S (B_k = Hxp_k Hpp_k^-1) and C_i = A J_i^T (1 (x) I)
// = sum over the sample's points of (J_x^T - B_k J_p^T) L^-1 (6x3; L^-1 = I unweighted):
//   X:    S^-1 (sigma_w^2 S + Q) S^-1,   Q = sum_i C_i Sigma_b C_i^T;
//   P_k:  sigma_w^2 (Hpp_k^-1 + B_k^T S^-1 B_k) + sum_i D_ki Sigma_b D_ki^T,
//         D_ki = [k in i] Hpp_k^-1 J_p,ik^T L^-1 - B_k^T S^-1 C_i,
// expanded so that it costs O(observations): F_k Q F_k^T + sum_(i with k) (a Sigma_b a^T - a
// Sigma_b C_i^T F_k^T - F_k C_i Sigma_b a^T), F_k = B_k^T S^-1, a = Hpp_k^-1 J_p,ik^T L^-1.
struct SharedTerms {
  Eigen::Matrix<double, 6, 6> q = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<Eigen::Matrix3d> point;  // per slot; empty when not computed
};

SharedTerms ComputeSharedTerms(const Problem& problem, const FitResult& fit,
                               const Eigen::Matrix3d& sigma_b) {
  SharedTerms t;
  const auto by_sample = ObservationsBySample(problem);
  std::vector<Eigen::Matrix<double, 3, 6>> f(problem.num_slots());
  for (int k = 0; k < problem.num_slots(); ++k)
    f[k] = fit.hpp_inv[k] * fit.hxp[k].transpose() * fit.cov_xx;
  std::vector<Eigen::Matrix<double, 6, 3>> c_per_sample;
  Eigen::Matrix<double, 3, 6> j_x;
  Eigen::Matrix3d j_p;
  for (const auto& [sample, list] : by_sample) {
    Eigen::Matrix<double, 6, 3> c = Eigen::Matrix<double, 6, 3>::Zero();
    for (std::size_t j : list) {
      const Observation& o = problem.obs[j];
      ObservationJacobian(o, fit.state, Predict(o, fit.state), &j_x, &j_p);
      const Eigen::Matrix<double, 6, 3> b = fit.hxp[o.slot] * fit.hpp_inv[o.slot];
      c += (j_x.transpose() - b * j_p.transpose()) * o.whiten;
    }
    t.q += c * sigma_b * c.transpose();
    c_per_sample.push_back(c);
  }
  t.point.assign(problem.num_slots(), Eigen::Matrix3d::Zero());
  for (int k = 0; k < problem.num_slots(); ++k) t.point[k] = f[k] * t.q * f[k].transpose();
  std::size_t i = 0;
  for (const auto& [sample, list] : by_sample) {
    for (std::size_t j : list) {
      const Observation& o = problem.obs[j];
      ObservationJacobian(o, fit.state, Predict(o, fit.state), &j_x, &j_p);
      const Eigen::Matrix3d a = fit.hpp_inv[o.slot] * j_p.transpose() * o.whiten;
      const Eigen::Matrix3d cross = a * sigma_b * c_per_sample[i].transpose() * f[o.slot].transpose();
      t.point[o.slot] += a * sigma_b * a.transpose() - cross - cross.transpose();
    }
    ++i;
  }
  return t;
}

}  // namespace

// 1-sigma of X and of every P_B (docs/METHOD_YANG2025.md, "Uncertainty"): the covariance
// sigma^2 H^-1 at the optimum, H = J^T J of the problem's (whitened) residuals, with the noise level
// estimated from the residuals, sigma^2 = cost / (3 observations - 6 - 3 K). The point block of the
// inverse of the block-arrow H is Hpp^-1 + Hpp^-1 Hpx S^-1 Hxp Hpp^-1. `unit_scale` turns sigma into
// `unit` (1e3 and "mm" for the unweighted problem in metres; 1 for the ratio of the residuals to
// the noise model).
//
// With `shared_sample_error` (docs/METHOD_YANG2025.md section 9) the raw residual of point k of
// sample i is modelled as b_i + e_ik: b_i ~ (0, Sigma_b) shared by the sample's points (camera
// frame), e_ik ~ (0, sigma_w^2 C_ik) with C_ik the problem's noise model (I for the unweighted
// problem of yang2025 and method-b; closed-loop's weights otherwise), both estimated by
// SharedSampleError, and the covariance of the (weighted) least-squares estimate is the exact one
// under that model, H^-1 J^T L^-1 V L^-T J H^-1 (SharedTerms, J whitened).
void FillUncertainty(const Problem& problem, const FitResult& fit, const std::string& unit,
                     double unit_scale, HandEyeResult* result, bool shared_sample_error) {
  MountUncertainty& u = result->uncertainty;
  u = MountUncertainty{};
  result->fixed_point->point_uncertainty.clear();
  u.dof = 3 * static_cast<int>(problem.obs.size()) - 6 - 3 * problem.num_slots();
  if (u.dof <= 0) {
    u.message = "too few measurements for a noise estimate (" + std::to_string(u.dof) + " dof)";
    return;
  }
  if (!DeterminesX(fit.schur) || !fit.cov_xx.allFinite()) {
    u.message = "the information matrix is singular (the transform is not observable)";
    return;
  }
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  double sigma2 = fit.cost / u.dof;
  u.available = true;
  u.message = "sigma^2 (J^T J)^-1 at the optimum, sigma from the residuals";
  u.covariance = sigma2 * fit.cov_xx;
  SharedError shared;
  SharedTerms terms;
  if (shared_sample_error) {
    shared = SharedSampleError(problem, fit);
    if (shared.identifiable) {
      sigma2 = shared.sigma_w2;
      terms = ComputeSharedTerms(problem, fit, shared.sigma_b);
      u.covariance = sigma2 * fit.cov_xx + fit.cov_xx * terms.q * fit.cov_xx;
      std::ostringstream m;
      m << "errors shared within a sample: per-point sigma_w " << std::sqrt(sigma2) * unit_scale
        << " " << unit << " (" << shared.df_w << " dof) plus a per-sample offset of 1-sigma "
        << 1e3 * std::sqrt(shared.sigma_b.trace()) << " mm"
        << " (3D, method of moments over " << shared.samples
        << " samples); covariance H^-1 J^T V J H^-1 at the optimum";
      u.message = m.str();
    } else {
      u.message += " (independent points: " + shared.why + ")";
    }
  }
  u.rotation_sigma_deg = std::sqrt(u.covariance.topLeftCorner<3, 3>().trace()) * kDegPerRad;
  u.translation_sigma_m = std::sqrt(u.covariance.bottomRightCorner<3, 3>().trace());
  u.rotation_axis_sigma_deg = u.covariance.diagonal().head<3>().cwiseSqrt() * kDegPerRad;
  u.translation_axis_sigma_m = u.covariance.diagonal().tail<3>().cwiseSqrt();
  u.noise_sigma = std::sqrt(sigma2) * unit_scale;
  u.noise_unit = unit;
  for (const auto& [id, k] : problem.slots) {
    const Eigen::Matrix<double, 6, 3> b = fit.hxp[k] * fit.hpp_inv[k];
    PointUncertainty pu;
    pu.point_id = id;
    pu.p_in_world_m = fit.state.points[k];
    pu.covariance = sigma2 * (fit.hpp_inv[k] + b.transpose() * fit.cov_xx * b);
    if (!terms.point.empty()) pu.covariance += terms.point[k];
    pu.sigma_m = std::sqrt(pu.covariance.trace());
    pu.axis_sigma_m = pu.covariance.diagonal().cwiseSqrt();
    result->fixed_point->point_uncertainty.push_back(pu);
  }
}

}  // namespace handeye::point_problem
