// The linear fixed-point solvers: seed 000's consecutive-difference system (eq. 9-15) and the
// order-free joint solve of closed-loop (docs/METHOD_YANG2025.md).
#include <Eigen/SVD>
#include <map>
#include <sstream>

#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/validate.h"
#include "point_problem.h"

namespace handeye {
namespace {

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

}  // namespace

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
  const std::map<int, int> slots = point_problem::SharedPointSlots(samples, indices);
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
          1.0 / std::sqrt(PointCovarianceInCam(p.p_in_cam, *options.fixed_point).trace() / 3.0);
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

}  // namespace handeye
