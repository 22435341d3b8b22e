// The error shared by the points of one sample (one depth frame, one robot pose) on top of the
// per-point noise (internal to lib/solvers; docs/METHOD_YANG2025.md sections 9 and 11): its
// estimate by the method of moments, and the test of the residuals' sample means for it.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "handeye/solvers/fixed_point_options.h"
#include "point_problem.h"

namespace handeye::point_problem {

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
SharedError SharedSampleError(const Problem& problem, const FitResult& fit);

// The observations of each sample, by sample index.
std::map<std::size_t, std::vector<std::size_t>> ObservationsBySample(const Problem& problem);

// B_k = Hxp_k Hpp_k^-1 per point slot, for the block-arrow inverse of the fit's normal matrix.
std::vector<Eigen::Matrix<double, 6, 3>> LeverageBlocks(const FitResult& fit);

// Whether the residuals' sample means hold an error shared by a sample's points beyond the
// per-point noise model of the fit: the statistic, its dof and its chi-square threshold at
// `false_alarm` (untouched when not testable).
void TestSharedError(const Problem& problem, const FitResult& fit, double false_alarm,
                     SharedErrorTest* c);

}  // namespace handeye::point_problem
