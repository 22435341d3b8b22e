#include "handeye/solvers/method_a.h"

#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

struct Motion {
  Pose a;  // hand_j^-1 hand_i
  Pose b;  // C_j C_i^-1
};

// LM over (w, t) with R_X = R0 Exp(w): rotation residual vec(R_A R_X - R_X R_B), translation
// residual R_A t_X + t_A - R_X t_B - t_X.
struct AxxbFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  const std::vector<Motion>* motions = nullptr;
  Eigen::Matrix3d r0 = Eigen::Matrix3d::Identity();
  int inputs() const { return 6; }
  int values() const { return 12 * static_cast<int>(motions->size()); }
  int operator()(const Eigen::VectorXd& h, Eigen::VectorXd& f) const {
    const Eigen::Matrix3d r = r0 * ExpSO3(h.head<3>());
    const Eigen::Vector3d t = h.tail<3>();
    for (std::size_t k = 0; k < motions->size(); ++k) {
      const Motion& m = (*motions)[k];
      const Eigen::Matrix3d e = m.a.linear() * r - r * m.b.linear();
      f.segment<9>(12 * k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(e.data());
      f.segment<3>(12 * k + 9) = m.a.linear() * t + m.a.translation() - r * m.b.translation() - t;
    }
    return 0;
  }
};

}  // namespace

HandEyeResult SolveMethodA(const std::vector<FixedPointSample>& samples,
                           const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  HandEyeResult result;
  if (!BeginResult("method-a", CheckPointSamples(samples, options), options.setup, &result)) return result;
  for (const FixedPointSample& s : samples) {
    if (!s.cam_from_target) {
      result.status = SolveStatus::kInvalidInput;
      result.message = "sample " + s.id +
                       ": method-a needs the target pose cam_from_target (pose_cPo file or image "
                       "with intrinsics)";
      return result;
    }
  }
  std::vector<Motion> motions;
  for (std::size_t i = 0; i < samples.size(); ++i)
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      const Pose hi = WorldFromHand(samples[i], options.setup);
      const Pose hj = WorldFromHand(samples[j], options.setup);
      motions.push_back(
          {hj.inverse() * hi, *samples[j].cam_from_target * samples[i].cam_from_target->inverse()});
    }
  // Kronecker form: (I3 (x) R_A - R_B^T (x) I3) vec(R_X) = 0, vec column-major.
  Eigen::MatrixXd k(9 * motions.size(), 9);
  for (std::size_t m = 0; m < motions.size(); ++m) {
    const Eigen::Matrix3d ra = motions[m].a.linear();
    const Eigen::Matrix3d rb = motions[m].b.linear();
    Eigen::Matrix<double, 9, 9> block = Eigen::Matrix<double, 9, 9>::Zero();
    for (int c = 0; c < 3; ++c) {
      block.block<3, 3>(3 * c, 3 * c) += ra;
      for (int d = 0; d < 3; ++d)
        block.block<3, 3>(3 * c, 3 * d) -= rb(d, c) * Eigen::Matrix3d::Identity();  // R_B^T (x) I3
    }
    k.middleRows<9>(9 * m) = block;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(k, Eigen::ComputeThinV);
  const Eigen::VectorXd v = svd.matrixV().col(8);
  Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix3d>(v.data());
  const double det = r.determinant();
  if (!(std::abs(det) > 1e-12)) {
    result.status = SolveStatus::kDegenerate;
    result.message =
        "method-a: the Kronecker system has no rank-8 null space (too little rotation)";
    return result;
  }
  r /= std::copysign(std::cbrt(std::abs(det)), det);
  r = ProjectToSO3(r);
  Eigen::MatrixXd a(3 * motions.size(), 3);
  Eigen::VectorXd b(3 * motions.size());
  for (std::size_t m = 0; m < motions.size(); ++m) {
    a.middleRows<3>(3 * m) = motions[m].a.linear() - Eigen::Matrix3d::Identity();
    b.segment<3>(3 * m) = r * motions[m].b.translation() - motions[m].a.translation();
  }
  const Eigen::Vector3d t = a.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);

  AxxbFunctor f;
  f.motions = &motions;
  f.r0 = r;
  Eigen::VectorXd h(6);
  h << 0, 0, 0, t;
  Eigen::NumericalDiff<AxxbFunctor> numeric(f);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<AxxbFunctor>> lm(numeric);
  lm.parameters.maxfev = 200 * options.fixed_point->max_lm_iterations;
  lm.parameters.xtol = options.fixed_point->lm_step_tolerance;
  lm.parameters.ftol = 1e-16;
  const auto status = lm.minimize(h);
  const Pose x = MakePose(r * ExpSO3(h.head<3>()), h.tail<3>());
  result.iterations = static_cast<int>(lm.iter);
  std::vector<std::size_t> accepted(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) accepted[i] = i;
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const SolveStatus s = status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation
                            ? SolveStatus::kMaxIterations
                            : SolveStatus::kConverged;
  FinishFixedPointResult(samples, accepted, x, s,
                         "method-a: Kronecker least squares + LM over " +
                             std::to_string(motions.size()) + " pose pairs",
                         options, &result);
  return result;
}

}  // namespace handeye
