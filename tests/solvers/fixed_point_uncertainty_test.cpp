// The reported 1-sigma of the fixed-point methods (the covariance of X and of P_B from the
// Jacobian at the optimum, the noise level from the residuals) against the empirical spread of
// their errors over seeded Monte Carlo trials of the seed 000 scenario without outliers (depth
// 0.5 % at 0.5 m, 0.3 px, 20 samples, corner 0). The ratios are printed and recorded;
// docs/METHOD_YANG2025.md quotes them with this command:
//   build/tests/solvers/test_solvers_fixed_point_uncertainty
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <random>

#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/rms_ratio.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Tolerance: the empirical RMS of T errors estimates the true RMS with a relative standard error of
// sqrt(Var(|e|^2)) / (2 E|e|^2 sqrt(T)); for a Gaussian error it is largest when one axis
// dominates (Var(e^2) = 2 sigma^4): 1 / sqrt(2 T) = 5 % at T = 200. The reported sigma itself varies
// from trial to trial, but it is averaged over the same T trials (its RMS error is smaller). 25 %
// is then five standard errors: a correct covariance passes, one off by 25 % fails.
constexpr int kTrials = 200;
constexpr double kTolerance = 0.25;

using Spread = test::RmsRatio;

// The fast smoke case of the Monte Carlo below: one scene, every method once. A Gaussian error
// exceeds 4 times its RMS (the reported 1-sigma is sqrt of the covariance's trace, the expected RMS
// error) with probability below P(z^2 > 16) = 6.3e-5 whatever the covariance's shape, so each of
// the nine errors stays within 4 reported sigmas unless the covariance is far too small.
TEST(FixedPointUncertainty, OneSceneIsWithinFourReportedSigmas) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options o;
  o.outlier_count = 0;
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
  const Eigen::Vector3d truth = scene.points_in_base.front().second;
  for (const std::string name : {"closed-loop", "yang2025", "method-b"}) {
    SCOPED_TRACE("method=" + name);
    const HandEyeResult r = FindMethod(name)->solve_points(scene.train, {});
    ASSERT_TRUE(r.usable()) << r.message;
    ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
    ASSERT_TRUE(r.fixed_point.has_value());
    ASSERT_EQ(r.fixed_point->point_uncertainty.size(), 1u);
    const PointUncertainty& p = r.fixed_point->point_uncertainty.front();
    ASSERT_EQ(p.point_id, 0);
    ASSERT_TRUE(std::isfinite(p.sigma_m) && p.sigma_m > 0.0);
    EXPECT_LT((p.p_in_world_m - truth).norm(), 4.0 * p.sigma_m);
    EXPECT_LT(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg,
              4.0 * r.uncertainty.rotation_sigma_deg);
    EXPECT_LT(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam),
              4.0 * r.uncertainty.translation_sigma_m);
  }
}

TEST(FixedPointUncertainty, ReportedSigmaMatchesTheEmpiricalSpread) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options o;
  o.outlier_count = 0;
  const std::vector<std::string> methods = {"closed-loop", "yang2025", "method-b"};
  std::map<std::string, Spread> point, rotation, translation;
  for (int trial = 0; trial < kTrials; ++trial) {
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
    const Eigen::Vector3d truth = scene.points_in_base.front().second;
    for (const std::string& name : methods) {
      SCOPED_TRACE("method=" + name + " trial=" + std::to_string(trial));
      const HandEyeResult r = FindMethod(name)->solve_points(scene.train, {});
      ASSERT_TRUE(r.usable()) << r.message;
      ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
      ASSERT_EQ(r.fixed_point->point_uncertainty.size(), 1u);
      const PointUncertainty& p = r.fixed_point->point_uncertainty.front();
      ASSERT_EQ(p.point_id, 0);
      ASSERT_TRUE(std::isfinite(p.sigma_m) && p.sigma_m > 0.0);
      point[name].Add((p.p_in_world_m - truth).norm(), p.sigma_m);
      rotation[name].Add(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg,
                         r.uncertainty.rotation_sigma_deg);
      translation[name].Add(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam),
                            r.uncertainty.translation_sigma_m);
    }
  }
  for (const std::string& name : methods) {
    char line[256];
    std::snprintf(line, sizeof(line),
                  "%-12s reported / empirical RMS: P_B %.3f (empirical %.3f mm), rotation %.3f "
                  "(%.4f deg), translation %.3f (%.3f mm)\n",
                  name.c_str(), point[name].Ratio(), 1e3 * std::sqrt(point[name].err_sq / kTrials),
                  rotation[name].Ratio(), std::sqrt(rotation[name].err_sq / kTrials),
                  translation[name].Ratio(), 1e3 * std::sqrt(translation[name].err_sq / kTrials));
    std::printf("%s", line);
    RecordProperty(name + "_ratios", line);
  }
  for (const std::string& name : methods) {
    SCOPED_TRACE(name);
    EXPECT_NEAR(point[name].Ratio(), 1.0, kTolerance);
    EXPECT_NEAR(rotation[name].Ratio(), 1.0, kTolerance);
    EXPECT_NEAR(translation[name].Ratio(), 1.0, kTolerance);
  }
}

}  // namespace
}  // namespace handeye
