#include "handeye/solvers/fixed_point.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

std::vector<std::size_t> AllIndices(std::size_t n) {
  std::vector<std::size_t> indices(n);
  for (std::size_t i = 0; i < n; ++i) indices[i] = i;
  return indices;
}

// Point ids observed by at least two of the samples `indices`, each mapped to a parameter slot.
std::map<int, int> SharedPointSlots(const std::vector<FixedPointSample>& samples,
                                    const std::vector<std::size_t>& indices) {
  std::map<int, int> count;
  for (std::size_t i : indices)
    for (const PointObservation& p : samples[i].points) ++count[p.point_id];
  std::map<int, int> slots;
  for (const auto& [id, n] : count)
    if (n >= 2) slots.emplace(id, static_cast<int>(slots.size()));
  return slots;
}

// Solves the least-squares system a x = b by SVD (seed 000 eq. 11-15: x = V Sigma^-1 U^T b), with
// the rank reported through the inverse condition number.
Eigen::VectorXd SvdSolve(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                         double* inverse_condition) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  *inverse_condition = s(0) > 0.0 ? s(s.size() - 1) / s(0) : 0.0;
  Eigen::VectorXd y = svd.matrixU().transpose() * b;  // eq. (14): Y_i = u_i^T b / sigma_i
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) = s(i) > 0.0 ? y(i) / s(i) : 0.0;
  return svd.matrixV() * y;  // eq. (15)
}

// Below this inverse condition number a linear design matrix is treated as rank deficient.
constexpr double kMinInverseCondition = 1e-10;

LinearFixedPointEstimate FromUnknowns(const Eigen::VectorXd& x, double inverse_condition,
                                      std::size_t rows, std::size_t unknowns) {
  LinearFixedPointEstimate e;
  e.inverse_condition = inverse_condition;
  if (rows < unknowns || !(inverse_condition > kMinInverseCondition) || !x.allFinite()) {
    std::ostringstream os;
    os << "the linear fixed-point system is rank deficient (" << rows << " equations, " << unknowns
       << " unknowns, inverse condition " << inverse_condition
       << "): too few samples (one point needs at least 5) or too little rotation";
    e.status = SolveStatus::kDegenerate;
    e.message = os.str();
    return e;
  }
  e.rotation_raw.col(0) = x.segment<3>(0);
  e.rotation_raw.col(1) = x.segment<3>(3);
  e.rotation_raw.col(2) = x.segment<3>(6);
  e.translation_m = x.segment<3>(9);
  e.status = SolveStatus::kConverged;
  return e;
}

// ---- The weighted problem of closed-loop: parameters X = (R, t) and P_B(k) for every slot k. ----

struct Observation {
  std::size_t sample = 0;
  int slot = 0;
  Eigen::Vector3d p_in_cam = Eigen::Vector3d::Zero();
  Eigen::Matrix3d whiten = Eigen::Matrix3d::Identity();  // L^-1 with Sigma = L L^T
  Eigen::Matrix3d world_from_hand_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d world_from_hand_translation = Eigen::Vector3d::Zero();
};

struct State {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;  // per slot, world frame
};

// unweighted: whiten = I (the paper's eq. 25 cost, in metres), for the uncertainty of yang2025 and
// method-b.
Observation MakeObservation(const FixedPointSample& s, std::size_t sample, int slot,
                            const Eigen::Vector3d& p_in_cam, const SolverOptions& options,
                            bool unweighted = false) {
  Observation o;
  o.sample = sample;
  o.slot = slot;
  o.p_in_cam = p_in_cam;
  if (!unweighted) {
    const Eigen::Matrix3d sigma = PointCovarianceInCam(p_in_cam, options.fixed_point);
    const Eigen::LLT<Eigen::Matrix3d> llt(sigma);
    o.whiten = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  }
  const Pose w = WorldFromHand(s, options.setup);
  o.world_from_hand_rotation = w.linear();
  o.world_from_hand_translation = w.translation();
  return o;
}

// Predicted point in the camera frame and the whitened residual e = L^-1 (pred - p).
Eigen::Vector3d Predict(const Observation& o, const State& x) {
  const Eigen::Vector3d in_hand =
      o.world_from_hand_rotation.transpose() * (x.points[o.slot] - o.world_from_hand_translation);
  return x.rotation.transpose() * (in_hand - x.translation);
}

struct Problem {
  std::vector<Observation> obs;
  std::map<int, int> slots;  // point id -> slot
  int num_slots() const { return static_cast<int>(slots.size()); }
};

Problem BuildProblem(const std::vector<FixedPointSample>& samples,
                     const std::vector<std::size_t>& indices, const SolverOptions& options,
                     bool unweighted = false) {
  Problem problem;
  problem.slots = SharedPointSlots(samples, indices);
  for (std::size_t i : indices)
    for (const PointObservation& p : samples[i].points) {
      const auto it = problem.slots.find(p.point_id);
      if (it != problem.slots.end())
        problem.obs.push_back(
            MakeObservation(samples[i], i, it->second, p.p_in_cam, options, unweighted));
    }
  return problem;
}

// Normal equations in the block form of the problem (X block 6x6, P blocks 3x3, coupling 6x3).
struct Normal {
  Eigen::Matrix<double, 6, 6> hxx = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> gx = Eigen::Matrix<double, 6, 1>::Zero();
  std::vector<Eigen::Matrix<double, 6, 3>> hxp;
  std::vector<Eigen::Matrix3d> hpp;
  std::vector<Eigen::Vector3d> gp;
  double cost = 0.0;
};

// Jacobian of the whitened residual of one observation: d/d(omega, dt) (with R <- R Exp(omega),
// t <- t + dt) and d/dP.
void ObservationJacobian(const Observation& o, const State& x, const Eigen::Vector3d& pred,
                         Eigen::Matrix<double, 3, 6>* j_x, Eigen::Matrix3d* j_p) {
  j_x->leftCols<3>() = o.whiten * Skew(pred);
  j_x->rightCols<3>() = -o.whiten * x.rotation.transpose();
  *j_p = o.whiten * x.rotation.transpose() * o.world_from_hand_rotation.transpose();
}

Normal BuildNormal(const Problem& problem, const State& x) {
  Normal n;
  n.hxp.assign(problem.num_slots(), Eigen::Matrix<double, 6, 3>::Zero());
  n.hpp.assign(problem.num_slots(), Eigen::Matrix3d::Zero());
  n.gp.assign(problem.num_slots(), Eigen::Vector3d::Zero());
  Eigen::Matrix<double, 3, 6> j_x;
  Eigen::Matrix3d j_p;
  for (const Observation& o : problem.obs) {
    const Eigen::Vector3d pred = Predict(o, x);
    const Eigen::Vector3d e = o.whiten * (pred - o.p_in_cam);
    ObservationJacobian(o, x, pred, &j_x, &j_p);
    n.hxx += j_x.transpose() * j_x;
    n.gx += j_x.transpose() * e;
    n.hxp[o.slot] += j_x.transpose() * j_p;
    n.hpp[o.slot] += j_p.transpose() * j_p;
    n.gp[o.slot] += j_p.transpose() * e;
    n.cost += e.squaredNorm();
  }
  return n;
}

double Cost(const Problem& problem, const State& x) {
  double cost = 0.0;
  for (const Observation& o : problem.obs)
    cost += (o.whiten * (Predict(o, x) - o.p_in_cam)).squaredNorm();
  return cost;
}

// Schur complement of the P blocks: S = Hxx - sum Hxp Hpp^-1 Hxp^T (with damping lambda).
Eigen::Matrix<double, 6, 6> Schur(const Normal& n, double lambda,
                                  std::vector<Eigen::Matrix3d>* hpp_inv) {
  Eigen::Matrix<double, 6, 6> s = n.hxx;
  s.diagonal() *= (1.0 + lambda);
  hpp_inv->resize(n.hpp.size());
  for (std::size_t k = 0; k < n.hpp.size(); ++k) {
    Eigen::Matrix3d h = n.hpp[k];
    h.diagonal() *= (1.0 + lambda);
    (*hpp_inv)[k] = h.inverse();
    s -= n.hxp[k] * (*hpp_inv)[k] * n.hxp[k].transpose();
  }
  return s;
}

struct FitResult {
  State state;
  SolveStatus status = SolveStatus::kConverged;
  std::string message;
  int iterations = 0;
  double cost = 0.0;
  // The information matrix at the end, in its block form: S the Schur complement of the point
  // blocks (X block of the inverse: S^-1), and the point blocks Hpp, their inverses and Hxp.
  Eigen::Matrix<double, 6, 6> schur = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> cov_xx = Eigen::Matrix<double, 6, 6>::Zero();  // S^-1
  std::vector<Eigen::Matrix3d> hpp;
  std::vector<Eigen::Matrix3d> hpp_inv;
  std::vector<Eigen::Matrix<double, 6, 3>> hxp;
};

// True when a 6x6 Schur complement determines X (positive definite, well conditioned).
bool DeterminesX(const Eigen::Matrix<double, 6, 6>& s) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(s);
  return eig.eigenvalues()(0) > 1e-14 * eig.eigenvalues()(5);
}

void FillInformation(const Normal& n, FitResult* fit) {
  fit->schur = Schur(n, 0.0, &fit->hpp_inv);
  fit->hpp = n.hpp;
  fit->hxp = n.hxp;
}

// Levenberg-Marquardt on SO(3) x R^3 x R^(3K) with the P blocks eliminated by the Schur complement.
FitResult Fit(const Problem& problem, State x, const FixedPointOptions& options) {
  FitResult fit;
  double lambda = 1e-6;
  Normal n = BuildNormal(problem, x);
  for (int it = 0; it < options.max_lm_iterations; ++it) {
    fit.iterations = it + 1;
    std::vector<Eigen::Matrix3d> hpp_inv;
    bool accepted = false;
    bool converged = false;
    for (int tries = 0; tries < 30 && !accepted; ++tries) {
      const Eigen::Matrix<double, 6, 6> s = Schur(n, lambda, &hpp_inv);
      Eigen::Matrix<double, 6, 1> rhs = -n.gx;
      for (std::size_t k = 0; k < hpp_inv.size(); ++k) rhs += n.hxp[k] * hpp_inv[k] * n.gp[k];
      const Eigen::Matrix<double, 6, 1> dx = s.ldlt().solve(rhs);
      State trial = x;
      trial.rotation = x.rotation * ExpSO3(dx.head<3>());
      trial.translation = x.translation + dx.tail<3>();
      double step_sq = dx.squaredNorm();
      for (std::size_t k = 0; k < hpp_inv.size(); ++k) {
        const Eigen::Vector3d dp = hpp_inv[k] * (-n.gp[k] - n.hxp[k].transpose() * dx);
        trial.points[k] += dp;
        step_sq += dp.squaredNorm();
      }
      double scale_sq = x.translation.squaredNorm() + 1.0;
      const double trial_cost =
          dx.allFinite() ? Cost(problem, trial) : std::numeric_limits<double>::infinity();
      if (trial_cost <= n.cost) {
        accepted = true;
        converged = std::sqrt(step_sq) <= options.lm_step_tolerance * std::sqrt(scale_sq) ||
                    n.cost - trial_cost <= 1e-15 * n.cost;
        x = trial;
        lambda = std::max(lambda / 10.0, 1e-12);
      } else {
        lambda *= 10.0;
      }
    }
    n = BuildNormal(problem, x);
    if (!accepted || converged) break;
    if (it + 1 == options.max_lm_iterations) fit.status = SolveStatus::kMaxIterations;
  }
  fit.state = x;
  fit.cost = n.cost;
  FillInformation(n, &fit);
  if (!DeterminesX(fit.schur)) {
    fit.status = SolveStatus::kDegenerate;
    fit.message =
        "the fixed-point problem does not determine the hand-eye transform (information "
        "matrix singular): too few samples or too little rotation";
    return fit;
  }
  fit.cov_xx = fit.schur.inverse();
  return fit;
}

// Initial state for a problem from a hand-eye estimate: P_B(k) as the mean of the predictions.
State InitialState(const Problem& problem, const Pose& hand_from_cam) {
  State x;
  x.rotation = hand_from_cam.linear();
  x.translation = hand_from_cam.translation();
  x.points.assign(problem.num_slots(), Eigen::Vector3d::Zero());
  std::vector<int> count(problem.num_slots(), 0);
  for (const Observation& o : problem.obs) {
    x.points[o.slot] +=
        o.world_from_hand_rotation * (hand_from_cam * o.p_in_cam) + o.world_from_hand_translation;
    ++count[o.slot];
  }
  for (int k = 0; k < problem.num_slots(); ++k) x.points[k] /= std::max(1, count[k]);
  return x;
}

Pose HandFromCam(const State& x) { return MakePose(x.rotation, x.translation); }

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
                       const SolverOptions& options, double* stat, int* dof) {
  *stat = 0.0;
  *dof = 0;
  const double sign = in_fit ? -1.0 : 1.0;
  double ee = 0.0;
  Eigen::Matrix<double, 6, 6> s = fit.schur;
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();  // g_x, then reduced
  double q_points = 0.0;
  Eigen::Matrix<double, 3, 6> j_x;
  Eigen::Matrix3d j_p;
  int used = 0;
  for (const PointObservation& p : samples[i].points) {
    const auto it = fit_problem.slots.find(p.point_id);
    if (it == fit_problem.slots.end()) continue;
    const Observation o = MakeObservation(samples[i], i, it->second, p.p_in_cam, options);
    const int k = o.slot;
    const Eigen::Vector3d pred = Predict(o, fit.state);
    const Eigen::Vector3d e = o.whiten * (pred - o.p_in_cam);
    ObservationJacobian(o, fit.state, pred, &j_x, &j_p);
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

// The per-sample shared error of the unweighted problem, by the method of moments
// (docs/METHOD_YANG2025.md section 9). With r_ik the residual of point k of sample i (camera frame),
// rbar_i its mean over the m_i points of the sample, N observations, G samples and K points:
//   W = sum_ik |r_ik - rbar_i|^2        E[W] = sigma_w^2 df_w,              df_w = 3 (N - G - K)
//   B = sum_i m_i rbar_i rbar_i^T       E[B] = n0 Sigma_b + (df_b / 3) sigma_w^2 I,  df_b = 3 (G - 2)
// with n0 = (N - sum m_i^2 / N) (G - 2) / (G - 1) (the one-way ANOVA n0 of unequal group sizes).
// The points P_B take one mean per point (3 (K - 1) within dof and 3 between), the translation of X
// a camera-frame mean per sample (3 between dof), its rotation 3 within dof: df_w + df_b = 3 N - 6
// - 3 K, the dof of the iid estimate. Exact for the balanced case with the hand rotations at the
// identity; Sigma_b is then clipped to positive semi-definite (a negative eigenvalue is sampling
// noise of a small or absent shared error).
struct SharedError {
  bool identifiable = false;
  std::string why;
  double sigma_w2 = 0.0;
  Eigen::Matrix3d sigma_b = Eigen::Matrix3d::Zero();
  int df_w = 0, df_b = 0, samples = 0;
};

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

// 1-sigma of X and of every P_B (issue 7; docs/METHOD_YANG2025.md, "Uncertainty"): the covariance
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
                     double unit_scale, HandEyeResult* result, bool shared_sample_error = false) {
  MountUncertainty& u = result->uncertainty;
  u = MountUncertainty{};
  result->point_uncertainty.clear();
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
    result->point_uncertainty.push_back(pu);
  }
}

// The information at a given estimate with no iteration (yang2025, method-b: their LM solves for X,
// the points are the means of eq. 23, which is the optimum of the unweighted problem for that X).
FitResult AtEstimate(const Problem& problem, const Pose& hand_from_cam) {
  FitResult fit;
  fit.state = InitialState(problem, hand_from_cam);
  const Normal n = BuildNormal(problem, fit.state);
  fit.cost = n.cost;
  FillInformation(n, &fit);
  if (!DeterminesX(fit.schur)) {
    fit.status = SolveStatus::kDegenerate;
    return fit;
  }
  fit.cov_xx = fit.schur.inverse();
  return fit;
}

// ---- Closed-loop's noise model against the residuals (docs/METHOD_YANG2025.md section 11). ----
//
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

// corrected = false: the maximum-likelihood levels (for the likelihood-ratio test); true: with the
// leverage correction in q (the levels reported and used; not a likelihood maximum, so no step
// halving on the likelihood).
NoiseFit FitNoiseLevels(const NoiseData& d, Eigen::Vector3d theta, const Eigen::Vector3d& lower,
                        bool corrected) {
  theta = theta.cwiseMax(lower);
  double l = NoiseLogLikelihood(d, theta);
  for (int it = 0; it < 200; ++it) {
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
    f = f.selfadjointView<Eigen::Upper>();
    // theta = F^-1 q with the components below their bound held at it (active set).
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
    next = next.cwiseMax(lower);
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

// The configured levels squared, and the lower bounds of the fit (the floor keeps Sigma invertible).
Eigen::Vector3d ConfiguredTheta(const FixedPointOptions& fp) {
  return {fp.depth_sigma_at_1m_m * fp.depth_sigma_at_1m_m, fp.pixel_sigma_px * fp.pixel_sigma_px,
          fp.sigma_floor_m * fp.sigma_floor_m};
}

// Fits the levels at the fit's residuals and tests the configured proportions against them.
PointNoiseModelCheck CheckNoiseModel(const Problem& problem, const FitResult& fit,
                                     const FixedPointOptions& fp, Eigen::Vector3d* theta_fitted) {
  PointNoiseModelCheck c;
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

// Whether the residuals' sample means hold an error shared by a sample's points beyond the
// per-point noise model of the fit (its whitening): Q = sum_i rbar_i^T V_i^-1 rbar_i with rbar_i
// the raw (camera-frame) mean residual of sample i and V_i = sigma_w^2 (sum_k C_ik - A_i H^-1
// A_i^T) / m_i^2 its covariance when the points' errors are independent (the exact expectation of
// SharedSampleError, sample by sample; sigma_w^2 from the within-sample whitened residuals, which a
// shared error leaves alone). E[Q] = 3 G without a shared error; the test takes chi-square with
// 3 G dof (the samples' means are correlated through X by O(1 / G), which the test neglects).
void TestSharedError(const Problem& problem, const FitResult& fit, double false_alarm,
                     PointNoiseModelCheck* c) {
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
  c->shared_error_tested = true;
  c->shared_error_statistic = q;
  c->shared_error_dof = dof;
  c->shared_error_threshold = ChiSquareQuantile(dof, false_alarm);
  c->shared_error_detected = q > c->shared_error_threshold;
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
    const FitResult fit = Fit(problem, InitialState(problem, start), model.fixed_point);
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

// Paired comparison of two InnerPredictionError runs: (mean over samples of MSE_b - MSE_a) / its
// standard error; positive when b predicts worse than a. 0 when fewer than 3 samples are shared.
double PairedZ(const std::map<std::size_t, double>& a, const std::map<std::size_t, double>& b) {
  std::vector<double> d;
  for (const auto& [i, v] : a) {
    const auto it = b.find(i);
    if (it != b.end()) d.push_back(it->second - v);
  }
  if (d.size() < 3) return 0.0;
  double m = 0.0;
  for (double v : d) m += v;
  m /= static_cast<double>(d.size());
  double var = 0.0;
  for (double v : d) var += (v - m) * (v - m);
  var /= static_cast<double>(d.size() - 1);
  const double se = std::sqrt(var / static_cast<double>(d.size()));
  return se > 0.0 ? m / se : 0.0;
}

std::string DescribeLevels(const Eigen::Vector3d& theta) {
  std::ostringstream os;
  os.precision(3);
  os << "depth " << 1e3 * std::sqrt(theta(0)) << " mm at 1 m, pixel " << std::sqrt(theta(1))
     << " px, isotropic " << 1e3 * std::sqrt(theta(2)) << " mm";
  return os.str();
}

double Median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// P_B of the first point of each sample under hand_from_cam.
Eigen::Vector3d FirstPointInWorld(const FixedPointSample& s, const Pose& hand_from_cam,
                                  Setup setup) {
  return WorldFromHand(s, setup) * (hand_from_cam * s.points.front().p_in_cam);
}

std::string FormatMm(double m) {
  std::ostringstream os;
  os.precision(3);
  os << m * 1e3 << " mm";
  return os.str();
}

// ---- The paper's LM (eq. 21-25) through Eigen's unsupported LevenbergMarquardt. ----

struct QuaternionFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  struct Term {
    int slot;
    Eigen::Matrix3d r_i;
    Eigen::Vector3d t_i;
    Eigen::Vector3d p_in_cam;
  };
  std::vector<Term> terms;
  int num_slots = 0;
  bool normalise = true;

  int inputs() const { return 7; }
  int values() const { return 3 * static_cast<int>(terms.size()); }

  Eigen::Matrix3d Model(const Eigen::VectorXd& h) const {
    Eigen::Vector4d q = h.head<4>();
    if (normalise) q /= q.norm();
    return RotationFromQuaternionHamilton(q);
  }

  int operator()(const Eigen::VectorXd& h, Eigen::VectorXd& f) const {
    const Eigen::Matrix3d r = Model(h);
    const Eigen::Vector3d t = h.tail<3>();
    std::vector<Eigen::Vector3d> mean(num_slots, Eigen::Vector3d::Zero());
    std::vector<int> count(num_slots, 0);
    std::vector<Eigen::Vector3d> in_base(terms.size());
    for (std::size_t k = 0; k < terms.size(); ++k) {
      in_base[k] = terms[k].r_i * (r * terms[k].p_in_cam + t) + terms[k].t_i;
      mean[terms[k].slot] += in_base[k];
      ++count[terms[k].slot];
    }
    for (int s = 0; s < num_slots; ++s) mean[s] /= std::max(1, count[s]);  // eq. (23)
    for (std::size_t k = 0; k < terms.size(); ++k)
      f.segment<3>(3 * k) = in_base[k] - mean[terms[k].slot];  // eq. (24)
    return 0;
  }
};

}  // namespace

std::vector<Eigen::Vector3d> PopulationZScores(const std::vector<Eigen::Vector3d>& values) {
  const double n = static_cast<double>(values.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : values) mean += v;
  mean /= n;  // eq. (18)
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : values) var += (v - mean).cwiseAbs2();
  const Eigen::Vector3d sigma = (var / n).cwiseSqrt();  // eq. (19): 1/n, the population sigma
  std::vector<Eigen::Vector3d> z;
  for (const Eigen::Vector3d& v : values) {
    Eigen::Vector3d zi;
    for (int a = 0; a < 3; ++a)
      zi(a) = sigma(a) > 0.0 ? (v(a) - mean(a)) / sigma(a) : 0.0;  // eq. (20)
    z.push_back(zi);
  }
  return z;
}

namespace {

// The printed initial value: eq. (10) in the given order, SVD, Gram-Schmidt, t0 as solved.
bool PaperInitial(const std::vector<FixedPointSample>& samples,
                  const std::vector<std::size_t>& indices, const SolverOptions& options,
                  Pose* hand_from_cam, HandEyeResult* result) {
  const LinearFixedPointEstimate lin = SolveConsecutiveLinear(samples, indices, options.setup);
  if (lin.status != SolveStatus::kConverged) {
    result->status = lin.status;
    result->message = lin.message;
    return false;
  }
  const Eigen::Matrix3d r = GramSchmidt(lin.rotation_raw);
  if (!(r.determinant() > 0.0)) {
    result->status = SolveStatus::kNumericalFailure;
    result->message =
        "Gram-Schmidt on the linear solution returned a left-handed frame (det = -1); "
        "the printed method cannot continue (closed-loop projects to SO(3) instead)";
    return false;
  }
  *hand_from_cam = MakePose(r, lin.translation_m);
  return true;
}

constexpr const char* kAxisName[3] = {"x", "y", "z"};

// yang2025 (screen = true) and method-b (screen = false).
HandEyeResult SolvePaper(const std::vector<FixedPointSample>& samples, const SolverOptions& options,
                         bool screen, const char* name) {
  const auto start = Clock::now();
  HandEyeResult result;
  result.method = name;
  result.setup = options.setup;
  const InputCheck check = CheckPointSamples(samples, options);
  if (!check.ok()) {
    result.status = check.status;
    result.message = check.message;
    return result;
  }
  const FixedPointOptions& fp = options.fixed_point;
  std::vector<std::size_t> accepted = AllIndices(samples.size());
  Pose x0;
  if (!PaperInitial(samples, accepted, options, &x0, &result)) return result;
  if (screen) {
    // Seed 000 section 3, steps 1-4. Reading of step 4 (docs/METHOD_YANG2025.md): after each
    // removal and re-solve, stop when the z range of P_B is at most z_range_m; otherwise screen
    // again with the same |Z| > 3 rule; stop when that rule removes nothing (the criterion is then
    // reported unmet).
    constexpr std::size_t kMinAccepted = 5;  // the linear system of eq. (10) needs 5 samples
    for (int it = 0; it <= fp.max_screening_iterations; ++it) {
      ScreeningIteration record;
      record.rule = "z-score";
      std::map<int, std::vector<Eigen::Vector3d>> per_id;
      std::map<int, std::vector<std::size_t>> owner;  // position in `accepted`
      for (std::size_t a = 0; a < accepted.size(); ++a) {
        const FixedPointSample& s = samples[accepted[a]];
        const Pose world_from_cam = WorldFromHand(s, options.setup) * x0;
        for (const PointObservation& p : s.points) {
          per_id[p.point_id].push_back(world_from_cam * p.p_in_cam);
          owner[p.point_id].push_back(a);
        }
      }
      std::vector<double> max_abs_z(accepted.size(), 0.0);
      std::vector<Eigen::Vector3d> z_first(accepted.size(), Eigen::Vector3d::Zero());
      std::vector<int> worst_axis(accepted.size(), 0);
      std::vector<bool> have_first(accepted.size(), false);
      double z_range = 0.0;
      for (const auto& [id, values] : per_id) {
        const std::vector<Eigen::Vector3d> z = PopulationZScores(values);
        double lo = values.front().z(), hi = lo;
        for (std::size_t v = 0; v < values.size(); ++v) {
          const std::size_t a = owner[id][v];
          lo = std::min(lo, values[v].z());
          hi = std::max(hi, values[v].z());
          Eigen::Index axis = 0;
          const double m = z[v].cwiseAbs().maxCoeff(&axis);
          if (m > max_abs_z[a]) {
            max_abs_z[a] = m;
            worst_axis[a] = static_cast<int>(axis);
          }
          if (!have_first[a] && samples[accepted[a]].points.front().point_id == id) {
            z_first[a] = z[v];
            have_first[a] = true;
          }
        }
        z_range = std::max(z_range, hi - lo);
      }
      record.z_range_m = z_range;
      for (std::size_t a = 0; a < accepted.size(); ++a) {
        ScreeningSample ss;
        ss.id = samples[accepted[a]].id;
        ss.p_in_base = FirstPointInWorld(samples[accepted[a]], x0, options.setup);
        ss.z_score = z_first[a];
        ss.statistic = max_abs_z[a];
        ss.threshold = fp.zscore_threshold;
        record.samples.push_back(ss);
      }
      const bool criterion_met = it > 0 && z_range <= fp.z_range_m;
      std::vector<std::size_t> keep;
      if (!criterion_met && it < fp.max_screening_iterations) {
        for (std::size_t a = 0; a < accepted.size(); ++a) {
          if (max_abs_z[a] > fp.zscore_threshold) {
            std::ostringstream why;
            why << "z-score screening iteration " << it + 1 << ": |Z| = " << max_abs_z[a] << " > "
                << fp.zscore_threshold << " on " << kAxisName[worst_axis[a]];
            record.removed.push_back({samples[accepted[a]].id, why.str()});
          } else {
            keep.push_back(accepted[a]);
          }
        }
        if (!record.removed.empty() && keep.size() < kMinAccepted) {
          result.warnings.push_back("z-score screening stopped: removing " +
                                    std::to_string(record.removed.size()) +
                                    " more samples would leave fewer than 5");
          record.removed.clear();
        }
      }
      result.screening.push_back(record);
      if (record.removed.empty()) {
        // The range is only tested after a re-solve (it > 0); at the first pass a set that is
        // already within range with no |Z| above 3 is not worth a warning.
        if (!criterion_met && z_range > fp.z_range_m)
          result.warnings.push_back("z-score screening: the z range of P_B is " +
                                    FormatMm(z_range) + " > " + FormatMm(fp.z_range_m) +
                                    (it == fp.max_screening_iterations
                                         ? " at max_screening_iterations"
                                         : " but no sample has |Z| above the threshold"));
        break;
      }
      for (const RejectedSample& r : record.removed) result.rejected.push_back(r);
      accepted = keep;
      if (!PaperInitial(samples, accepted, options, &x0, &result)) return result;
    }
  }
  const QuaternionLmResult lm = RefineQuaternionLm(samples, accepted, x0, true, options);
  result.iterations = lm.iterations;
  result.elapsed_s = SecondsSince(start);
  FinishFixedPointResult(samples, accepted, lm.hand_from_cam, lm.status,
                         std::string(name) + ": " + std::to_string(accepted.size()) + " of " +
                             std::to_string(samples.size()) + " samples, LM " +
                             (lm.status == SolveStatus::kConverged ? "converged" : "at its limit"),
                         options, &result);
  if (result.usable()) {
    // The unweighted eq. (25) problem at the answer, the points at their means (eq. 23).
    const Problem problem = BuildProblem(samples, accepted, options, true);
    FillUncertainty(problem, AtEstimate(problem, lm.hand_from_cam), "mm", 1e3, &result,
                    options.fixed_point.shared_sample_error);
  }
  return result;
}

}  // namespace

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

double ChiSquareQuantile(int dof, double tail_probability) {
  // Regularised lower incomplete gamma P(a, x) by its series (converges for every x > 0).
  const double a = 0.5 * dof;
  auto cdf = [a](double x) {
    const double half = 0.5 * x;
    if (half <= 0.0) return 0.0;
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= half / (a + n);
      sum += term;
      if (term < sum * 1e-16) break;
    }
    return std::exp(a * std::log(half) - half - std::lgamma(a)) * sum;
  };
  double lo = 0.0, hi = std::max(10.0, 4.0 * dof);
  while (1.0 - cdf(hi) > tail_probability) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (1.0 - cdf(mid) > tail_probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

LinearFixedPointEstimate SolveConsecutiveLinear(const std::vector<FixedPointSample>& samples,
                                                const std::vector<std::size_t>& indices,
                                                Setup setup) {
  // For each point id, the samples (in the given order) that observe it.
  std::map<int, std::vector<std::pair<std::size_t, Eigen::Vector3d>>> by_id;
  for (std::size_t i : indices)
    for (const PointObservation& p : samples[i].points)
      by_id[p.point_id].push_back({i, p.p_in_cam});
  std::size_t rows = 0;
  for (const auto& entry : by_id)
    rows += 3 * (entry.second.size() > 0 ? entry.second.size() - 1 : 0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows), 12);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows));
  Eigen::Index row = 0;
  for (const auto& entry : by_id) {
    const auto& obs = entry.second;
    for (std::size_t k = 1; k < obs.size(); ++k) {
      const Pose prev = WorldFromHand(samples[obs[k - 1].first], setup);
      const Pose cur = WorldFromHand(samples[obs[k].first], setup);
      const Eigen::Vector3d& p0 = obs[k - 1].second;
      const Eigen::Vector3d& p1 = obs[k].second;
      // Eq. (9): sum_c (R_{i-1} p_{i-1,c} - R_i p_{i,c}) r_c + (R_{i-1} - R_i) t0 = t_i - t_{i-1}.
      for (int c = 0; c < 3; ++c)
        a.block<3, 3>(row, 3 * c) = prev.linear() * p0(c) - cur.linear() * p1(c);
      a.block<3, 3>(row, 9) = prev.linear() - cur.linear();
      b.segment<3>(row) = cur.translation() - prev.translation();
      row += 3;
    }
  }
  if (rows < 12) return FromUnknowns(Eigen::VectorXd::Zero(12), 0.0, rows, 12);
  double inv_cond = 0.0;
  const Eigen::VectorXd x = SvdSolve(a, b, &inv_cond);
  return FromUnknowns(x, inv_cond, rows, 12);
}

LinearFixedPointEstimate SolveJointLinear(const std::vector<FixedPointSample>& samples,
                                          const std::vector<std::size_t>& indices,
                                          const SolverOptions& options) {
  const std::map<int, int> slots = SharedPointSlots(samples, indices);
  std::size_t rows = 0;
  for (std::size_t i : indices)
    for (const PointObservation& p : samples[i].points) rows += slots.count(p.point_id) ? 3 : 0;
  const std::size_t unknowns = 12 + 3 * slots.size();
  if (rows < unknowns) return FromUnknowns(Eigen::VectorXd::Zero(12), 0.0, rows, unknowns);
  // Each block row w (R_i (sum_c p_c r_c + t) - P_B(k)) = -w t_i. P_B(k) is eliminated exactly
  // (variable projection of the linear least squares): for fixed (R, t) its optimum is the weighted
  // mean sum_j w_j (a_j x - b_j) / sum_j w_j^2 over the rows j of point k, so every row of point k
  // becomes a_j - w_j / W sum_l w_l a_l (and the same for b), W = sum_l w_l^2. The reduced system
  // has the 12 unknowns of X only and the same solution for them as the joint one.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows), 12);
  Eigen::VectorXd b(static_cast<Eigen::Index>(rows));
  std::vector<double> weight(rows / 3);
  std::vector<int> slot_of(rows / 3);
  std::vector<Eigen::Matrix<double, 3, 12>> sum_a(slots.size(),
                                                  Eigen::Matrix<double, 3, 12>::Zero());
  std::vector<Eigen::Vector3d> sum_b(slots.size(), Eigen::Vector3d::Zero());
  std::vector<double> sum_w2(slots.size(), 0.0);
  Eigen::Index row = 0;
  for (std::size_t i : indices) {
    const Pose w = WorldFromHand(samples[i], options.setup);
    for (const PointObservation& p : samples[i].points) {
      const auto it = slots.find(p.point_id);
      if (it == slots.end()) continue;
      // Scaled by 1 / RMS sigma of the point.
      const double wt =
          1.0 / std::sqrt(PointCovarianceInCam(p.p_in_cam, options.fixed_point).trace() / 3.0);
      for (int c = 0; c < 3; ++c) a.block<3, 3>(row, 3 * c) = wt * w.linear() * p.p_in_cam(c);
      a.block<3, 3>(row, 9) = wt * w.linear();
      b.segment<3>(row) = -wt * w.translation();
      const int k = it->second;
      weight[row / 3] = wt;
      slot_of[row / 3] = k;
      sum_a[k] += wt * a.block<3, 12>(row, 0);
      sum_b[k] += wt * b.segment<3>(row);
      sum_w2[k] += wt * wt;
      row += 3;
    }
  }
  for (Eigen::Index r = 0; r < static_cast<Eigen::Index>(rows); r += 3) {
    const int k = slot_of[r / 3];
    const double f = weight[r / 3] / sum_w2[k];
    a.block<3, 12>(r, 0) -= f * sum_a[k];
    b.segment<3>(r) -= f * sum_b[k];
  }
  double inv_cond = 0.0;
  const Eigen::VectorXd x = SvdSolve(a, b, &inv_cond);
  return FromUnknowns(x, inv_cond, rows, unknowns);
}

Eigen::Matrix3d GramSchmidt(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d q;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d v = m.col(c);
    for (int k = 0; k < c; ++k) v -= q.col(k).dot(m.col(c)) * q.col(k);
    q.col(c) = v.normalized();
  }
  return q;
}

Eigen::Matrix3d RotationFromQuaternionHamilton(const Eigen::Vector4d& q) {
  const double a = q(0), b = q(1), c = q(2), d = q(3);
  Eigen::Matrix3d r;
  r << a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c), 2 * (b * c + a * d),
      a * a - b * b + c * c - d * d, 2 * (c * d - a * b), 2 * (b * d - a * c), 2 * (c * d + a * b),
      a * a - b * b - c * c + d * d;
  return r;
}

Eigen::Matrix3d RotationFromQuaternionEq22(const Eigen::Vector4d& q) {
  const double a = q(0), b = q(1), c = q(2), d = q(3);
  Eigen::Matrix3d r;  // seed 000 eq. (22), row by row as printed
  r << a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c), 2 * (b * c - a * d),
      a * a - b * b + c * c - d * d, 2 * (c * d + a * b), 2 * (a * c + b * d), 2 * (c * d - a * b),
      a * a - b * b - c * c + d * d;
  return r;
}

QuaternionLmResult RefineQuaternionLm(const std::vector<FixedPointSample>& samples,
                                      const std::vector<std::size_t>& indices, const Pose& initial,
                                      bool normalise_in_model, const SolverOptions& options) {
  QuaternionFunctor f;
  f.normalise = normalise_in_model;
  const std::map<int, int> slots = SharedPointSlots(samples, indices);
  f.num_slots = static_cast<int>(slots.size());
  for (std::size_t i : indices) {
    const Pose w = WorldFromHand(samples[i], options.setup);
    for (const PointObservation& p : samples[i].points) {
      const auto it = slots.find(p.point_id);
      if (it != slots.end())
        f.terms.push_back({it->second, w.linear(), w.translation(), p.p_in_cam});
    }
  }
  // The initial value in the convention of the model (Hamilton; Eigen's (w, x, y, z) = (a, b, c,
  // d)).
  const Eigen::Quaterniond q0(initial.linear());
  Eigen::VectorXd h(7);
  h << q0.w(), q0.x(), q0.y(), q0.z(), initial.translation();
  Eigen::NumericalDiff<QuaternionFunctor> numeric(f);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<QuaternionFunctor>> lm(numeric);
  lm.parameters.maxfev = 200 * options.fixed_point.max_lm_iterations;
  lm.parameters.xtol = options.fixed_point.lm_step_tolerance;
  lm.parameters.ftol = 1e-16;
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(h);
  QuaternionLmResult r;
  r.iterations = static_cast<int>(lm.iter);
  r.status = status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation
                 ? SolveStatus::kMaxIterations
                 : SolveStatus::kConverged;
  r.q_norm_before_reset = h.head<4>().norm();
  r.rotation_model = f.Model(h);
  Eigen::VectorXd fvec(f.values());
  f(h, fvec);
  r.cost = fvec.squaredNorm();
  Eigen::Vector4d q = h.head<4>();
  if (normalise_in_model) q /= q.norm();
  r.q_abcd = q;
  const Eigen::Vector4d unit = q / q.norm();
  r.hand_from_cam = MakePose(RotationFromQuaternionHamilton(unit), h.tail<3>());
  return r;
}

HandEyeResult SolveYang2025(const std::vector<FixedPointSample>& samples,
                            const SolverOptions& options) {
  return SolvePaper(samples, options, true, "yang2025");
}

HandEyeResult SolveMethodB(const std::vector<FixedPointSample>& samples,
                           const SolverOptions& options) {
  return SolvePaper(samples, options, false, "method-b");
}

HandEyeResult SolveClosedLoop(const std::vector<FixedPointSample>& samples,
                              const SolverOptions& options) {
  const auto start = Clock::now();
  HandEyeResult result;
  result.method = "closed-loop";
  result.setup = options.setup;
  const InputCheck check = CheckPointSamples(samples, options);
  if (!check.ok()) {
    result.status = check.status;
    result.message = check.message;
    return result;
  }
  const FixedPointOptions& fp = options.fixed_point;
  const std::vector<std::size_t> all = AllIndices(samples.size());
  const LinearFixedPointEstimate lin = SolveJointLinear(samples, all, options);
  if (lin.status != SolveStatus::kConverged) {
    result.status = lin.status;
    result.message = lin.message;
    return result;
  }
  Pose x = MakePose(ProjectToSO3(lin.rotation_raw), lin.translation_m);
  std::vector<bool> in(samples.size(), true);
  auto accepted_indices = [&]() {
    std::vector<std::size_t> a;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (in[i]) a.push_back(i);
    return a;
  };
  // The noise model in use: the configured one, replaced by the levels fitted to the residuals
  // when the configured proportions are rejected (section 11 of docs/METHOD_YANG2025.md).
  SolverOptions model = options;
  auto fit_on = [&](const std::vector<std::size_t>& indices, const Pose& start_x,
                    Problem* problem) {
    *problem = BuildProblem(samples, indices, model);
    return Fit(*problem, InitialState(*problem, start_x), fp);
  };
  constexpr std::size_t kMinAccepted = 5;
  int total_iterations = 0;
  Problem problem;
  FitResult fit = fit_on(all, x, &problem);
  total_iterations += fit.iterations;
  if (fit.status == SolveStatus::kDegenerate) {
    result.status = fit.status;
    result.message = fit.message;
    return result;
  }
  x = HandFromCam(fit.state);
  // The leave-one-out chi-square screening under the noise model in use: removes the worst
  // outlying sample, re-admits removed samples that are no longer outlying, refits, until
  // nothing changes. False when a refit is degenerate (fit.status says so). With allow_removal
  // false it only re-admits.
  auto screen = [&](bool allow_removal) -> bool {
    std::map<int, double> threshold_of;  // chi-square quantile by dof
    const std::size_t n = samples.size();
    for (int it = 0; it < fp.max_screening_iterations; ++it) {
      ScreeningIteration record;
      record.rule = "chi-square";
      const std::vector<std::size_t> accepted = accepted_indices();
      std::vector<double> stat(n, 0.0), threshold(n, 0.0);
      std::vector<int> dof(n, 0);
      std::vector<double> per_dof;  // stat / dof of the tested samples in the fit
      for (std::size_t i = 0; i < n; ++i) {
        // Leave-one-out by deletion diagnostics on the current fit (no refit per sample); a sample
        // without which X is not determined cannot be tested (dof stays 0).
        if (!DeletionChiSquare(samples, i, in[i], problem, fit, model, &stat[i], &dof[i])) {
          stat[i] = 0.0;
          dof[i] = 0;
        }
        auto cached = threshold_of.find(dof[i]);
        if (cached == threshold_of.end())
          cached = threshold_of
                       .emplace(dof[i], dof[i] > 0 ? ChiSquareQuantile(dof[i], fp.outlier_false_alarm)
                                                   : 0.0)
                       .first;
        threshold[i] = cached->second;
        if (in[i] && dof[i] > 0) per_dof.push_back(stat[i] / dof[i]);
      }
      // Robust location and scale of the statistics among the samples (median, 1.4826 MAD).
      double med = 0.0, mad = 0.0;
      if (!per_dof.empty()) {
        med = Median(per_dof);
        std::vector<double> dev;
        for (double v : per_dof) dev.push_back(std::abs(v - med));
        mad = 1.4826 * Median(dev);
      }
      auto robust_z = [&](std::size_t i) {
        const double v = stat[i] / dof[i];
        return mad > 0.0 ? (v - med) / mad : (v > med ? std::numeric_limits<double>::infinity() : 0.0);
      };
      // An outlier: above its chi-square threshold and, when sample_robust_z > 0, also far from the
      // other samples' statistics.
      auto outlying = [&](std::size_t i) {
        return stat[i] > threshold[i] && (fp.sample_robust_z <= 0.0 || robust_z(i) > fp.sample_robust_z);
      };
      double worst_excess = 0.0;
      std::size_t worst = n;
      std::vector<std::size_t> readmit;
      for (std::size_t i = 0; i < n; ++i) {
        ScreeningSample ss;
        ss.id = samples[i].id;
        ss.p_in_base = FirstPointInWorld(samples[i], x, options.setup);
        ss.statistic = stat[i];
        ss.dof = dof[i];
        ss.threshold = threshold[i];
        ss.accepted = in[i];
        record.samples.push_back(ss);
        if (dof[i] == 0) continue;
        if (allow_removal && in[i] && outlying(i) && stat[i] / threshold[i] > worst_excess) {
          worst_excess = stat[i] / threshold[i];
          worst = i;
        }
        if (!in[i] && !outlying(i)) readmit.push_back(i);
      }
      if (worst < n && accepted.size() <= kMinAccepted) {
        result.warnings.push_back("chi-square screening stopped: removing sample " +
                                  samples[worst].id + " would leave fewer than 5 samples");
        worst = n;
      }
      if (worst < n) {
        std::ostringstream why;
        why << "chi-square screening iteration " << result.screening.size() + 1 << ": leave-one-out chi2 = " << stat[worst]
            << " > " << threshold[worst] << " (" << dof[worst] << " dof, false-alarm rate "
            << fp.outlier_false_alarm << ")";
        if (fp.sample_robust_z > 0.0)
          why << ", robust z among the samples " << robust_z(worst) << " > " << fp.sample_robust_z;
        record.removed.push_back({samples[worst].id, why.str()});
        in[worst] = false;
      }
      for (std::size_t i : readmit) {
        record.readmitted.push_back(samples[i].id);
        in[i] = true;
      }
      result.screening.push_back(record);
      if (record.removed.empty() && record.readmitted.empty()) break;
      fit = fit_on(accepted_indices(), x, &problem);
      total_iterations += fit.iterations;
      if (fit.status == SolveStatus::kDegenerate) return false;
      x = HandFromCam(fit.state);
    }
    return true;
  };
  if (!screen(true)) {
    result.status = fit.status;
    result.message = fit.message;
    return result;
  }
  std::string model_note;
  if (fp.estimate_noise_model) {
    Eigen::Vector3d theta;
    result.noise_model = CheckNoiseModel(problem, fit, fp, &theta);
    PointNoiseModelCheck& nm = result.noise_model;
    if (nm.tested && nm.lr_statistic > nm.threshold) {
      nm.estimated = true;
      auto use = [&](const Eigen::Vector3d& t) {
        model.fixed_point.depth_sigma_at_1m_m = std::sqrt(t(0));
        model.fixed_point.pixel_sigma_px = std::sqrt(t(1));
        model.fixed_point.sigma_floor_m = std::sqrt(t(2));
      };
      auto refit = [&]() {
        fit = fit_on(accepted_indices(), x, &problem);
        total_iterations += fit.iterations;
        if (fit.status != SolveStatus::kDegenerate) x = HandFromCam(fit.state);
        return fit.status != SolveStatus::kDegenerate;
      };
      // The levels of one weighting at its own fit: "fitted" all three by maximum likelihood
      // (alternating with the fit until they settle), "isotropic" one level (equal weights). The
      // configured proportions are not a candidate: the test has just rejected them.
      const Eigen::Vector3d theta0 = ConfiguredTheta(fp);
      auto levels = [&](const std::string& kind, Eigen::Vector3d* t) -> bool {
        if (kind == "fitted") {
          *t = RefitNoiseLevels(problem, fit, fp, *t);
          for (int r = 0; r < 10; ++r) {
            use(*t);
            if (!refit()) return false;
            const Eigen::Vector3d fitted = RefitNoiseLevels(problem, fit, fp, *t);
            const double change = (fitted - *t).cwiseAbs().maxCoeff() / fitted.maxCoeff();
            *t = fitted;
            if (change < 1e-3) break;
          }
          nm.depth_sigma_at_1m_m = std::sqrt((*t)(0));
          nm.pixel_sigma_px = std::sqrt((*t)(1));
          nm.isotropic_sigma_m = std::sqrt((*t)(2));
          nm.residuals = 3 * static_cast<int>(problem.obs.size());
          // At the candidates' fit only: it decides the weighting (below).
          if (!nm.shared_error_tested) TestSharedError(problem, fit, fp.noise_model_false_alarm, &nm);
          return true;
        }
        use(Eigen::Vector3d(0.0, 0.0, theta0(2)));
        if (!refit()) return false;
        double sq = 0.0;
        for (const Observation& o : problem.obs) sq += (Predict(o, fit.state) - o.p_in_cam).squaredNorm();
        const double dof = 3.0 * problem.obs.size() - 6.0 - 3.0 * problem.num_slots();
        *t = Eigen::Vector3d(0.0, 0.0, std::max(sq / dof, theta0(2)));
        return true;
      };
      // The fitted levels unless equal weights predict held-out samples better by more than
      // the samples resolve: a paired 5-fold comparison, equal weights chosen when the fitted
      // weighting's per-sample squared prediction error is higher by more than
      // noise_weighting_z standard errors (each fit from the same start).
      const double weighting_z = fp.noise_weighting_z;
      // Each candidate starts from the fit under the configured levels (kept, not refitted).
      const Pose x_start = x;
      const Problem problem_start = problem;
      const FitResult fit_start = fit;
      std::map<std::string, std::map<std::size_t, double>> per_sample;
      std::map<std::string, Eigen::Vector3d> theta_of;
      for (const std::string kind : {"fitted", "isotropic"}) {
        x = x_start;
        problem = problem_start;
        fit = fit_start;
        Eigen::Vector3d t = theta;
        if (!levels(kind, &t)) continue;
        theta_of[kind] = t;
        use(t);
        const double e =
            InnerPredictionError(samples, accepted_indices(), x_start, model, &per_sample[kind]);
        nm.candidates.emplace_back(kind, e);
      }
      if (nm.candidates.empty()) {
        result.status = SolveStatus::kDegenerate;
        result.message = fit.message;
        return result;
      }
      std::string best = nm.candidates.front().first;
      nm.weighting_threshold = nm.shared_error_detected ? 0.0 : weighting_z;
      if (nm.candidates.size() == 2) {
        nm.weighting_z = PairedZ(per_sample["isotropic"], per_sample["fitted"]);
        if (!std::isfinite(nm.candidates[0].second) || nm.weighting_z > nm.weighting_threshold)
          best = nm.candidates[1].first;
      }
      nm.weighting = best;
      // Re-admit, under the chosen weighting, samples the rejected proportions removed; remove none:
      // the per-point levels fitted here leave out any error shared by a sample's points (one
      // depth frame, one PnP pose), and a screening under them removed good samples of the
      // bundled simulation (3 of 20), whose points come from noisy board poses. When a sample
      // comes back, the chosen weighting's levels are fitted again at the new residuals.
      Eigen::Vector3d theta = theta_of[best];
      use(theta);
      x = x_start;
      const std::size_t rounds_before = result.screening.size();
      bool ok = refit() && screen(false);
      bool readmitted = false;
      for (std::size_t r = rounds_before; r < result.screening.size(); ++r)
        readmitted = readmitted || !result.screening[r].readmitted.empty();
      if (ok && readmitted) {
        ok = levels(best, &theta);
        if (ok) {
          use(theta);
          ok = refit();
        }
      }
      if (!ok) {
        result.status = fit.status;
        result.message = fit.message;
        return result;
      }
      std::ostringstream os;
      os.precision(3);
      os << "the configured noise proportions do not fit the residuals (likelihood ratio "
         << nm.lr_statistic << " > " << nm.threshold << ", 2 dof); 5-fold prediction error:";
      for (const auto& [kind, e] : nm.candidates) os << " " << kind << " " << 1e3 * e << " mm";
      os << " (fitted worse by " << nm.weighting_z << " standard errors, paired; equal weights above "
         << nm.weighting_threshold;
      if (nm.shared_error_tested)
        os << (nm.shared_error_detected ? ": " : ", ") << "an error shared by a sample's points "
           << (nm.shared_error_detected ? "detected" : "not detected") << ", " << nm.shared_error_statistic
           << (nm.shared_error_detected ? " > " : " <= ") << nm.shared_error_threshold << ", "
           << nm.shared_error_dof << " dof";
      os << ")";
      os << "; " << best << ", levels " << DescribeLevels(theta);
      nm.message = os.str();
      model_note = ", " + best + " noise weighting (" + DescribeLevels(theta) + ")";
    } else if (nm.tested) {
      std::ostringstream os;
      os.precision(3);
      os << "the configured noise proportions fit the residuals (likelihood ratio "
         << nm.lr_statistic << " <= " << nm.threshold << ", 2 dof; common scale "
         << nm.configured_scale << ")";
      nm.message = os.str();
    }
  }
  const std::vector<std::size_t> accepted = accepted_indices();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (in[i]) continue;
    std::string reason = "chi-square screening";
    for (const ScreeningIteration& r : result.screening)
      for (const RejectedSample& rej : r.removed)
        if (rej.id == samples[i].id) reason = rej.reason;
    result.rejected.push_back({samples[i].id, reason});
  }
  result.iterations = total_iterations;
  result.elapsed_s = SecondsSince(start);
  FinishFixedPointResult(samples, accepted, x, fit.status,
                         "closed-loop: " + std::to_string(accepted.size()) + " of " +
                             std::to_string(samples.size()) + " samples, weighted LM on SO(3)" +
                             model_note,
                         options, &result);
  if (result.usable())
    FillUncertainty(problem, fit, "x the noise model", 1.0, &result, fp.shared_sample_error);
  return result;
}

}  // namespace handeye
