#include "handeye/solvers/statistics.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

namespace handeye {

double ChiSquareQuantile(int dof, double tail_probability) {
  const boost::math::chi_squared_distribution<double> chi2(dof);
  return boost::math::quantile(boost::math::complement(chi2, tail_probability));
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
