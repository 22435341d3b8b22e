// The two per-sample diagnostics of closed-loop (internal to lib/solvers;
// docs/METHOD_YANG2025.md sections 3 and 11): the leave-one-out chi-square of a sample from the
// fit alone, and the inner 5-fold prediction error that chooses a noise weighting.
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/types.h"
#include "point_problem.h"

namespace handeye::point_problem {

// Predictive chi-square of sample i against the fit without it (in_fit) or against the fit
// (not in it), by deletion diagnostics on `fit` (no refit); dof = 3 per point used. False when the
// fit without the sample does not determine X (the sample cannot be tested). With `point_stats`,
// also every point's own statistic (PointChiSquare, in or out of the fit as the sample is), by
// index in samples[i].points, -1 for a point that cannot be tested; the sample's statistic is the
// same with or without it. With `skip` (by index in samples[i].points), the statistic of the
// sample's other points only, the skipped ones staying in the fit.
bool DeletionChiSquare(const std::vector<FixedPointSample>& samples, std::size_t i, bool in_fit,
                       const Problem& fit_problem, const FitResult& fit,
                       const SolverOptions& options, double* stat, int* dof,
                       std::vector<double>* point_stats = nullptr,
                       const std::vector<bool>* skip = nullptr);

// Deletion chi-square of one observation (3 dof), from its whitened residual e and Jacobian
// (j_x, j_p) at the fit and the fit's block-arrow inverse: e^T (I - h)^-1 e in the fit (against
// the fit without it), e^T (I + h)^-1 e out of it (against the fit), h = J H^-1 J^T its leverage.
// -1 when (I -+ h) is not positive definite (the fit without it does not determine its point).
double PointChiSquare(const Eigen::Vector3d& e, const Eigen::Matrix<double, 3, 6>& j_x,
                      const Eigen::Matrix3d& j_p, int slot, const FitResult& fit, bool in_fit);

// PointChiSquare of point p of sample i, not in the fit, against the fit: -1 when its point id
// has no slot in the fit.
double OutOfFitPointChiSquare(const FixedPointSample& sample, std::size_t i,
                              const PointObservation& p, const Problem& fit_problem,
                              const FitResult& fit, const SolverOptions& options);

// 5-fold prediction error of the weighted fit (no screening) on the samples `indices`, from
// `start`: the mean distance of every held-out point to the mean training prediction of its point
// id (infinity when a fold does not determine X) and, per held-out sample, the mean squared
// distance of its points.
double InnerPredictionError(const std::vector<FixedPointSample>& samples,
                            const std::vector<std::size_t>& indices, const Pose& start,
                            const SolverOptions& model, std::map<std::size_t, double>* per_sample);

}  // namespace handeye::point_problem
