// The 1-sigma of the fixed-point methods (internal to lib/solvers; docs/METHOD_YANG2025.md,
// "Uncertainty" and section 9): of X and of every P_B, from a fit of the point problem.
#pragma once

#include <string>

#include "handeye/solvers/types.h"
#include "point_problem.h"

namespace handeye::point_problem {

// The covariance sigma^2 H^-1 at the optimum, H = J^T J of the problem's (whitened) residuals,
// with the noise level estimated from the residuals; with `shared_sample_error` the exact
// covariance under a per-point noise plus an offset shared by a sample's points (both estimated).
// `unit_scale` turns sigma into `unit` (1e3 and "mm" for the unweighted problem in metres; 1 for
// the ratio of the residuals to the noise model). Fills result->uncertainty and
// result->fixed_point->point_uncertainty.
void FillUncertainty(const Problem& problem, const FitResult& fit, const std::string& unit,
                     double unit_scale, HandEyeResult* result, bool shared_sample_error = false);

}  // namespace handeye::point_problem
