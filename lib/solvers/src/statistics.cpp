#include "handeye/solvers/statistics.h"

#include <algorithm>
#include <cmath>

namespace handeye {

double ChiSquareQuantile(int dof, double tail_probability) {
  // Regularised lower incomplete gamma P(a, x) by its series (converges for every x > 0).
  const double a = 0.5 * dof;
  auto cdf = [a](double x) {
    const double half = 0.5 * x;
    if (half <= 0.0) return 0.0;
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= half / (a + n);
      sum += term;
      if (term < sum * 1e-16) break;
    }
    return std::exp(a * std::log(half) - half - std::lgamma(a)) * sum;
  };
  double lo = 0.0, hi = std::max(10.0, 4.0 * dof);
  while (1.0 - cdf(hi) > tail_probability) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (1.0 - cdf(mid) > tail_probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double RobustSigma(const std::vector<double>& values, double median) {
  std::vector<double> dev;
  dev.reserve(values.size());
  for (double v : values) dev.push_back(std::abs(v - median));
  return 1.4826 * Median(dev);
}

double PairedZ(const std::map<std::size_t, double>& a, const std::map<std::size_t, double>& b) {
  std::vector<double> d;
  for (const auto& [i, v] : a) {
    const auto it = b.find(i);
    if (it != b.end()) d.push_back(it->second - v);
  }
  if (d.size() < 3) return 0.0;
  double m = 0.0;
  for (double v : d) m += v;
  m /= static_cast<double>(d.size());
  double var = 0.0;
  for (double v : d) var += (v - m) * (v - m);
  var /= static_cast<double>(d.size() - 1);
  const double se = std::sqrt(var / static_cast<double>(d.size()));
  return se > 0.0 ? m / se : 0.0;
}

}  // namespace handeye
