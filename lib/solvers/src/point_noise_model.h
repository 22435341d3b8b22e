// Closed-loop's point noise model against the residuals (internal to lib/solvers;
// docs/METHOD_YANG2025.md section 11): the three variance components of PointCovarianceInCam
// (depth, pixel, isotropic) fitted to the residuals of a fit by maximum likelihood, and the
// likelihood-ratio test of the configured proportions.
#pragma once

#include <Eigen/Core>
#include <string>

#include "handeye/solvers/fixed_point_options.h"
#include "point_problem.h"

namespace handeye::point_problem {

// The configured levels squared (depth at 1 m, pixel, isotropic floor): the variance components.
Eigen::Vector3d ConfiguredTheta(const FixedPointOptions& fp);

// Fits the levels at the fit's residuals and tests the configured proportions against them;
// `theta_fitted` gets the leverage-corrected fitted levels squared (when tested).
NoiseLevelTest CheckNoiseModel(const Problem& problem, const FitResult& fit,
                                     const FixedPointOptions& fp, Eigen::Vector3d* theta_fitted);

// The leverage-corrected levels alone at the fit's residuals, from `start` (the levels of the last
// fit, near the answer): what CheckNoiseModel fits, without the uncorrected maximum-likelihood fit
// and the likelihood ratio, which only the test needs.
Eigen::Vector3d RefitNoiseLevels(const Problem& problem, const FitResult& fit,
                                 const FixedPointOptions& fp, const Eigen::Vector3d& start);

// "depth 2.5 mm at 1 m, pixel 0.3 px, isotropic 0.001 mm" for squared levels.
std::string DescribeLevels(const Eigen::Vector3d& theta);

}  // namespace handeye::point_problem
