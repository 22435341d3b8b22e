// The two per-sample diagnostics of closed-loop (internal to lib/solvers;
// docs/METHOD_YANG2025.md sections 3 and 11): the leave-one-out chi-square of a sample from the
// fit alone, and the inner 5-fold prediction error that chooses a noise weighting.
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/types.h"
#include "point_problem.h"

namespace handeye::point_problem {

// Predictive chi-square of sample i against the fit without it (in_fit) or against the fit
// (not in it), by deletion diagnostics on `fit` (no refit); dof = 3 per point used. False when the
// fit without the sample does not determine X (the sample cannot be tested).
bool DeletionChiSquare(const std::vector<FixedPointSample>& samples, std::size_t i, bool in_fit,
                       const Problem& fit_problem, const FitResult& fit,
                       const SolverOptions& options, double* stat, int* dof);

// 5-fold prediction error of the weighted fit (no screening) on the samples `indices`, from
// `start`: the mean distance of every held-out point to the mean training prediction of its point
// id (infinity when a fold does not determine X) and, per held-out sample, the mean squared
// distance of its points.
double InnerPredictionError(const std::vector<FixedPointSample>& samples,
                            const std::vector<std::size_t>& indices, const Pose& start,
                            const SolverOptions& model, std::map<std::size_t, double>* per_sample);

}  // namespace handeye::point_problem
