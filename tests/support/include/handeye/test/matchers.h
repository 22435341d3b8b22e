// Shared test helpers. IsNearPose uses the geodesic angle and an absolute translation tolerance, and
// `!(err <= tol)` so that NaN fails; on failure it prints both poses (CM Rigid3dNear).
#pragma once

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "handeye/geometry/pose.h"

namespace handeye::test {

inline std::string PoseString(const Pose& p) {
  std::ostringstream os;
  os.precision(12);
  os << "t=[" << p.translation().transpose() << "] m, rotvec=[" << LogSO3(p.linear()).transpose()
     << "] rad";
  return os.str();
}

inline ::testing::AssertionResult IsNearPose(const Pose& actual, const Pose& expected,
                                             double rot_tol_rad, double trans_tol_m) {
  const double rot_err = RotationDistanceRad(actual, expected);
  const double trans_err = TranslationDistanceM(actual, expected);
  if (!(rot_err <= rot_tol_rad) || !(trans_err <= trans_tol_m)) {
    return ::testing::AssertionFailure()
           << "rotation error " << rot_err << " rad (tol " << rot_tol_rad << "), translation error "
           << trans_err << " m (tol " << trans_tol_m << ")\n  actual:   " << PoseString(actual)
           << "\n  expected: " << PoseString(expected);
  }
  return ::testing::AssertionSuccess();
}

}  // namespace handeye::test
