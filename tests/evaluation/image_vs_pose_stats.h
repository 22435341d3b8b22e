// Statistics shared by the image-vs-pose-level tests: errors of X per trial, their RMS, and the
// standard error of a ratio of two RMS values.
//
// The errors of X (rotation vector in deg, translation in mm) are Gaussian with some covariance S;
// the RMS over K trials of |e| then has a relative standard error 1/sqrt(2 K d), with
// d = (tr S)^2 / tr(S^2) the effective degrees of freedom per trial (Satterthwaite: 3 for an
// isotropic error, 1 when one direction dominates). The ratio of two independent RMS values of K
// and M trials has a relative standard error sqrt(1/(2 K d) + 1/(2 M d)).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/test/budget.h"

namespace handeye::test {

struct XErrors {
  std::vector<Eigen::Vector3d> rot_deg, trans_mm;
  void Add(const Pose& x, const Pose& truth) {
    rot_deg.push_back((180.0 / M_PI) * LogSO3(x.linear() * truth.linear().transpose()));
    trans_mm.push_back(1e3 * (x.translation() - truth.translation()));
  }
};

inline double Rms(const std::vector<Eigen::Vector3d>& e) {
  double ss = 0;
  for (const auto& v : e) ss += v.squaredNorm();
  return std::sqrt(ss / static_cast<double>(e.size()));
}

// (tr S)^2 / tr(S^2) of the second-moment matrix S of the errors.
inline double EffectiveDof(const std::vector<Eigen::Vector3d>& e) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const auto& v : e) s += v * v.transpose();
  s /= static_cast<double>(e.size());
  return s.trace() * s.trace() / (s * s).trace();
}

// Relative standard error of Rms(a) / Rms(b), d measured on the larger set b.
inline double RatioStandardError(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  const double d = EffectiveDof(b);
  return std::sqrt(1.0 / (2.0 * a.size() * d) + 1.0 / (2.0 * b.size() * d));
}

// The agreement bound on |image / pose - 1|. Normal build: 20 %, with the tests asserting the
// standard error of the ratio below 8 %, so the bound is at least 2.5 standard errors. Under the
// sanitizers (test/budget.h) a fifth of the trials run, the standard error is larger, and the
// bound is 2.5 standard errors of what ran (never below 20 %): the same test, at the power that
// the trial count gives.
inline double AgreementBound(double ratio_standard_error) {
  return kSanitized ? std::max(0.2, 2.5 * ratio_standard_error) : 0.2;
}

// Effective noise per view: the RMS of the measured errors of each view (pixel error per axis, or
// depth error over the model sigma), pooled over the corners and trials of that view. The corner
// noise of the renders differs between views (foreshortening, square size in pixels: 0.027-0.037 px
// across the plain scene's views at 8 DN), so the pose level draws each view's noise at that
// view's sigma; a single pooled sigma overstates the noise of the quieter views.
struct ViewNoise {
  std::vector<double> ss;
  std::vector<long> n;
  explicit ViewNoise(std::size_t views) : ss(views, 0.0), n(views, 0) {}
  void Add(std::size_t view, double squared_error, long count) {
    ss[view] += squared_error;
    n[view] += count;
  }
  double Sigma(std::size_t view) const { return std::sqrt(ss[view] / static_cast<double>(n[view])); }
  double Pooled() const {
    double a = 0, b = 0;
    for (std::size_t v = 0; v < ss.size(); ++v) {
      a += ss[v];
      b += static_cast<double>(n[v]);
    }
    return std::sqrt(a / b);
  }
  double Min() const {
    double m = 1e300;
    for (std::size_t v = 0; v < ss.size(); ++v) m = std::min(m, Sigma(v));
    return m;
  }
  double Max() const {
    double m = 0;
    for (std::size_t v = 0; v < ss.size(); ++v) m = std::max(m, Sigma(v));
    return m;
  }
};

}  // namespace handeye::test
