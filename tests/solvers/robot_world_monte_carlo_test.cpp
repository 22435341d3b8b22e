// The AX = ZB maximum likelihood (`robot-world`) against the Cramer-Rao bound of its model
// (docs/METHOD_ROBOT_WORLD.md): seeded trials of the default scene with the model's noise on the
// target poses (0.05 deg, 0.5 mm per axis), the RMS error of both mounts against the square root
// of the bound's trace, and the reported 1-sigma against the empirical RMS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "handeye/sim/scene.h"
#include "handeye/solvers/robot_world.h"
#include "handeye/solvers/validate.h"
#include "handeye/test/budget.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr double kSigmaRotDeg = 0.05, kSigmaTransM = 0.0005;

// Mean squares over the trials: error, bound (trace of the CRB block) and reported sigma^2.
struct Squares {
  double error = 0.0, bound = 0.0, reported = 0.0;
};

struct MonteCarlo {
  Squares x_rot, x_trans, w_rot, w_trans;
  double sigma_trans_sum = 0.0;  // estimated translation noise level, summed over the trials
  int trials = 0;
};

MonteCarlo RunTrials(int stations, int trials, std::uint64_t seed) {
  MonteCarlo mc;
  std::mt19937_64 rng(seed);
  for (int t = 0; t < trials; ++t) {
    sim::SceneOptions o;
    o.samples = stations;
    sim::Scene scene = sim::SynthesizeScene(o, rng);
    sim::NoiseOptions noise;
    noise.target_rotation_sigma_deg = kSigmaRotDeg;
    noise.target_translation_sigma_m = kSigmaTransM;
    sim::AddNoise(noise, rng, &scene);
    const HandEyeResult r = SolveRobotWorld(test::MeasuredSamples(scene), {});
    EXPECT_TRUE(r.usable()) << r.message;
    if (!r.usable()) continue;
    std::vector<Pose> hands;
    for (const sim::SimSample& s : scene.samples) hands.push_back(s.base_from_flange);
    const Matrix12d crb = RobotWorldInformation(hands, scene.options.flange_from_cam,
                                                scene.options.base_from_target,
                                                kSigmaRotDeg / kDegPerRad, kSigmaTransM)
                              .inverse();
    const auto add = [](Squares* s, double error, double bound, double reported) {
      s->error += error * error;
      s->bound += bound;
      s->reported += reported * reported;
    };
    const Pose& x = r.flange_from_cam;
    const Pose& w = r.base_from_target;
    add(&mc.x_rot, RotationDistanceRad(x, scene.options.flange_from_cam),
        crb.block<3, 3>(0, 0).trace(), r.uncertainty.rotation_sigma_deg / kDegPerRad);
    add(&mc.x_trans, TranslationDistanceM(x, scene.options.flange_from_cam),
        crb.block<3, 3>(3, 3).trace(), r.uncertainty.translation_sigma_m);
    add(&mc.w_rot, RotationDistanceRad(w, scene.options.base_from_target),
        crb.block<3, 3>(6, 6).trace(), r.target_uncertainty.rotation_sigma_deg / kDegPerRad);
    add(&mc.w_trans, TranslationDistanceM(w, scene.options.base_from_target),
        crb.block<3, 3>(9, 9).trace(), r.target_uncertainty.translation_sigma_m);
    // The estimated translation noise level (the 1-sigma's noise_sigma, in mm).
    mc.sigma_trans_sum += r.uncertainty.noise_sigma / 1e3;
    ++mc.trials;
  }
  return mc;
}

class RobotWorldCramerRao : public ::testing::TestWithParam<int> {};

// Trials: 200 (RMS of a 3-dof error known to 1/sqrt(2 * 200 * 3) = 2.9 %), 20 under the
// sanitizers (9.1 %, with the slack of test::ExtraSlack).
TEST_P(RobotWorldCramerRao, ErrorIsAtTheBoundAndTheReportedSigmaMatchesIt) {
  const int full = 200, trials = test::Trials(full, 20);
  const MonteCarlo mc = RunTrials(GetParam(), trials, test::TestSeed());
  ASSERT_EQ(mc.trials, trials);
  const double slack = test::ExtraSlack(trials, full, 3);
  const struct {
    const char* name;
    const Squares& s;
  } rows[] = {{"camera mount rotation", mc.x_rot},
              {"camera mount translation", mc.x_trans},
              {"target mount rotation", mc.w_rot},
              {"target mount translation", mc.w_trans}};
  for (const auto& row : rows) {
    SCOPED_TRACE(row.name);
    const double rms = std::sqrt(row.s.error / trials);
    const double bound = std::sqrt(row.s.bound / trials);
    const double reported = std::sqrt(row.s.reported / trials);
    std::printf("%d stations, %s: RMS %.4g, bound %.4g (%.3fx), reported 1-sigma %.4g (%.3fx the RMS)\n",
                GetParam(), row.name, rms, bound, rms / bound, reported, reported / rms);
    // At the bound within 1.2x; below it by no more than three standard errors of the RMS
    // (2.9 % each at 200 trials): an estimator cannot beat the bound by more than chance.
    EXPECT_LE(rms / bound, 1.2 + slack);
    EXPECT_GE(rms / bound, 1.0 - 3.0 * test::RmsRelativeSe(full, 3) - slack);
    // The reported 1-sigma is the bound at the estimate with the noise levels from the residuals:
    // within 10 % of the empirical RMS (three standard errors of it, and the leverage left over).
    EXPECT_NEAR(reported / rms, 1.0, 0.10 + slack);
  }
  // The estimated translation noise: mean within 2 % of the injected level (6 n - 12 residual
  // dof per trial over the trials: its standard error is far below that).
  EXPECT_NEAR(mc.sigma_trans_sum / trials / kSigmaTransM, 1.0, 0.02 + slack);
}

INSTANTIATE_TEST_SUITE_P(RobotWorld, RobotWorldCramerRao, ::testing::Values(20, 100));

}  // namespace
}  // namespace handeye
