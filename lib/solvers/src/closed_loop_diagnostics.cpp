#include "closed_loop_diagnostics.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "handeye/solvers/validate.h"

namespace handeye::point_problem {

// Predictive chi-square of sample i against the fit without it, from the fit alone (deletion
// diagnostics, docs/METHOD_YANG2025.md section 3). With e the sample's whitened residual at the fit,
// J its Jacobian over (omega, dt, P), g = J^T e, H_i = J^T J and H the information of the fit:
//   in the fit:     e^T (I - J H^-1 J^T)^-1 e = e^T e + g^T (H - H_i)^-1 g,
//   not in it:      e^T (I + J H^-1 J^T)^-1 e = e^T e - g^T (H + H_i)^-1 g     (Woodbury).
// The first is the predictive chi-square e_(i)^T (I + J H_(i)^-1 J^T)^-1 e_(i) of the sample against
// the fit without it (e_(i) = (I - J H^-1 J^T)^-1 e, the deletion residual): exact for a linear
// model, the Gauss-Newton step of a refit here. The second is the same test for a sample that is
// not in the fit. H +- H_i keeps the block-arrow form (a sample sees each point id once), so only
// the blocks of the sample's points change and the Schur complement is updated in O(m): the
// screening costs O(observations), not a refit per sample. dof = 3 per point used; false when the
// fit without the sample does not determine X (the sample cannot be tested).
bool DeletionChiSquare(const std::vector<FixedPointSample>& samples, std::size_t i, bool in_fit,
                       const Problem& fit_problem, const FitResult& fit,
                       const SolverOptions& options, double* stat, int* dof,
                       std::vector<double>* point_stats, const std::vector<bool>* skip) {
  *stat = 0.0;
  *dof = 0;
  if (point_stats) point_stats->assign(samples[i].points.size(), -1.0);
  std::size_t index = 0;
  const double sign = in_fit ? -1.0 : 1.0;
  double ee = 0.0;
  Eigen::Matrix<double, 6, 6> s = fit.schur;
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();  // g_x, then reduced
  double q_points = 0.0;
  Eigen::Matrix<double, 3, 6> j_x;
  Eigen::Matrix3d j_p;
  int used = 0;
  for (const PointObservation& p : samples[i].points) {
    const std::size_t point = index++;
    if (skip && (*skip)[point]) continue;
    const auto it = fit_problem.slots.find(p.point_id);
    if (it == fit_problem.slots.end()) continue;
    const Observation o = MakeObservation(samples[i], i, it->second, p.p_in_cam, options);
    const int k = o.slot;
    const Eigen::Vector3d pred = Predict(o, fit.state);
    const Eigen::Vector3d e = o.whiten * (pred - o.p_in_cam);
    ObservationJacobian(o, fit.state, pred, &j_x, &j_p);
    if (point_stats) (*point_stats)[point] = PointChiSquare(e, j_x, j_p, k, fit, in_fit);
    ee += e.squaredNorm();
    const Eigen::Matrix3d hpp = fit.hpp[k] + sign * (j_p.transpose() * j_p);
    const Eigen::Matrix<double, 6, 3> hxp = fit.hxp[k] + sign * (j_x.transpose() * j_p);
    const Eigen::LLT<Eigen::Matrix3d> llt(hpp);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::Matrix3d hpp_inv = llt.solve(Eigen::Matrix3d::Identity());
    const Eigen::Vector3d g_p = j_p.transpose() * e;
    // S' = S + sign H_i,xx + sum over the sample's points of (old - new) Hxp Hpp^-1 Hpx.
    s += sign * (j_x.transpose() * j_x) + fit.hxp[k] * fit.hpp_inv[k] * fit.hxp[k].transpose() -
         hxp * hpp_inv * hxp.transpose();
    v += j_x.transpose() * e - hxp * (hpp_inv * g_p);
    q_points += g_p.dot(hpp_inv * g_p);
    ++used;
  }
  if (used == 0) return false;
  // Without the sample, X must still be determined: S' positive definite and well conditioned
  // (the Cholesky factor's reciprocal condition estimate, cheaper than DeterminesX's eigenvalues,
  // which took a third of the screening's time).
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt_s(s);
  if (llt_s.info() != Eigen::Success || !(llt_s.rcond() > 1e-14)) return false;
  const double q = q_points + v.dot(llt_s.solve(v));
  *stat = ee - sign * q;
  *dof = 3 * used;
  return std::isfinite(*stat);
}

// The leverage of one observation, h = J H^-1 J^T with J = [J_x J_p] (its point's slot k) and the
// block-arrow inverse of H: the X block S^-1, the point block Hpp^-1 + B^T S^-1 B and the coupling
// -S^-1 B, B = Hxp Hpp^-1. So h = A S^-1 A^T + J_p Hpp^-1 J_p^T with A = J_x - J_p Hpp^-1 Hpx:
// O(1) per observation. In the fit, (I - h)^-1 e is its deletion residual, whose covariance is
// (I - h)^-1 (Woodbury, as for a sample): e^T (I - h)^-1 e is the predictive chi-square against
// the fit without it, and its leverage keeps a good observation from looking good because the fit
// used it. Out of the fit, the residual's predictive covariance is I + h.
double PointChiSquare(const Eigen::Vector3d& e, const Eigen::Matrix<double, 3, 6>& j_x,
                      const Eigen::Matrix3d& j_p, int slot, const FitResult& fit, bool in_fit) {
  const Eigen::Matrix3d jp_hinv = j_p * fit.hpp_inv[slot];
  const Eigen::Matrix<double, 3, 6> a = j_x - jp_hinv * fit.hxp[slot].transpose();
  Eigen::Matrix3d m = a * fit.cov_xx * a.transpose() + jp_hinv * j_p.transpose();
  m = in_fit ? Eigen::Matrix3d(Eigen::Matrix3d::Identity() - m)
             : Eigen::Matrix3d(Eigen::Matrix3d::Identity() + m);
  const Eigen::LLT<Eigen::Matrix3d> llt(m);
  if (llt.info() != Eigen::Success) return -1.0;
  const double t = e.dot(llt.solve(e));
  return std::isfinite(t) ? t : -1.0;
}

double OutOfFitPointChiSquare(const FixedPointSample& sample, std::size_t i,
                              const PointObservation& p, const Problem& fit_problem,
                              const FitResult& fit, const SolverOptions& options) {
  const auto it = fit_problem.slots.find(p.point_id);
  if (it == fit_problem.slots.end()) return -1.0;
  const Observation o = MakeObservation(sample, i, it->second, p.p_in_cam, options);
  const Eigen::Vector3d pred = Predict(o, fit.state);
  Eigen::Matrix<double, 3, 6> j_x;
  Eigen::Matrix3d j_p;
  ObservationJacobian(o, fit.state, pred, &j_x, &j_p);
  return PointChiSquare(o.whiten * (pred - o.p_in_cam), j_x, j_p, o.slot, fit, false);
}

// 5-fold prediction error of the weighted fit (no screening) on the samples `indices` (index j of
// it in fold j mod 5), from `start`: the distance of every held-out point, mapped to the world by
// the fold's X, to the mean of the training predictions of that point id (the metric of
// lib/evaluation/crossval.h, computed here for the choice of a weighting). Returns the mean
// distance (infinity when a fold does not determine X) and, per held-out sample (by index), the
// mean squared distance of its points, for a paired comparison.
double InnerPredictionError(const std::vector<FixedPointSample>& samples,
                            const std::vector<std::size_t>& indices, const Pose& start,
                            const SolverOptions& model, std::map<std::size_t, double>* per_sample) {
  constexpr std::size_t kFolds = 5;
  double sum = 0.0;
  std::size_t count = 0;
  per_sample->clear();
  for (std::size_t fold = 0; fold < kFolds; ++fold) {
    std::vector<std::size_t> train, held_out;
    for (std::size_t j = 0; j < indices.size(); ++j)
      (j % kFolds == fold ? held_out : train).push_back(indices[j]);
    if (held_out.empty()) continue;
    const Problem problem = BuildProblem(samples, train, model);
    const FitResult fit = Fit(problem, InitialState(problem, start), *model.fixed_point);
    if (fit.status == SolveStatus::kDegenerate) return std::numeric_limits<double>::infinity();
    const Pose x = HandFromCam(fit.state);
    const State mean = InitialState(problem, x);  // mean training prediction per point id
    for (std::size_t i : held_out) {
      double sq = 0.0;
      int points = 0;
      for (const PointObservation& p : samples[i].points) {
        const auto slot = problem.slots.find(p.point_id);
        if (slot == problem.slots.end()) continue;
        const Pose w = WorldFromHand(samples[i], model.setup);
        const double e = (w * (x * p.p_in_cam) - mean.points[slot->second]).norm();
        sum += e;
        sq += e * e;
        ++points;
        ++count;
      }
      if (points > 0) (*per_sample)[i] = sq / points;
    }
  }
  return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::infinity();
}

}  // namespace handeye::point_problem
