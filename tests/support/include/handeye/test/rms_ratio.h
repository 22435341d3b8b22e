// Reported 1-sigma against the empirical spread over Monte Carlo trials: accumulates, per trial, the
// error of an estimate and the 1-sigma the method reported for it, and gives the RMS reported sigma
// over the RMS error (1 when the reported uncertainty is right).
#pragma once

#include <cmath>

namespace handeye::test {

struct RmsRatio {
  double err_sq = 0.0, sigma_sq = 0.0;
  int n = 0;
  void Add(double err, double sigma) {
    err_sq += err * err;
    sigma_sq += sigma * sigma;
    ++n;
  }
  double Ratio() const { return std::sqrt(sigma_sq / err_sq); }
  double RmsError() const { return std::sqrt(err_sq / n); }
};

}  // namespace handeye::test
