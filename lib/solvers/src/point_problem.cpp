#include "point_problem.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/validate.h"

namespace handeye::point_problem {
namespace {

// Normal equations in the block form of the problem (X block 6x6, P blocks 3x3, coupling 6x3).
struct Normal {
  Eigen::Matrix<double, 6, 6> hxx = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> gx = Eigen::Matrix<double, 6, 1>::Zero();
  std::vector<Eigen::Matrix<double, 6, 3>> hxp;
  std::vector<Eigen::Matrix3d> hpp;
  std::vector<Eigen::Vector3d> gp;
  double cost = 0.0;
};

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

void FillInformation(const Normal& n, FitResult* fit) {
  fit->schur = Schur(n, 0.0, &fit->hpp_inv);
  fit->hpp = n.hpp;
  fit->hxp = n.hxp;
}

// One accepted or rejected damped step of Fit: the trial state from x, its cost, and whether the
// step is below the convergence tolerances.
struct Trial {
  State state;
  double cost = 0.0;
  double step_norm = 0.0;
};

Trial DampedStep(const Problem& problem, const State& x, const Normal& n, double lambda) {
  std::vector<Eigen::Matrix3d> hpp_inv;
  const Eigen::Matrix<double, 6, 6> s = Schur(n, lambda, &hpp_inv);
  Eigen::Matrix<double, 6, 1> rhs = -n.gx;
  for (std::size_t k = 0; k < hpp_inv.size(); ++k) rhs += n.hxp[k] * hpp_inv[k] * n.gp[k];
  const Eigen::Matrix<double, 6, 1> dx = s.ldlt().solve(rhs);
  Trial t;
  t.state = x;
  t.state.rotation = x.rotation * ExpSO3(dx.head<3>());
  t.state.translation = x.translation + dx.tail<3>();
  double step_sq = dx.squaredNorm();
  for (std::size_t k = 0; k < hpp_inv.size(); ++k) {
    const Eigen::Vector3d dp = hpp_inv[k] * (-n.gp[k] - n.hxp[k].transpose() * dx);
    t.state.points[k] += dp;
    step_sq += dp.squaredNorm();
  }
  t.step_norm = std::sqrt(step_sq);
  t.cost = dx.allFinite() ? Cost(problem, t.state) : std::numeric_limits<double>::infinity();
  return t;
}

}  // namespace

std::vector<std::size_t> AllIndices(std::size_t n) {
  std::vector<std::size_t> indices(n);
  for (std::size_t i = 0; i < n; ++i) indices[i] = i;
  return indices;
}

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

Problem BuildProblem(const std::vector<FixedPointSample>& samples,
                     const std::vector<std::size_t>& indices, const SolverOptions& options,
                     Weighting weighting) {
  Problem problem;
  problem.slots = SharedPointSlots(samples, indices);
  for (std::size_t i : indices)
    for (const PointObservation& p : samples[i].points) {
      const auto it = problem.slots.find(p.point_id);
      if (it != problem.slots.end())
        problem.obs.push_back(
            MakeObservation(samples[i], i, it->second, p.p_in_cam, options, weighting));
    }
  return problem;
}

bool DeterminesX(const Eigen::Matrix<double, 6, 6>& s) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(s);
  return eig.eigenvalues()(0) > 1e-14 * eig.eigenvalues()(5);
}

FitResult Fit(const Problem& problem, State x, const FixedPointOptions& options) {
  FitResult fit;
  double lambda = 1e-6;
  Normal n = BuildNormal(problem, x);
  for (int it = 0; it < options.max_lm_iterations; ++it) {
    fit.iterations = it + 1;
    bool accepted = false;
    bool converged = false;
    for (int tries = 0; tries < 30 && !accepted; ++tries) {
      Trial trial = DampedStep(problem, x, n, lambda);
      const double scale_sq = x.translation.squaredNorm() + 1.0;
      if (trial.cost <= n.cost) {
        accepted = true;
        converged = trial.step_norm <= options.lm_step_tolerance * std::sqrt(scale_sq) ||
                    n.cost - trial.cost <= 1e-15 * n.cost;
        x = std::move(trial.state);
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

Eigen::Vector3d FirstPointInWorld(const FixedPointSample& s, const Pose& hand_from_cam,
                                  Setup setup) {
  return WorldFromHand(s, setup) * (hand_from_cam * s.points.front().p_in_cam);
}

}  // namespace handeye::point_problem
