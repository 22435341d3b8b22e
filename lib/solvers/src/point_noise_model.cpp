#include "point_noise_model.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/statistics.h"

namespace handeye {

Eigen::Matrix3d PointCovarianceInCam(const Eigen::Vector3d& p_in_cam,
                                     const FixedPointOptions& options) {
  const double z = p_in_cam.z();
  const double sigma_z = options.depth_sigma_at_1m_m * z * z;
  const double sigma_l = options.pixel_sigma_px * z / options.focal_px;
  const Eigen::Vector3d d = p_in_cam / z;
  Eigen::Matrix3d sigma = sigma_z * sigma_z * d * d.transpose();
  sigma(0, 0) += sigma_l * sigma_l;
  sigma(1, 1) += sigma_l * sigma_l;
  sigma.diagonal().array() += options.sigma_floor_m * options.sigma_floor_m;
  return sigma;
}

namespace point_problem {
namespace {

// Sigma_j = sum_u theta_u S_uj with S_1 = z^4 d d^T (theta_1 = depth sigma at 1 m, squared),
// S_2 = (z / f)^2 (e_x e_x^T + e_y e_y^T) (theta_2 = pixel sigma squared) and S_3 = I (theta_3 =
// isotropic sigma squared): PointCovarianceInCam with the levels theta. The log-likelihood of the
// raw residuals r_j (camera frame) at the fit, l = -1/2 sum_j (log det Sigma_j + r_j^T Sigma_j^-1
// r_j), is maximised over theta >= bounds by Fisher scoring: theta <- F^-1 q, with
// q_u = 1/2 sum r^T Sigma^-1 S_u Sigma^-1 r and F_uv = 1/2 sum tr(Sigma^-1 S_u Sigma^-1 S_v) (the
// variance-component form of the scoring step), with a bounded active set and step halving.
struct NoiseFit {
  Eigen::Vector3d theta = Eigen::Vector3d::Zero();
  double log_likelihood = 0.0;
};

struct NoiseData {
  std::vector<Eigen::Vector3d> residual;
  std::vector<std::array<Eigen::Matrix3d, 3>> basis;
  // The part of each residual's covariance taken up by the fitted parameters, J_j H^-1 J_j^T (raw,
  // camera frame): E[r r^T] = Sigma - J H^-1 J^T at the weights of the fit. Without it the levels
  // come out low, most for the directions the fit leans on (REML's correction, to first order).
  std::vector<Eigen::Matrix3d> leverage;
};

NoiseData NoiseDataOf(const Problem& problem, const FitResult& fit, double focal_px) {
  NoiseData d;
  for (const Observation& o : problem.obs) {
    d.residual.push_back(Predict(o, fit.state) - o.p_in_cam);
    const double z = o.p_in_cam.z();
    const Eigen::Vector3d dir = o.p_in_cam / z;
    std::array<Eigen::Matrix3d, 3> b;
    b[0] = std::pow(z, 4) * dir * dir.transpose();
    b[1] = Eigen::Vector3d((z / focal_px) * (z / focal_px), (z / focal_px) * (z / focal_px), 0.0)
               .asDiagonal();
    b[2] = Eigen::Matrix3d::Identity();
    d.basis.push_back(b);
    // Whitened J H^-1 J^T from the block-arrow inverse: X block S^-1, cross -S^-1 B_k, point
    // block Hpp^-1 + B_k^T S^-1 B_k with B_k = Hxp_k Hpp_k^-1; back to raw by L = whiten^-1.
    Eigen::Matrix<double, 3, 6> j_x;
    Eigen::Matrix3d j_p;
    ObservationJacobian(o, fit.state, Predict(o, fit.state), &j_x, &j_p);
    const Eigen::Matrix<double, 6, 3> bk = fit.hxp[o.slot] * fit.hpp_inv[o.slot];
    const Eigen::Matrix<double, 3, 6> a = j_x - j_p * bk.transpose();
    const Eigen::Matrix3d h = a * fit.cov_xx * a.transpose() + j_p * fit.hpp_inv[o.slot] * j_p.transpose();
    const Eigen::Matrix3d l = o.whiten.inverse();
    d.leverage.push_back(l * h * l.transpose());
  }
  return d;
}

Eigen::Matrix3d NoiseCovariance(const std::array<Eigen::Matrix3d, 3>& b, const Eigen::Vector3d& t) {
  return t(0) * b[0] + t(1) * b[1] + t(2) * b[2];
}

double NoiseLogLikelihood(const NoiseData& d, const Eigen::Vector3d& theta) {
  double l = 0.0;
  for (std::size_t j = 0; j < d.residual.size(); ++j) {
    const Eigen::LLT<Eigen::Matrix3d> llt(NoiseCovariance(d.basis[j], theta));
    if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
    const Eigen::Matrix3d& lm = llt.matrixLLT();
    l -= 0.5 * (2.0 * std::log(lm(0, 0) * lm(1, 1) * lm(2, 2)) +
                d.residual[j].dot(llt.solve(d.residual[j])));
  }
  return l;
}

// The scoring step's terms at theta: F_uv = 1/2 sum tr(Sigma^-1 S_u Sigma^-1 S_v) and
// q_u = 1/2 sum r^T Sigma^-1 S_u Sigma^-1 r, plus, when `corrected`, the leverage correction.
void ScoringTerms(const NoiseData& d, const Eigen::Vector3d& theta, bool corrected,
                  Eigen::Matrix3d* f_out, Eigen::Vector3d* q_out) {
  Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < d.residual.size(); ++j) {
    const Eigen::Matrix3d inv = NoiseCovariance(d.basis[j], theta).inverse();
    const Eigen::Vector3d w = inv * d.residual[j];
    std::array<Eigen::Matrix3d, 3> a;
    for (int u = 0; u < 3; ++u) {
      a[u] = inv * d.basis[j][u];
      q(u) += 0.5 * w.dot(d.basis[j][u] * w);
      if (corrected) q(u) += 0.5 * (a[u] * inv * d.leverage[j]).trace();
    }
    for (int u = 0; u < 3; ++u)
      for (int v = u; v < 3; ++v) f(u, v) += 0.5 * (a[u] * a[v]).trace();
  }
  *f_out = f.selfadjointView<Eigen::Upper>();
  *q_out = q;
}

// theta = F^-1 q with the components below their bound held at it (active set).
Eigen::Vector3d BoundedScoringSolve(const Eigen::Matrix3d& f, const Eigen::Vector3d& q,
                                    const Eigen::Vector3d& lower, const Eigen::Vector3d& theta) {
  std::array<bool, 3> held = {false, false, false};
  Eigen::Vector3d next = theta;
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<int> free;
    for (int u = 0; u < 3; ++u)
      if (!held[u]) free.push_back(u);
    if (free.empty()) break;
    Eigen::MatrixXd ff(free.size(), free.size());
    Eigen::VectorXd rhs(free.size());
    for (std::size_t a = 0; a < free.size(); ++a) {
      rhs(a) = q(free[a]);
      for (int u = 0; u < 3; ++u)
        if (held[u]) rhs(a) -= f(free[a], u) * lower(u);
      for (std::size_t b = 0; b < free.size(); ++b) ff(a, b) = f(free[a], free[b]);
    }
    const Eigen::VectorXd dscale = ff.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::VectorXd y =
        (dscale.asDiagonal() * ff * dscale.asDiagonal()).ldlt().solve(dscale.asDiagonal() * rhs);
    const Eigen::VectorXd sol = dscale.asDiagonal() * y;
    bool changed = false;
    for (int u = 0; u < 3; ++u) next(u) = held[u] ? lower(u) : 0.0;
    for (std::size_t a = 0; a < free.size(); ++a) {
      next(free[a]) = sol(a);
      if (!(sol(a) >= lower(free[a]))) {
        held[free[a]] = true;
        changed = true;
      }
    }
    if (!changed) break;
    next = next.cwiseMax(lower);
  }
  return next.cwiseMax(lower);
}

// corrected = false: the maximum-likelihood levels (for the likelihood-ratio test); true: with the
// leverage correction in q (the levels reported and used; not a likelihood maximum, so no step
// halving on the likelihood).
NoiseFit FitNoiseLevels(const NoiseData& d, Eigen::Vector3d theta, const Eigen::Vector3d& lower,
                        bool corrected) {
  theta = theta.cwiseMax(lower);
  double l = NoiseLogLikelihood(d, theta);
  for (int it = 0; it < 200; ++it) {
    Eigen::Matrix3d f;
    Eigen::Vector3d q;
    ScoringTerms(d, theta, corrected, &f, &q);
    Eigen::Vector3d next = BoundedScoringSolve(f, q, lower, theta);
    // Step halving: the scoring step may overshoot far from the optimum.
    if (!next.allFinite()) break;
    double l_next = NoiseLogLikelihood(d, next);
    for (int h = 0; h < 30 && !corrected && !(l_next >= l); ++h) {
      next = 0.5 * (next + theta);
      l_next = NoiseLogLikelihood(d, next);
    }
    if (!corrected && !(l_next >= l)) break;
    const double change = (next - theta).cwiseAbs().maxCoeff() / std::max(next.maxCoeff(), 1e-300);
    theta = next;
    l = l_next;
    if (change < 1e-9) break;
  }
  return {theta, l};
}

}  // namespace

// The configured levels squared, and the lower bounds of the fit (the floor keeps Sigma invertible).
Eigen::Vector3d ConfiguredTheta(const FixedPointOptions& fp) {
  return {fp.depth_sigma_at_1m_m * fp.depth_sigma_at_1m_m, fp.pixel_sigma_px * fp.pixel_sigma_px,
          fp.sigma_floor_m * fp.sigma_floor_m};
}

// Fits the levels at the fit's residuals and tests the configured proportions against them.
NoiseLevelTest CheckNoiseModel(const Problem& problem, const FitResult& fit,
                                     const FixedPointOptions& fp, Eigen::Vector3d* theta_fitted) {
  NoiseLevelTest c;
  const int n = static_cast<int>(problem.obs.size());
  const int params = 6 + 3 * problem.num_slots();
  c.residuals = 3 * n;
  if (3 * n - params < 10) {
    c.message = "not tested: too few residuals (" + std::to_string(3 * n) + " for " +
                std::to_string(params) + " parameters)";
    return c;
  }
  const NoiseData d = NoiseDataOf(problem, fit, fp.focal_px);
  const Eigen::Vector3d theta0 = ConfiguredTheta(fp);
  // The configured proportions with their best common scale: s^2 = mean of r^T Sigma0^-1 r / 3.
  double m = 0.0, logdet0 = 0.0;
  for (std::size_t j = 0; j < d.residual.size(); ++j) {
    const Eigen::LLT<Eigen::Matrix3d> llt(NoiseCovariance(d.basis[j], theta0));
    const Eigen::Matrix3d& lm = llt.matrixLLT();
    logdet0 += 2.0 * std::log(lm(0, 0) * lm(1, 1) * lm(2, 2));
    m += d.residual[j].dot(llt.solve(d.residual[j]));
  }
  const double s2 = std::max(m / (3.0 * n), 1e-300);
  const double l0 = -0.5 * (logdet0 + 3.0 * n * std::log(s2) + 3.0 * n);
  const Eigen::Vector3d lower(0.0, 0.0, theta0(2));
  const NoiseFit full = FitNoiseLevels(d, s2 * theta0, lower, false);
  c.tested = true;
  c.configured_scale = std::sqrt(s2);
  c.lr_statistic = std::max(0.0, 2.0 * (full.log_likelihood - l0));
  c.threshold = ChiSquareQuantile(2, fp.noise_model_false_alarm);
  *theta_fitted = FitNoiseLevels(d, full.theta, lower, true).theta.cwiseMax(lower);
  c.depth_sigma_at_1m_m = std::sqrt((*theta_fitted)(0));
  c.pixel_sigma_px = std::sqrt((*theta_fitted)(1));
  c.isotropic_sigma_m = std::sqrt((*theta_fitted)(2));
  return c;
}

// The leverage-corrected levels alone at the fit's residuals, from `start` (the levels of the last
// fit, near the answer): what CheckNoiseModel fits, without the uncorrected maximum-likelihood fit
// and the likelihood ratio, which only the test needs.
Eigen::Vector3d RefitNoiseLevels(const Problem& problem, const FitResult& fit,
                                 const FixedPointOptions& fp, const Eigen::Vector3d& start) {
  const Eigen::Vector3d lower(0.0, 0.0, ConfiguredTheta(fp)(2));
  return FitNoiseLevels(NoiseDataOf(problem, fit, fp.focal_px), start, lower, true).theta.cwiseMax(lower);
}

std::string DescribeLevels(const Eigen::Vector3d& theta) {
  std::ostringstream os;
  os.precision(3);
  os << "depth " << 1e3 * std::sqrt(theta(0)) << " mm at 1 m, pixel " << std::sqrt(theta(1))
     << " px, isotropic " << 1e3 * std::sqrt(theta(2)) << " mm";
  return os.str();
}


}  // namespace point_problem
}  // namespace handeye
