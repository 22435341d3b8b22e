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
#include <cmath>
#include <vector>

#include "handeye/geometry/pose.h"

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

}  // namespace handeye::test
