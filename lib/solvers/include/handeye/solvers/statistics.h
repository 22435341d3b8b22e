// Small statistics shared by the solvers and the evaluation: chi-square quantiles, the median,
// the robust scale (1.4826 MAD) and a paired z-test of two per-sample error lists.
#pragma once

#include <cstddef>
#include <map>
#include <vector>

namespace handeye {

// Upper quantile of the chi-square distribution: x with P(chi2_dof > x) = tail_probability.
double ChiSquareQuantile(int dof, double tail_probability);

// The median of `values` (the upper middle element for an even count); 0 for none.
double Median(std::vector<double> values);

// 1.4826 times the median absolute deviation from `median`: the standard deviation of a normal
// sample, robust to outliers (Iglewicz and Hoaglin).
double RobustSigma(const std::vector<double>& values, double median);

// Paired comparison of two per-sample error lists keyed by sample: (mean over the samples in both
// of b - a) / its standard error; positive when b is larger. 0 when fewer than 3 are shared or the
// differences do not vary.
double PairedZ(const std::map<std::size_t, double>& a, const std::map<std::size_t, double>& b);

}  // namespace handeye
