// The reprojection method (docs/METHOD_REPROJECTION.md) on simulated corners: analytic Jacobians
// against numeric differences, noise-free recovery to 1e-9 in both setups (with and without lens
// distortion, with refined intrinsics), the robust losses against gross corner errors, the noise
// estimate behind the uncertainty, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/sim/corners.h"
#include "handeye/sim/scene.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/reprojection.h"
#include "handeye/test/budget.h"
#include "handeye/test/matchers.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

sim::Scene NoiseFree(Setup setup, std::mt19937_64& rng, bool distortion = false) {
  sim::SceneOptions options;
  options.setup = setup;
  if (distortion) options.camera.distortion = {-0.12, 0.05, 0.001, -0.0015, 0.0};
  return sim::SynthesizeScene(options, rng);
}

TEST(Reprojection, AnalyticJacobianMatchesNumericDifferences) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = NoiseFree(Setup::kEyeInHand, rng, /*distortion=*/true);
  const CornerDataset data = sim::SceneCorners(scene);
  const Pose x = scene.options.flange_from_cam, w = scene.options.base_from_target;
  const Pose hand = data.samples[3].base_from_flange;
  const Eigen::Vector3d q = data.points_in_target[17];
  Eigen::Vector2d px;
  const Eigen::Matrix<double, 2, 12> j = ReprojectionJacobian(data.camera, hand, x, w, q, &px);
  // Central differences with h = 1e-6 (rad, m): truncation O(h^2 * |d3 px|) ~ 1e-12 * 1e4 px,
  // rounding O(eps * 300 px / h) ~ 1e-7 px per unit: 1e-4 relative to entries of order 1e3 px.
  const double h = 1e-6;
  for (int p = 0; p < 12; ++p) {
    Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
    d[p] = h;
    auto pixel = [&](double s) {
      const Pose xp = MakePose(x.linear() * ExpSO3(s * d.segment<3>(0)),
                               x.translation() + s * d.segment<3>(3));
      const Pose wp = MakePose(w.linear() * ExpSO3(s * d.segment<3>(6)),
                               w.translation() + s * d.segment<3>(9));
      Eigen::Vector2d out;
      ReprojectionJacobian(data.camera, hand, xp, wp, q, &out);
      return out;
    };
    const Eigen::Vector2d numeric = (pixel(1.0) - pixel(-1.0)) / (2.0 * h);
    EXPECT_LE((numeric - j.col(p)).norm(), 1e-4 * (1.0 + j.col(p).norm())) << "parameter " << p;
  }
  EXPECT_LE((px - scene.samples[3].corners_px_true[17]).norm(), 1e-9);
}

// The default eye-in-hand scene with iid pixel noise of `sigma_px` on every corner.
sim::Scene NoisyPixels(double sigma_px, std::mt19937_64& rng) {
  sim::Scene scene = NoiseFree(Setup::kEyeInHand, rng);
  sim::NoiseOptions noise;
  noise.pixel_sigma_px = sigma_px;
  sim::AddNoise(noise, rng, &scene);
  return scene;
}

// The default eye-in-hand scene with 0.3 px of pixel noise and robot pose noise of 0.05 deg and
// 0.5 mm per axis (sim::NoiseOptions), and its corners.
CornerDataset NoisyRobot(std::mt19937_64& rng, Pose* truth) {
  sim::Scene scene = NoiseFree(Setup::kEyeInHand, rng);
  sim::NoiseOptions noise;
  noise.pixel_sigma_px = 0.3;
  noise.robot_rotation_sigma_deg = 0.05;
  noise.robot_translation_sigma_m = 0.0005;
  sim::AddNoise(noise, rng, &scene);
  *truth = test::TrueCameraMount(scene);
  return sim::SceneCorners(scene);
}

class BothSetups : public ::testing::TestWithParam<Setup> {};

TEST_P(BothSetups, RecoversNoiseFreeMountsToMachinePrecision) {
  for (bool distortion : {false, true}) {
    SCOPED_TRACE(distortion ? "with distortion" : "pinhole");
    std::mt19937_64 rng(test::TestSeed());
    const sim::Scene scene = NoiseFree(GetParam(), rng, distortion);
    SolverOptions options;
    options.setup = GetParam();
    const HandEyeResult r = FindMethod("reprojection")->solve_corners(sim::SceneCorners(scene), options);
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_EQ(r.status, SolveStatus::kConverged) << r.message;
    const sim::Scene& s = scene;
    EXPECT_TRUE(test::IsNearPose(r.camera_mount(), test::TrueCameraMount(s), 1e-9, 1e-9));
    EXPECT_TRUE(test::IsNearPose(r.target_mount(),
                                 GetParam() == Setup::kEyeInHand ? s.options.base_from_target
                                                                 : s.options.flange_from_target,
                                 1e-9, 1e-9));
    EXPECT_LE(r.reprojection->rms_px, 1e-8);
  }
}

TEST_P(BothSetups, RefinedIntrinsicsRecoverTheTruthFromAWrongStart) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = NoiseFree(GetParam(), rng, /*distortion=*/true);
  CornerDataset data = sim::SceneCorners(scene);
  data.camera.fx_px += 6.0;
  data.camera.cy_px -= 3.0;
  data.camera.distortion[0] += 0.02;
  SolverOptions options;
  options.setup = GetParam();
  options.reprojection->refine_intrinsics = true;
  const HandEyeResult r = SolveReprojection(data, options);
  ASSERT_TRUE(r.usable()) << r.message;
  // Noise-free: the wrong intrinsics are fully corrected, so the mount is exact again.
  EXPECT_TRUE(test::IsNearPose(r.camera_mount(), test::TrueCameraMount(scene), 1e-8, 1e-9));
  EXPECT_LE(r.reprojection->rms_px, 1e-7);
  // Without refinement the same wrong intrinsics leave a visible residual.
  options.reprojection->refine_intrinsics = false;
  const HandEyeResult fixed = SolveReprojection(data, options);
  ASSERT_TRUE(fixed.usable()) << fixed.message;
  EXPECT_GT(fixed.reprojection->rms_px, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Reprojection, BothSetups,
                         ::testing::Values(Setup::kEyeInHand, Setup::kEyeToHand));

TEST(Reprojection, NoiseEstimateAndUncertaintyFollowTheInjectedNoise) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = NoisyPixels(0.5, rng);
  const HandEyeResult r = SolveReprojection(sim::SceneCorners(scene), {});
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
  // 20 x 54 corners = 2160 residuals, 2148 dof: the sigma estimate has a relative spread of
  // 1/sqrt(2 * 2148) = 1.5 %; 10 % is more than 6 of those.
  EXPECT_NEAR(r.uncertainty.noise_sigma, 0.5, 0.05);
  EXPECT_EQ(r.uncertainty.noise_unit, "px");
  // With the robot's pose noise in the model, the pixel residuals' degrees of freedom are 2N minus
  // the parameters the pixels determine: between 12 (robot exact) and 12 + 6 per image.
  EXPECT_LE(r.uncertainty.dof, 2 * 20 * 54 - 12);
  EXPECT_GE(r.uncertainty.dof, 2 * 20 * 54 - 12 - 6 * 20);
  // The error is a draw from N(0, covariance): its Mahalanobis norm squared is chi-square with 6
  // dof, below 22.5 with probability 0.999.
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = LogSO3(test::TrueCameraMount(scene).linear().transpose() * r.flange_from_cam.linear());
  e.tail<3>() = r.flange_from_cam.translation() - test::TrueCameraMount(scene).translation();
  EXPECT_LT(e.dot(r.uncertainty.covariance.ldlt().solve(e)), 22.5);
  // Doubling the noise doubles the reported sigma (same draws, scaled).
  std::mt19937_64 rng2(test::TestSeed());
  const sim::Scene scene2 = NoisyPixels(1.0, rng2);
  const HandEyeResult r2 = SolveReprojection(sim::SceneCorners(scene2), {});
  ASSERT_TRUE(r2.usable()) << r2.message;
  EXPECT_NEAR(r2.uncertainty.rotation_sigma_deg / r.uncertainty.rotation_sigma_deg, 2.0, 0.05);
  EXPECT_NEAR(r2.uncertainty.translation_sigma_m / r.uncertainty.translation_sigma_m, 2.0, 0.05);
}

// Trials of the two robot-noise Monte Carlo tests below (the tolerances are 4 standard errors of
// a 30-trial RMS, 4 x 7.5 % = 0.3).
constexpr int kRobotNoiseTrials = 30;

// Robot pose noise (sim::NoiseOptions, the model of docs/METHOD_REPROJECTION.md: R = R_true Exp(w),
// t = t_true + dt): the default estimates it and is more accurate than the pixel-only likelihood,
// whose 1-sigma (pixel noise only) is then far too small, while the default's covers the error.
TEST(Reprojection, RobotPoseNoiseIsEstimatedAndCoveredByTheReportedSigma) {
  std::mt19937_64 rng(test::TestSeed());
  // 10 under the sanitizers (test/budget.h); the bounds below grow with the standard error.
  const int kTrials = test::Trials(kRobotNoiseTrials, 10);
  const double slack = test::ExtraSlack(kTrials, kRobotNoiseTrials, 3, 4.0);
  double sq_default = 0.0, sq_exact = 0.0, sigma_default = 0.0, sigma_exact = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Pose truth;
    const CornerDataset data = NoisyRobot(rng, &truth);
    SolverOptions exact;
    exact.reprojection->robot_noise = false;
    const HandEyeResult d = SolveReprojection(data, {});
    const HandEyeResult e = SolveReprojection(data, exact);
    ASSERT_TRUE(d.usable() && d.uncertainty.available) << d.message << d.uncertainty.message;
    ASSERT_TRUE(e.usable() && e.uncertainty.available) << e.message << e.uncertainty.message;
    const double td = TranslationDistanceM(d.flange_from_cam, truth);
    const double te = TranslationDistanceM(e.flange_from_cam, truth);
    sq_default += td * td;
    sq_exact += te * te;
    sigma_default += d.uncertainty.translation_sigma_m * d.uncertainty.translation_sigma_m;
    sigma_exact += e.uncertainty.translation_sigma_m * e.uncertainty.translation_sigma_m;
  }
  const double rms_default = std::sqrt(sq_default / kTrials), rms_exact = std::sqrt(sq_exact / kTrials);
  const double rep_default = std::sqrt(sigma_default / kTrials), rep_exact = std::sqrt(sigma_exact / kTrials);
  RecordProperty("rms_default_mm", std::to_string(1e3 * rms_default));
  RecordProperty("rms_exact_mm", std::to_string(1e3 * rms_exact));
  RecordProperty("sigma_default_mm", std::to_string(1e3 * rep_default));
  RecordProperty("sigma_exact_mm", std::to_string(1e3 * rep_exact));
  // The RMS of 30 trials of a 3-dof error has a relative standard error of 1/sqrt(2 * 90) = 7.5 %:
  // the reported 1-sigma within 30 % (4 of those) of the empirical RMS.
  EXPECT_LT(rms_default, rms_exact);
  EXPECT_NEAR(rep_default / rms_default, 1.0, 0.3 + slack);
  // The pixel-only 1-sigma ignores the robot's error: well below its own empirical RMS.
  EXPECT_LT(rep_exact, 0.5 * rms_exact);
}

// The other robot noise models (ReprojectionOptions::robot_noise_model, robot_noise_frame) on the
// same data as above: more accurate than the pixel-only likelihood and their reported 1-sigma
// within 30 % of the empirical RMS (the relative standard error of a 30-trial RMS is 7.5 %, see
// above). The simulated rotation error is a hand-frame one (R_true Exp(w)) and the translation
// error isotropic, so the world-frame model is misspecified in rotation (a rotation about the
// world origin also moves the hand by w x t): it is held to the same bound, which it meets since
// the injected rotation (0.05 deg over a 0.5 m lever, 0.4 mm) is of the order of the translation.
struct NoiseModelCase {
  RobotNoiseModel model;
  RobotNoiseFrame frame;
};
class RobotNoiseModels : public ::testing::TestWithParam<NoiseModelCase> {};

TEST_P(RobotNoiseModels, EstimateTheRobotNoiseAndCoverTheError) {
  std::mt19937_64 rng(test::TestSeed());
  const int kTrials = test::Trials(kRobotNoiseTrials, 10);  // as above
  const double slack = test::ExtraSlack(kTrials, kRobotNoiseTrials, 3, 4.0);
  double sq = 0.0, sq_exact = 0.0, sigma = 0.0;
  SolverOptions options;
  options.reprojection->robot_noise_model = GetParam().model;
  options.reprojection->robot_noise_frame = GetParam().frame;
  SolverOptions exact;
  exact.reprojection->robot_noise = false;
  for (int trial = 0; trial < kTrials; ++trial) {
    Pose truth;
    const CornerDataset data = NoisyRobot(rng, &truth);
    const HandEyeResult r = SolveReprojection(data, options);
    const HandEyeResult e = SolveReprojection(data, exact);
    ASSERT_TRUE(r.usable() && r.uncertainty.available) << r.message << r.uncertainty.message;
    ASSERT_TRUE(e.usable()) << e.message;
    const double t = TranslationDistanceM(r.flange_from_cam, truth);
    const double te = TranslationDistanceM(e.flange_from_cam, truth);
    sq += t * t;
    sq_exact += te * te;
    sigma += r.uncertainty.translation_sigma_m * r.uncertainty.translation_sigma_m;
  }
  const double rms = std::sqrt(sq / kTrials), rms_exact = std::sqrt(sq_exact / kTrials);
  const double reported = std::sqrt(sigma / kTrials);
  RecordProperty("rms_mm", std::to_string(1e3 * rms));
  RecordProperty("sigma_mm", std::to_string(1e3 * reported));
  EXPECT_LT(rms, rms_exact);
  if (GetParam().model == RobotNoiseModel::kFullCovariance) {
    // The full 6x6 covariance (21 numbers) from 20 stations: its maximum-likelihood estimate is
    // biased low (by (m - 1) / m for a sample covariance and more for the parameters the stations
    // share with X and W), so the reported sigma is allowed down to 0.6 (measured: 0.84; the
    // test records rms_mm and sigma_mm, `--gtest_output=xml:FILE`).
    EXPECT_GT(reported / rms, 0.6 - slack);
    EXPECT_LT(reported / rms, 1.3 + slack);
  } else {
    EXPECT_NEAR(reported / rms, 1.0, 0.3 + slack);
  }
}

// Noise-free data: every model and frame recovers the mounts to 1e-9 in both setups (the
// corrections stay at zero, the optimum does not depend on the prior).
TEST_P(RobotNoiseModels, RecoverNoiseFreeMountsInBothSetups) {
  for (handeye::Setup setup : {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    SCOPED_TRACE(setup == Setup::kEyeInHand ? "eye-in-hand" : "eye-to-hand");
    std::mt19937_64 rng(test::TestSeed());
    const sim::Scene scene = NoiseFree(setup, rng, /*distortion=*/true);
    SolverOptions options;
    options.setup = setup;
    options.reprojection->robot_noise_model = GetParam().model;
    options.reprojection->robot_noise_frame = GetParam().frame;
    const HandEyeResult r = SolveReprojection(sim::SceneCorners(scene), options);
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_TRUE(test::IsNearPose(r.camera_mount(), test::TrueCameraMount(scene), 1e-9, 1e-9));
    EXPECT_LE(r.reprojection->rms_px, 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Reprojection, RobotNoiseModels,
    ::testing::Values(NoiseModelCase{RobotNoiseModel::kPerAxis, RobotNoiseFrame::kHand},
                      NoiseModelCase{RobotNoiseModel::kFullCovariance, RobotNoiseFrame::kHand},
                      NoiseModelCase{RobotNoiseModel::kIsotropic, RobotNoiseFrame::kWorld}),
    [](const ::testing::TestParamInfo<NoiseModelCase>& info) {
      std::string name = std::string(ToString(info.param.model)) + "_" + ToString(info.param.frame);
      for (char& c : name)
        if (c == '-') c = '_';
      return name;
    });

// A known robot accuracy replaces the estimate: a vanishing one (1e-9 rad and m, 5e-8 deg and
// 1e-6 mm) pins every correction to zero, so the fit is the pixel-only one (robot_noise off) to
// far below its 1-sigma (1e-6 of it: the corrections the prior still allows move the corners by
// ~1e-9 * 0.5 m * 600 px/m ~ 1e-6 px against 0.3 px of noise).
TEST(Reprojection, KnownRobotNoiseLevelsReplaceTheEstimate) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = NoisyPixels(0.3, rng);
  const CornerDataset data = sim::SceneCorners(scene);
  SolverOptions known, exact;
  known.reprojection->robot_rotation_sigma_rad = 1e-9;
  known.reprojection->robot_translation_sigma_m = 1e-9;
  exact.reprojection->robot_noise = false;
  const HandEyeResult k = SolveReprojection(data, known);
  const HandEyeResult e = SolveReprojection(data, exact);
  ASSERT_TRUE(k.usable() && e.usable()) << k.message << e.message;
  ASSERT_TRUE(e.uncertainty.available) << e.uncertainty.message;
  EXPECT_LE(RotationDistanceRad(k.flange_from_cam, e.flange_from_cam) * 180.0 / M_PI,
            1e-6 * e.uncertainty.rotation_sigma_deg + 1e-12);
  EXPECT_LE(TranslationDistanceM(k.flange_from_cam, e.flange_from_cam),
            1e-6 * e.uncertainty.translation_sigma_m + 1e-12);
  // Invalid: a negative level, and a known level with the full covariance model.
  SolverOptions bad;
  bad.reprojection->robot_translation_sigma_m = -1e-3;
  EXPECT_EQ(SolveReprojection(data, bad).status, SolveStatus::kInvalidInput);
  bad = {};
  bad.reprojection->robot_noise_model = RobotNoiseModel::kFullCovariance;
  bad.reprojection->robot_rotation_sigma_rad = 1e-4;
  const HandEyeResult r = SolveReprojection(data, bad);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("full-covariance"), std::string::npos) << r.message;
}

TEST(Reprojection, RobustLossesResistGrossCornerErrors) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = NoisyPixels(0.3, rng);
  CornerDataset data = sim::SceneCorners(scene);
  // 10 % of the corners, drawn at random, 20 px off in a random direction (a mis-detected corner).
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (CornerSample& s : data.samples) {
    for (Eigen::Vector2d& px : s.corners_px) {
      if (uniform(rng) >= 0.1) continue;
      const double a = 2.0 * 3.14159265358979323846 * uniform(rng);
      px += 20.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
  }
  const Pose truth = test::TrueCameraMount(scene);
  SolverOptions options;
  const HandEyeResult plain = SolveReprojection(data, options);
  ASSERT_TRUE(plain.usable()) << plain.message;
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    SCOPED_TRACE(ToString(loss));
    options.reprojection->loss = loss;
    const HandEyeResult r = SolveReprojection(data, options);
    ASSERT_TRUE(r.usable()) << r.message;
    const double err = TranslationDistanceM(r.flange_from_cam, truth);
    // The plain fit sees an effective noise of sqrt(0.1 * 200) = 4.5 px per coordinate instead of
    // 0.3 px; a robust fit stays near the 0.3 px error, so at least 3x better.
    EXPECT_LT(3.0 * err, TranslationDistanceM(plain.flange_from_cam, truth));
  }
  options.reprojection->loss = RobustLoss::kCauchy;
  const HandEyeResult cauchy = SolveReprojection(data, options);
  // Cauchy ignores 20 px errors (weight 1/401 at s = 1 px): the answer is as good as with 0.3 px
  // noise alone, a few hundredths of a mm at 20 views (the 1-sigma of this scene at 0.3 px is
  // about 0.05 mm; 0.3 mm is 6 of those).
  EXPECT_LT(TranslationDistanceM(cauchy.flange_from_cam, truth), 3e-4);
}

TEST(Reprojection, BadInputNamesTheSample) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = NoiseFree(Setup::kEyeInHand, rng);
  {
    CornerDataset data = sim::SceneCorners(scene);
    data.samples[4].corners_px.pop_back();
    const HandEyeResult r = SolveReprojection(data, {});
    EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
    EXPECT_NE(r.message.find("sample " + data.samples[4].id), std::string::npos) << r.message;
  }
  {
    CornerDataset data = sim::SceneCorners(scene);
    data.samples[2].corners_px[5].x() = std::nan("");
    const HandEyeResult r = SolveReprojection(data, {});
    EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
    EXPECT_NE(r.message.find("non-finite"), std::string::npos) << r.message;
  }
  {
    CornerDataset data = sim::SceneCorners(scene);
    data.camera.fx_px = 0.0;
    EXPECT_EQ(SolveReprojection(data, {}).status, SolveStatus::kInvalidInput);
  }
  {
    SolverOptions options;
    options.reprojection->loss_scale_px = -1.0;
    EXPECT_EQ(SolveReprojection(sim::SceneCorners(scene), options).status,
              SolveStatus::kInvalidInput);
  }
  {
    CornerDataset data = sim::SceneCorners(scene);
    data.samples.resize(2);
    EXPECT_EQ(SolveReprojection(data, {}).status, SolveStatus::kInvalidInput);
  }
  {
    std::mt19937_64 rng2(test::TestSeed());
    const sim::Scene single = sim::SynthesizeSingleAxisScene({}, Eigen::Vector3d(0.2, 0.1, 1), rng2);
    const HandEyeResult r = SolveReprojection(sim::SceneCorners(single), {});
    EXPECT_EQ(r.status, SolveStatus::kDegenerate) << r.message;
  }
}

}  // namespace
}  // namespace handeye
