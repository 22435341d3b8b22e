// The convention check (convention_check.h) on simulated recordings: noise-free data written in
// every candidate reading, the exact dualities (target inverted = robot inverted; both inverted =
// neither; eye-to-hand = eye-in-hand with inverted robot poses), degenerate motion, and the
// Monte Carlo at realistic noise (label statistical; 1000 trials in tools/bench).
#include <gtest/gtest.h>

#include <random>

#include "handeye/evaluation/convention_check.h"
#include "handeye/evaluation/convention_trials.h"
#include "handeye/sim/scene.h"
#include "handeye/test/budget.h"
#include "handeye/test/seed.h"

namespace handeye::evaluation {
namespace {

sim::Scene Scene(handeye::Setup setup, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  sim::SceneOptions so;
  so.setup = setup;
  so.samples = samples;
  return sim::SynthesizeScene(so, rng);
}

PoseReading KukaReading() {
  PoseReading r;
  r.format = RotationFormat::kEuler;
  r.euler = *ParseEulerSequence("ZYX", true);
  r.angles_deg = true;
  r.translation_scale_to_m = 1e-3;
  return r;
}

TEST(ConventionCheck, NoiseFreeEveryWrittenReadingIsFoundAsWritten) {
  const std::vector<PoseReading> readings = AllWrittenReadings();
  ASSERT_GE(readings.size(), 200u);
  const std::size_t stride = test::kSanitized ? 17 : 1;
  for (std::size_t k = 0; k < readings.size(); k += stride) {
    const handeye::Setup setup = k % 2 ? handeye::Setup::kEyeToHand : handeye::Setup::kEyeInHand;
    const sim::Scene scene = Scene(setup, 10, test::TestSeed() + k);
    const PoseReading& truth = readings[k];
    const ConventionCheckResult r = CheckConventions(SimulatedCheckInput(scene, truth, 12, truth, false, 0));
    ASSERT_TRUE(r.best());
    EXPECT_EQ(r.best()->robot, truth) << truth.Describe() << ": best " << r.best()->label;
    EXPECT_EQ(r.best()->shift, 0);
    EXPECT_EQ(r.verdict, CheckVerdict::kConsistent) << truth.Describe() << ": " << r.message;
    EXPECT_LE(r.declared()->score, 1.5) << truth.Describe();
    // The runner-up is far off: nothing else explains noise-free data.
    EXPECT_GT(r.margin, 10.0) << truth.Describe() << " runner-up " << r.ranked[1].label;
  }
}

TEST(ConventionCheck, WrongDeclarationsAreFlaggedAndTheFixFound) {
  const sim::Scene scene = Scene(handeye::Setup::kEyeInHand, 12, test::TestSeed());
  const PoseReading truth = KukaReading();
  std::vector<PoseReading> wrongs;
  PoseReading w = truth;
  w.euler = *ParseEulerSequence("xyz", false);  // same letters, the other axes convention: R = Rz(C) Ry(B) Rx(A)
  wrongs.push_back(w);
  w = truth;
  w.angles_deg = false;  // degrees read as radians
  wrongs.push_back(w);
  w = truth;
  w.translation_scale_to_m = 1.0;  // mm read as m
  wrongs.push_back(w);
  w = truth;
  w.inverted = true;  // flange_from_base declared
  wrongs.push_back(w);
  for (const PoseReading& wrong : wrongs) {
    const ConventionCheckResult r = CheckConventions(SimulatedCheckInput(scene, truth, 4, wrong, false, 0));
    EXPECT_EQ(r.verdict, CheckVerdict::kInconsistent) << wrong.Describe() << ": " << r.message;
    EXPECT_EQ(r.best()->robot, truth) << wrong.Describe();
    EXPECT_GT(r.declared()->score, 10.0) << wrong.Describe();
  }
}

// Inversion and conjugation keep a screw's angle and pitch, so only the fit sees inversions; and
// T^-1 X C = W for all samples exactly when T W C^-1 = X: inverted target poses are the same
// candidate as inverted robot poses, both inverted the same as neither.
TEST(ConventionCheck, InversionDualitiesHoldExactly) {
  const PoseReading truth = KukaReading();
  for (handeye::Setup setup : {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    const sim::Scene scene = Scene(setup, 12, test::TestSeed() + 1);
    PoseReading inverted = truth;
    inverted.inverted = true;
    // Target inverted, robot as written: the best reading is the robot inverted.
    const ConventionCheckResult t = CheckConventions(SimulatedCheckInput(scene, truth, 12, truth, true, 0));
    EXPECT_EQ(t.verdict, CheckVerdict::kInconsistent) << t.message;
    EXPECT_EQ(t.best()->robot, inverted);
    EXPECT_LE(t.best()->score, 1.5);
    // Both inverted: consistent, exactly as well as neither.
    const ConventionCheckResult both = CheckConventions(SimulatedCheckInput(scene, truth, 12, inverted, true, 0));
    EXPECT_EQ(both.verdict, CheckVerdict::kConsistent) << both.message;
    EXPECT_LE(both.declared()->score, 1.5);
    // The invariants alone cannot see an inversion: same residuals for both directions.
    const ConventionCheckResult plain = CheckConventions(SimulatedCheckInput(scene, truth, 12, truth, false, 0));
    const CandidateScore* direct = nullptr;
    const CandidateScore* inv = nullptr;
    for (const CandidateScore& c : plain.ranked) {
      if (c.shift != 0) continue;
      if (c.robot == truth) direct = &c;
      if (c.robot == inverted) inv = &c;
    }
    ASSERT_TRUE(direct && inv);
    EXPECT_EQ(direct->angle_residual_deg, inv->angle_residual_deg);
    EXPECT_EQ(direct->pitch_residual_m, inv->pitch_residual_m);
    ASSERT_TRUE(inv->fitted);
    EXPECT_GT(inv->fit_translation_m, 0.01);  // centimetres of target spread against nanometres
    EXPECT_LT(direct->fit_translation_m, 1e-8);
  }
}

TEST(ConventionCheck, EyeToHandDataCheckedAsEyeInHandIsTheInvertedRobot) {
  const sim::Scene scene = Scene(handeye::Setup::kEyeToHand, 12, test::TestSeed() + 2);
  const PoseReading truth = KukaReading();
  ConventionCheckInput in = SimulatedCheckInput(scene, truth, 12, truth, false, 0);
  in.setup = handeye::Setup::kEyeInHand;
  const ConventionCheckResult r = CheckConventions(in);
  EXPECT_EQ(r.verdict, CheckVerdict::kInconsistent);
  PoseReading inverted = truth;
  inverted.inverted = true;
  EXPECT_EQ(r.best()->robot, inverted);
}

TEST(ConventionCheck, ShiftedPairingIsFound) {
  const sim::Scene scene = Scene(handeye::Setup::kEyeInHand, 15, test::TestSeed() + 3);
  const PoseReading truth = KukaReading();
  for (int shift : {-2, -1, 1, 2}) {
    const ConventionCheckResult r = CheckConventions(SimulatedCheckInput(scene, truth, 4, truth, false, shift));
    EXPECT_EQ(r.verdict, CheckVerdict::kInconsistent) << shift;
    EXPECT_EQ(r.best()->shift, shift);
    EXPECT_EQ(r.best()->robot, truth);
  }
}

TEST(ConventionCheck, RotationsAboutOneAxisAreAmbiguousAndSaySo) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions so;
  so.samples = 10;
  const sim::Scene scene = sim::SynthesizeSingleAxisScene(so, Eigen::Vector3d::UnitZ(), rng);
  const PoseReading truth = KukaReading();
  const ConventionCheckResult r = CheckConventions(SimulatedCheckInput(scene, truth, 12, truth, false, 0));
  EXPECT_NE(r.verdict, CheckVerdict::kInconsistent) << r.message;
  EXPECT_NE(r.verdict, CheckVerdict::kConsistent) << r.message;
  EXPECT_FALSE(r.excitation.every_axis);
  EXPECT_NE(r.excitation.advice.find("add poses"), std::string::npos) << r.excitation.advice;
  EXPECT_FALSE(r.cannot_tell.empty());
}

// Beyond max_pairs pairs the invariants use an even subsample of them and the fit at most
// max_fit_samples samples, so a long recording costs what a short one does: 600 samples (179700
// pairs) are told apart like 12, the declared reading and a wrong one alike.
TEST(ConventionCheck, ManySamplesAreCheckedOnSubsamples) {
  const sim::Scene scene = Scene(handeye::Setup::kEyeInHand, 600, test::TestSeed() + 5);
  const PoseReading truth = KukaReading();
  const ConventionCheckOptions opt;
  const ConventionCheckResult r = CheckConventions(SimulatedCheckInput(scene, truth, 4, truth, false, 0));
  EXPECT_EQ(r.samples, 600);
  EXPECT_EQ(r.verdict, CheckVerdict::kConsistent) << r.message;
  ASSERT_TRUE(r.best());
  EXPECT_EQ(r.best()->robot, truth);
  EXPECT_EQ(r.best()->pairs, opt.max_pairs);
  EXPECT_TRUE(r.best()->fitted);
  EXPECT_EQ(r.excitation.pairs, opt.max_pairs);
  PoseReading wrong = truth;
  wrong.translation_scale_to_m = 1.0;  // mm declared as m
  const ConventionCheckResult w = CheckConventions(SimulatedCheckInput(scene, truth, 4, wrong, false, 0));
  EXPECT_EQ(w.verdict, CheckVerdict::kInconsistent) << w.message;
  ASSERT_TRUE(w.best());
  EXPECT_EQ(w.best()->robot, truth);
}

TEST(ConventionCheck, TooFewSamplesIsNotCheckable) {
  const sim::Scene scene = Scene(handeye::Setup::kEyeInHand, 8, test::TestSeed());
  ConventionCheckInput in = SimulatedCheckInput(scene, KukaReading(), 4, KukaReading(), false, 0);
  for (std::size_t k = 2; k < in.samples.size(); ++k) in.samples[k].cam_from_target.reset();
  EXPECT_EQ(CheckConventions(in).verdict, CheckVerdict::kNotCheckable);
}

TEST(ConventionCheck, ExcitationNamesTheMissingCameraAxis) {
  // Rotations about the flange z axis only: the camera of the default mount looks along the
  // flange's z rotated by 90 deg about z, so the camera's z axis is the only excited one.
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions so;
  so.samples = 10;
  const sim::Scene scene = sim::SynthesizeSingleAxisScene(so, Eigen::Vector3d::UnitX(), rng);
  std::vector<std::optional<Pose>> cams;
  for (const auto& s : scene.samples) cams.push_back(s.cam_from_target);
  const Excitation e = MeasureExcitation(cams, handeye::Setup::kEyeInHand);
  EXPECT_FALSE(e.every_axis);
  EXPECT_LT(e.principal_rms_deg[1], 1e-6);
  EXPECT_NE(e.advice.find("add poses that rotate the camera"), std::string::npos) << e.advice;
}

// Realistic noise, 8-20 poses, every written reading in turn; the full 1000 trials are
// tools/bench's (docs/BRING_YOUR_OWN_ROBOT.md). Each rate must be at least 99 %.
TEST(ConventionCheckStatistical, MonteCarloRates) {
  ConventionTrialOptions o;
  o.trials = test::Trials(224, 24);
  o.seed = test::TestSeed();
  const ConventionTrialCounts c = RunConventionTrials(o);
  std::string failures;
  for (const std::string& f : c.failures) failures += f + "\n";
  const int allowed = c.trials / 100;  // 99 %
  EXPECT_GE(c.true_first, c.trials - allowed) << failures;
  EXPECT_GE(c.true_not_flagged, c.trials - allowed) << failures;
  EXPECT_GE(c.wrong_flagged, c.trials - allowed) << failures;
  EXPECT_GE(c.shift_found, c.trials - allowed) << failures;
}

}  // namespace
}  // namespace handeye::evaluation
