// Cramer-Rao bound of the fixed-point model: it scales linearly with the noise, shrinks like
// 1/sqrt(n) with more samples and with more corners, is singular without rotation, and a weighted
// ML fit (closed-loop) reaches it on outlier-free data (tests/solvers/fixed_point_monte_carlo_test
// does it with outliers).
#include "handeye/evaluation/crb.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/sim/yang2025.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/test/seed.h"

namespace handeye::evaluation {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

sim::Yang2025Scene Scene(std::mt19937_64& rng, int n, std::vector<int> ids = {0}) {
  sim::Yang2025Options o;
  o.train_samples = n;
  o.test_samples = 0;
  o.outlier_count = 0;
  o.point_ids = std::move(ids);
  return sim::SynthesizeYang2025(o, rng);
}

TEST(FixedPointCrb, ScalesWithNoiseAndSampleCount) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = Scene(rng, 20);
  SolverOptions o;
  const FixedPointCrb base = FixedPointCramerRao(scene.train_true, scene.flange_from_cam, o);
  ASSERT_TRUE(base.ok) << base.message;
  // The reference simulation of DESIGN.md section 8: about 0.10 deg and 0.5-0.7 mm.
  EXPECT_GT(base.rotation_rms_deg, 0.05);
  EXPECT_LT(base.rotation_rms_deg, 0.2);
  EXPECT_GT(base.translation_rms_m, 0.0003);
  EXPECT_LT(base.translation_rms_m, 0.001);
  SolverOptions twice = o;
  twice.fixed_point->depth_sigma_at_1m_m *= 2;
  twice.fixed_point->pixel_sigma_px *= 2;
  twice.fixed_point->sigma_floor_m *= 2;
  const FixedPointCrb doubled = FixedPointCramerRao(scene.train_true, scene.flange_from_cam, twice);
  EXPECT_NEAR(doubled.rotation_rms_deg / base.rotation_rms_deg, 2.0, 1e-6);
  EXPECT_NEAR(doubled.translation_rms_m / base.translation_rms_m, 2.0, 1e-6);
  // Four times the samples from the same stations: about half the bound.
  const sim::Yang2025Scene big = Scene(rng, 80);
  const FixedPointCrb more = FixedPointCramerRao(big.train_true, big.flange_from_cam, o);
  EXPECT_NEAR(more.rotation_rms_deg / base.rotation_rms_deg, 0.5, 0.15);
  // Every corner: far more information than the single point.
  const sim::Yang2025Scene all = Scene(rng, 20, sim::AllCornerIds(sim::Yang2025Board()));
  const FixedPointCrb corners = FixedPointCramerRao(all.train_true, all.flange_from_cam, o);
  EXPECT_LT(corners.rotation_rms_deg, 0.3 * base.rotation_rms_deg);
}

TEST(FixedPointCrb, SingularWithoutRotation) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Scene scene = Scene(rng, 10);
  for (FixedPointSample& s : scene.train_true)
    s.base_from_flange.linear() = scene.train_true[0].base_from_flange.linear();
  const FixedPointCrb crb = FixedPointCramerRao(scene.train_true, scene.flange_from_cam, {});
  EXPECT_FALSE(crb.ok);
  EXPECT_NE(crb.message.find("singular"), std::string::npos);
}

TEST(FixedPointCrb, WeightedFitReachesTheBoundWithoutOutliers) {
  // 100 trials; measured (2026-12-13, this seed): closed-loop at 0.92 times the bound in rotation
  // and 1.02 in translation. Asserted: within [0.8, 1.2] (the RMS of 100 draws scatters by about
  // +-10 % at 2 sigma).
  std::mt19937_64 rng(test::TestSeed());
  double err_rot = 0, err_trans = 0, crb_rot = 0, crb_trans = 0;
  const int trials = 100;
  for (int t = 0; t < trials; ++t) {
    const sim::Yang2025Scene scene = Scene(rng, 20);
    const FixedPointCrb crb = FixedPointCramerRao(scene.train_true, scene.flange_from_cam, {});
    ASSERT_TRUE(crb.ok);
    const HandEyeResult r = SolveClosedLoop(scene.train);
    ASSERT_TRUE(r.usable()) << r.message;
    err_rot +=
        std::pow(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg, 2);
    err_trans += std::pow(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam), 2);
    crb_rot += crb.rotation_rms_deg * crb.rotation_rms_deg;
    crb_trans += crb.translation_rms_m * crb.translation_rms_m;
  }
  const double ratio_rot = std::sqrt(err_rot / crb_rot),
               ratio_trans = std::sqrt(err_trans / crb_trans);
  RecordProperty("ratio_rot", std::to_string(ratio_rot));
  RecordProperty("ratio_trans", std::to_string(ratio_trans));
  EXPECT_LT(ratio_rot, 1.2);
  EXPECT_LT(ratio_trans, 1.2);
  EXPECT_GT(ratio_rot, 0.8);
  EXPECT_GT(ratio_trans, 0.8);
}

}  // namespace
}  // namespace handeye::evaluation
