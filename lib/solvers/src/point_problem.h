// The shared least-squares problem of the fixed-point methods (internal to lib/solvers): the
// parameters X = (R, t) and one world point P_B(k) per point id, one whitened residual per
// observation, and its Levenberg-Marquardt on SO(3) x R^3 x R^(3K) with the points eliminated by
// the Schur complement (block-arrow normal equations). docs/METHOD_YANG2025.md.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/types.h"
#include "handeye/solvers/validate.h"

namespace handeye::point_problem {

inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

std::vector<std::size_t> AllIndices(std::size_t n);

// Point ids observed by at least two of the samples `indices`, each mapped to a parameter slot.
std::map<int, int> SharedPointSlots(const std::vector<FixedPointSample>& samples,
                                    const std::vector<std::size_t>& indices);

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

// Whether an observation is weighted by the noise model of FixedPointOptions (closed-loop) or
// not (whiten = I: the paper's eq. 25 cost in metres, for the uncertainty of yang2025 and
// method-b).
enum class Weighting { kNoiseModel, kUnweighted };

inline Observation MakeObservation(const FixedPointSample& s, std::size_t sample, int slot,
                                   const Eigen::Vector3d& p_in_cam, const SolverOptions& options,
                                   Weighting weighting = Weighting::kNoiseModel) {
  Observation o;
  o.sample = sample;
  o.slot = slot;
  o.p_in_cam = p_in_cam;
  if (weighting == Weighting::kNoiseModel) {
    const Eigen::Matrix3d sigma = PointCovarianceInCam(p_in_cam, *options.fixed_point);
    const Eigen::LLT<Eigen::Matrix3d> llt(sigma);
    o.whiten = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  }
  const Pose w = WorldFromHand(s, options.setup);
  o.world_from_hand_rotation = w.linear();
  o.world_from_hand_translation = w.translation();
  return o;
}

// Predicted point in the camera frame (the whitened residual is L^-1 (pred - p)).
inline Eigen::Vector3d Predict(const Observation& o, const State& x) {
  const Eigen::Vector3d in_hand =
      o.world_from_hand_rotation.transpose() * (x.points[o.slot] - o.world_from_hand_translation);
  return x.rotation.transpose() * (in_hand - x.translation);
}

// Jacobian of the whitened residual of one observation: d/d(omega, dt) (with R <- R Exp(omega),
// t <- t + dt) and d/dP.
inline void ObservationJacobian(const Observation& o, const State& x, const Eigen::Vector3d& pred,
                                Eigen::Matrix<double, 3, 6>* j_x, Eigen::Matrix3d* j_p) {
  j_x->leftCols<3>() = o.whiten * Skew(pred);
  j_x->rightCols<3>() = -o.whiten * x.rotation.transpose();
  *j_p = o.whiten * x.rotation.transpose() * o.world_from_hand_rotation.transpose();
}

struct Problem {
  std::vector<Observation> obs;
  std::map<int, int> slots;  // point id -> slot
  int num_slots() const { return static_cast<int>(slots.size()); }
};

Problem BuildProblem(const std::vector<FixedPointSample>& samples,
                     const std::vector<std::size_t>& indices, const SolverOptions& options,
                     Weighting weighting = Weighting::kNoiseModel);

// The fit of a problem and its information matrix at the end, in its block form: S the Schur
// complement of the point blocks (X block of the inverse: S^-1), and the point blocks Hpp, their
// inverses and Hxp.
struct FitResult {
  State state;
  SolveStatus status = SolveStatus::kConverged;
  std::string message;
  int iterations = 0;
  double cost = 0.0;
  Eigen::Matrix<double, 6, 6> schur = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> cov_xx = Eigen::Matrix<double, 6, 6>::Zero();  // S^-1
  std::vector<Eigen::Matrix3d> hpp;
  std::vector<Eigen::Matrix3d> hpp_inv;
  std::vector<Eigen::Matrix<double, 6, 3>> hxp;
};

// True when a 6x6 Schur complement determines X (positive definite, well conditioned).
bool DeterminesX(const Eigen::Matrix<double, 6, 6>& s);

// Levenberg-Marquardt on SO(3) x R^3 x R^(3K) with the P blocks eliminated by the Schur
// complement, from `x`. Uses FixedPointOptions::max_lm_iterations and lm_step_tolerance.
FitResult Fit(const Problem& problem, State x, const FixedPointOptions& options);

// Initial state for a problem from a hand-eye estimate: P_B(k) as the mean of the predictions.
State InitialState(const Problem& problem, const Pose& hand_from_cam);

Pose HandFromCam(const State& x);

// The information at a given estimate with no iteration (yang2025, method-b: their LM solves for
// X, the points are the means of eq. 23, which is the optimum of the unweighted problem for that
// X).
FitResult AtEstimate(const Problem& problem, const Pose& hand_from_cam);

// P_B of the first point of a sample under hand_from_cam.
Eigen::Vector3d FirstPointInWorld(const FixedPointSample& s, const Pose& hand_from_cam,
                                  Setup setup);

}  // namespace handeye::point_problem
