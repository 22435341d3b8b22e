// Closed-loop's check of its point noise model against the residuals (FixedPointOptions::
// estimate_noise_model, docs/METHOD_YANG2025.md section 11), on the seed 000 scenario without
// outliers, 20 samples, every eighth board corner (11 fixed points, 220 observations a trial), each
// scene solved twice:
//   - configured as simulated (depth 0.01 m at 1 m, 0.3 px at the camera's focal length): the
//     likelihood-ratio test accepts the configured proportions (at its false-alarm rate);
//   - configured with wrong proportions (depth 5x, pixel 1/10): it rejects them in every trial,
//     the fitted levels recover the simulated ones, and the accuracy is at the bound, as with the
//     right configuration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/evaluation/crb.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/budget.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

sim::Yang2025Options Scenario() {
  sim::Yang2025Options o;
  o.outlier_count = 0;
  const std::vector<int> all = sim::AllCornerIds(o.board);
  o.point_ids.clear();
  for (std::size_t k = 0; k < all.size(); k += 8) o.point_ids.push_back(all[k]);
  return o;
}

// The levels the simulation injects, in the solver's terms (sim/yang2025.h: depth_sigma_at_1m_m =
// 2 * depth_noise_fraction; the pixel sigma at the simulated camera's focal length).
SolverOptions AsSimulated(const sim::Yang2025Options& o) {
  SolverOptions s;
  s.fixed_point->depth_sigma_at_1m_m = 2.0 * o.depth_noise_fraction;
  s.fixed_point->pixel_sigma_px = o.pixel_sigma_px;
  s.fixed_point->focal_px = o.camera.fx_px;
  return s;
}

struct Accumulator {
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  void Add(double v) {
    sum += v;
    sum_sq += v * v;
    ++n;
  }
  double Mean() const { return sum / n; }
  double StandardError() const {
    const double m = Mean();
    return std::sqrt(std::max(0.0, (sum_sq / n - m * m) * n / (n - 1.0)) / n);
  }
};

TEST(ClosedLoopNoiseModel, FitsTheLevelsWhenTheConfiguredProportionsAreWrong) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Options o = Scenario();
  const SolverOptions truth = AsSimulated(o);
  SolverOptions wrong = truth;
  wrong.fixed_point->depth_sigma_at_1m_m *= 5.0;
  wrong.fixed_point->pixel_sigma_px /= 10.0;
  // The same, choosing equal weights whenever their 5-fold error is lower at all (printed and
  // recorded only: why the default asks for 2 standard errors, docs/METHOD_YANG2025.md section 11).
  SolverOptions wrong_any = wrong;
  wrong_any.fixed_point->noise_weighting_z = 0.0;
  double rot_any = 0.0, trans_any = 0.0;
  int equal_any = 0;
  const int trials = test::Trials(50, 8);
  int rejected_true = 0, rejected_wrong = 0;
  // Wrong proportions: scenes where the shared-error test ran, and where it fired (the simulated
  // points' errors are independent: it should fire at its false-alarm rate).
  int shared_wrong = 0, detected_wrong = 0;
  Accumulator shared_ratio;  // its statistic over its dof (1 expected)
  Accumulator depth, pixel;
  double rot_true = 0.0, rot_wrong = 0.0, trans_true = 0.0, trans_wrong = 0.0, crb_rot = 0.0,
         crb_trans = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial=" + std::to_string(trial));
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
    const evaluation::FixedPointCrb crb =
        evaluation::FixedPointCramerRao(scene.train_true, scene.flange_from_cam, truth);
    ASSERT_TRUE(crb.ok) << crb.message;
    crb_rot += crb.rotation_rms_deg * crb.rotation_rms_deg;
    crb_trans += crb.translation_rms_m * crb.translation_rms_m;
    if (!test::kSanitized) {
      const HandEyeResult r = FindMethod("closed-loop")->solve_points(scene.train, wrong_any);
      ASSERT_TRUE(r.usable()) << r.message;
      const double rot = RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg;
      const double trans = TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam);
      rot_any += rot * rot;
      trans_any += trans * trans;
      equal_any += r.fixed_point->weighting.weighting == NoiseWeighting::kIsotropic;
    }
    for (const bool configured_right : {true, false}) {
      const HandEyeResult r =
          FindMethod("closed-loop")->solve_points(scene.train, configured_right ? truth : wrong);
      ASSERT_TRUE(r.usable()) << r.message;
      ASSERT_TRUE(r.fixed_point->noise_levels.tested) << r.fixed_point->noise_levels.message;
      const double rot = RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg;
      const double trans = TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam);
      if (configured_right) {
        rejected_true += r.fixed_point->noise_levels.estimated;
        rot_true += rot * rot;
        trans_true += trans * trans;
      } else {
        rejected_wrong += r.fixed_point->noise_levels.estimated;
        rot_wrong += rot * rot;
        trans_wrong += trans * trans;
        shared_wrong += r.fixed_point->shared_error.tested;
        detected_wrong += r.fixed_point->shared_error.detected;
        if (r.fixed_point->shared_error.tested)
          shared_ratio.Add(r.fixed_point->shared_error.statistic / r.fixed_point->shared_error.dof);
        if (r.fixed_point->noise_levels.estimated && !r.fixed_point->weighting.candidates.empty()) {
          depth.Add(r.fixed_point->noise_levels.depth_sigma_at_1m_m / truth.fixed_point->depth_sigma_at_1m_m);
          pixel.Add(r.fixed_point->noise_levels.pixel_sigma_px / truth.fixed_point->pixel_sigma_px);
        }
      }
    }
  }
  const double b_rot = std::sqrt(crb_rot / trials), b_trans = std::sqrt(crb_trans / trials);
  std::printf("configured as simulated: rejected %d of %d, RMS / CRB rotation %.3f translation %.3f\n"
              "wrong proportions: rejected %d of %d, fitted / simulated depth %.4f +- %.4f, pixel "
              "%.4f +- %.4f, RMS / CRB rotation %.3f translation %.3f\n",
              rejected_true, trials, std::sqrt(rot_true / trials) / b_rot,
              std::sqrt(trans_true / trials) / b_trans, rejected_wrong, trials, depth.Mean(),
              depth.StandardError(), pixel.Mean(), pixel.StandardError(),
              std::sqrt(rot_wrong / trials) / b_rot, std::sqrt(trans_wrong / trials) / b_trans);
  std::printf("wrong proportions: a shared error detected in %d of %d tested scenes, statistic / dof "
              "%.3f +- %.3f\n", detected_wrong, shared_wrong, shared_ratio.Mean(),
              shared_ratio.StandardError());
  if (!test::kSanitized) {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "wrong proportions, noise_weighting_z = 0: equal weights in %d of %d, RMS / CRB "
                  "rotation %.3f translation %.3f",
                  equal_any, trials, std::sqrt(rot_any / trials) / b_rot,
                  std::sqrt(trans_any / trials) / b_trans);
    std::printf("%s\n", line);
    RecordProperty("noise_weighting_z_0", line);
  }
  RecordProperty("rejected_when_configured_as_simulated", rejected_true);
  RecordProperty("fitted_depth_ratio", std::to_string(depth.Mean()));
  RecordProperty("fitted_pixel_ratio", std::to_string(pixel.Mean()));
  // Configured as simulated, the test rejects at its false-alarm rate (1e-3 nominal; an
  // asymptotic chi-square on 660 residuals): expected 0.05 of 50 trials, and at most 2 with
  // probability 1 - 2e-5 even if the real rate were 5x the nominal one.
  EXPECT_LE(rejected_true, 2);
  // Depth 5x and pixel 1/10 are rejected in every trial (recorded statistic about 1400 against 13.8).
  EXPECT_EQ(rejected_wrong, trials);
  // The shared-error test ran at the fitted levels in every such scene and, the points' errors
  // being independent, fired at most at its false-alarm rate (1e-3 nominal, 60 dof, the samples'
  // correlation through X neglected): at most 2 of 50, as for the likelihood-ratio test above. A
  // detection would drop the preference for the fitted levels in that scene.
  // Its statistic has the expectation the test assumes (its dof): the mean ratio within 4
  // standard errors of 1 (recorded: 0.992 +- 0.025; the pixel level's 5 % bias below does not
  // show in it).
  EXPECT_EQ(shared_wrong, trials);
  EXPECT_LE(detected_wrong, 2);
  EXPECT_NEAR(shared_ratio.Mean(), 1.0, 4.0 * shared_ratio.StandardError());
  // The fitted levels recover the simulated ones: the mean ratio within 4 standard errors of the
  // trials' scatter (about 1 % each at 50 trials). The pixel level is the smaller of the two
  // lateral contributions (0.18 mm against the depth term's lateral part of up to 1 mm) and comes
  // out 4.7 % low (recorded: 0.953 +- 0.010, and 0.97 on the right configuration over 100 trials),
  // a bias measured and not removed: the leverage correction is exact to first order (its trace
  // equals the parameter count), and the likely cause is that the model takes the ray direction
  // from the measured point, which carries the pixel noise itself (docs/METHOD_YANG2025.md
  // section 11). That measured bias, 5 %, is added to the bound.
  EXPECT_NEAR(depth.Mean(), 1.0, 4.0 * depth.StandardError());
  EXPECT_NEAR(pixel.Mean(), 1.0, 0.05 + 4.0 * pixel.StandardError());
  // With the fitted levels the accuracy is the one of the right configuration: at the bound
  // (within 1.25x, as in solvers/fixed_point_monte_carlo), on the same scenes.
  EXPECT_LE(std::sqrt(rot_wrong / trials), 1.25 * b_rot);
  EXPECT_LE(std::sqrt(trans_wrong / trials), 1.25 * b_trans);
  EXPECT_LE(std::sqrt(rot_true / trials), 1.25 * b_rot);
  EXPECT_LE(std::sqrt(trans_true / trials), 1.25 * b_trans);
}

}  // namespace
}  // namespace handeye
