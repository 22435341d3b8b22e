// The 1-sigma of yang2025, method-b and closed-loop when the points of a sample share their error
// (docs/METHOD_YANG2025.md section 9): several corners per sample of the seed 000 scenario, each
// sample's points shifted by one random offset (what one PnP pose or one depth frame does to all its
// points), on top of the simulator's independent per-point noise. The shared-error covariance must
// cover the empirical spread; the iid formula sigma^2 (J^T J)^-1 must not (so the test shows the
// model matters); and without an offset the shared-error covariance must still match (it does not
// invent a shared error). closed-loop runs with its default noise handling (its levels are fitted
// when the offsets make the configured proportions fail; its per-point part is then in units of
// the fitted model). Ratios printed:
//   build/tests/solvers/test_solvers_fixed_point_shared_error
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/sim/random.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/budget.h"
#include "handeye/test/rms_ratio.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Tolerance. The empirical RMS of T errors estimates the true RMS with relative standard error at
// most 1 / sqrt(2 T) (test::RmsRelativeSe(T, 1): a Gaussian error dominated by one axis); the
// reported sigma varies from trial to trial (its Sigma_b rests on 3 (G - 2) = 54 between-sample
// dof, relative SE ~ 1 / sqrt(2 * 54) = 10 % per trial), but is averaged over the same T trials,
// so its part of the ratio's error is ~ 0.1 / sqrt(T), negligible. Three standard errors at
// T = 400: 3 / sqrt(800) = 10.6 %; the sanitizer build runs fewer trials and adds ExtraSlack.
constexpr int kFullTrials = 400;
constexpr double kZ = 3.0;

struct Ratios {
  std::map<std::string, test::RmsRatio> point, rotation, translation;
  // closed-loop's noise-model check (shared-error runs): trials, configured proportions rejected,
  // and an error shared by a sample's points detected (SharedErrorTest).
  int trials = 0, rejected = 0, shared_detected = 0;
};

double Tolerance(int trials) {
  return kZ * test::RmsRelativeSe(kFullTrials, 1) + test::ExtraSlack(trials, kFullTrials, 1, kZ);
}

void ExpectCovered(const Ratios& r, double tol) {
  for (const std::string name : {"yang2025", "method-b"}) {
    SCOPED_TRACE(name);
    EXPECT_NEAR(r.point.at(name).Ratio(), 1.0, tol);
    EXPECT_NEAR(r.rotation.at(name).Ratio(), 1.0, tol);
    EXPECT_NEAR(r.translation.at(name).Ratio(), 1.0, tol);
  }
}

// Runs `trials` trials of 20 samples with 8 corners each and a per-sample offset of
// `offset_sigma_m` per axis (camera frame), for the shared-error model and the iid one.
void RunTrials(int trials, double offset_sigma_m, std::mt19937_64& rng, Ratios* shared, Ratios* iid) {
  sim::Yang2025Options o;
  o.outlier_count = 0;
  o.point_ids = {0, 3, 7, 10, 77, 80, 84, 87};  // corners and edge points of the 11x8 inner grid
  for (int trial = 0; trial < trials; ++trial) {
    sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
    for (FixedPointSample& s : scene.train) {
      const Eigen::Vector3d offset = offset_sigma_m * sim::StandardNormal3(rng);
      for (PointObservation& p : s.points) p.p_in_cam += offset;
    }
    const Eigen::Vector3d truth = scene.points_in_base.front().second;
    for (const std::string name : {"yang2025", "method-b", "closed-loop"}) {
      for (bool model : {true, false}) {
        SCOPED_TRACE("method=" + name + " trial=" + std::to_string(trial));
        SolverOptions options;
        options.fixed_point->shared_sample_error = model;
        const HandEyeResult r = FindMethod(name)->solve_points(scene.train, options);
        ASSERT_TRUE(r.usable()) << r.message;
        ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
        EXPECT_EQ(r.uncertainty.message.find("errors shared within a sample") == 0, model)
            << r.uncertainty.message;
        ASSERT_EQ(r.fixed_point->point_uncertainty.size(), o.point_ids.size());
        const PointUncertainty& p = r.fixed_point->point_uncertainty.front();
        ASSERT_EQ(p.point_id, 0);
        Ratios* out = model ? shared : iid;
        if (model && name == "closed-loop") {
          ++out->trials;
          out->rejected += r.fixed_point->noise_levels.estimated;
          out->shared_detected += r.fixed_point->shared_error.detected;
        }
        out->point[name].Add((p.p_in_world_m - truth).norm(), p.sigma_m);
        out->rotation[name].Add(
            RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg,
            r.uncertainty.rotation_sigma_deg);
        out->translation[name].Add(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam),
                                   r.uncertainty.translation_sigma_m);
      }
    }
  }
}

void Print(const char* what, const Ratios& r) {
  for (const auto& [name, t] : r.translation)
    std::printf("%-26s %-9s reported / empirical RMS: P_B %.3f, rotation %.3f, translation %.3f\n",
                what, name.c_str(), r.point.at(name).Ratio(), r.rotation.at(name).Ratio(),
                t.Ratio());
}

// Runs the trials with a per-sample offset of `offset_m` (1-sigma per axis) and checks that the
// shared-error model covers the error; returns the iid formula's ratios for the caller's checks.
Ratios RunAndExpectCovered(double offset_m, const char* label, std::mt19937_64& rng, double* tol,
                           Ratios* shared) {
  const int trials = test::Trials(kFullTrials, 40);
  *tol = Tolerance(trials);
  Ratios iid;
  RunTrials(trials, offset_m, rng, shared, &iid);
  Print((std::string(label) + ", shared model").c_str(), *shared);
  std::printf("%-26s closed-loop: configured proportions rejected in %d of %d trials, a shared error "
              "detected in %d\n", label, shared->rejected, shared->trials, shared->shared_detected);
  Print((std::string(label) + ", iid model").c_str(), iid);
  ExpectCovered(*shared, *tol);
  return iid;
}

// closed-loop's weighted problem (docs/METHOD_YANG2025.md section 9.1): measured, not exact. With
// the 3 mm offset its ratios are 0.86-0.89 (recorded run), inside "within 25 %" but not
// the 10.6 % of the unweighted model; without an offset they are 1.25-1.51, conservative: the
// weighted estimator is so precise that the positive bias of the clipped Sigma_b estimate (a
// noise-level offset of 0.02-0.27 mm) dominates its sigma. Asserted: within 25 % of the empirical
// spread with a shared offset (plus the sanitizer build's extra slack), and never below the
// empirical spread by more than the tolerance (it covers) without one.
void ExpectClosedLoopWithin25Percent(const Ratios& r, double slack) {
  SCOPED_TRACE("closed-loop");
  EXPECT_NEAR(r.point.at("closed-loop").Ratio(), 1.0, 0.25 + slack);
  EXPECT_NEAR(r.rotation.at("closed-loop").Ratio(), 1.0, 0.25 + slack);
  EXPECT_NEAR(r.translation.at("closed-loop").Ratio(), 1.0, 0.25 + slack);
}

// The fast smoke case of the two Monte Carlo tests below: one trial with the 3 mm per-sample
// offset. closed-loop finds the shared error (in 400 of 400 trials of the test below); for the
// unweighted methods the shared-error model reports a larger translation sigma than the iid
// formula (the offset is the dominant error: 2x in the Monte Carlo's ratios), and every error is
// within 4 reported sigmas of the shared model (a Gaussian error exceeds 4 times its RMS with
// probability below 6.3e-5).
TEST(FixedPointSharedError, OneTrialWithAnOffsetIsCoveredAndDetected) {
  std::mt19937_64 rng(test::TestSeed());
  Ratios shared, iid;
  ASSERT_NO_FATAL_FAILURE(RunTrials(1, 0.003, rng, &shared, &iid));
  EXPECT_EQ(shared.shared_detected, 1);
  for (const std::string name : {"yang2025", "method-b", "closed-loop"}) {
    SCOPED_TRACE(name);
    for (const test::RmsRatio* r : {&shared.point.at(name), &shared.rotation.at(name), &shared.translation.at(name)})
      EXPECT_GT(r->Ratio(), 0.25) << "error " << r->RmsError() << " against a reported sigma " << std::sqrt(r->sigma_sq);
    if (name != "closed-loop") {
      EXPECT_GT(shared.translation.at(name).sigma_sq, iid.translation.at(name).sigma_sq);
    }
  }
}

TEST(FixedPointSharedError, SharedOffsetIsCoveredAndTheIidFormulaIsNot) {
  std::mt19937_64 rng(test::TestSeed());
  double tol = 0.0;
  Ratios shared;
  Ratios iid = RunAndExpectCovered(0.003, "offset 3 mm", rng, &tol, &shared);
  ExpectClosedLoopWithin25Percent(shared, tol - kZ * test::RmsRelativeSe(kFullTrials, 1));
  // The 3 mm offsets make the configured (per-point) proportions fail in every trial, and
  // closed-loop's test on the sample means finds the shared error each time (recorded run: 400 of
  // 400 both), so it weights by the lower 5-fold error (docs/METHOD_YANG2025.md section 11).
  EXPECT_EQ(shared.rejected, shared.trials);
  EXPECT_EQ(shared.shared_detected, shared.trials);
  for (const std::string name : {"yang2025", "method-b", "closed-loop"}) {
    SCOPED_TRACE(name);
    // The iid formula reports too small a sigma for X's translation and for P_B, by more than
    // the tolerance: the shared offset is the dominant error and it counts it 8 times.
    EXPECT_LT(iid.translation[name].Ratio(), 1.0 - tol);
    EXPECT_LT(iid.point[name].Ratio(), 1.0 - tol);
  }
}

TEST(FixedPointSharedError, NoSharedOffsetStillMatches) {
  std::mt19937_64 rng(test::TestSeed());
  double tol = 0.0;
  Ratios shared;
  RunAndExpectCovered(0.0, "no offset", rng, &tol, &shared);
  SCOPED_TRACE("closed-loop");
  // Without offsets a shared error is found at most at the tests' false-alarm rates (1e-3 each:
  // 0.4 expected in 400 trials; recorded run: the configured proportions rejected in none).
  EXPECT_LE(shared.shared_detected, 2);
  EXPECT_GT(shared.point.at("closed-loop").Ratio(), 1.0 - tol);
  EXPECT_GT(shared.rotation.at("closed-loop").Ratio(), 1.0 - tol);
  EXPECT_GT(shared.translation.at("closed-loop").Ratio(), 1.0 - tol);
}

}  // namespace
}  // namespace handeye
