// AX = ZB on absolute poses (lib/solvers/robot_world.h): the closed form and the maximum-
// likelihood fit recover noise-free data to 1e-9 in both setups, the fit's Jacobian matches central
// differences, the estimated noise levels match the injected ones, and bad input is refused.
#include <gtest/gtest.h>

#include <random>

#include "handeye/sim/scene.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/robot_world.h"
#include "handeye/solvers/validate.h"
#include "handeye/test/matchers.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

struct Stations {
  std::vector<Pose> hands, cams;
  Pose x, w;  // the truth
};

Stations FromScene(const sim::Scene& scene) {
  Stations s;
  for (const PoseSample& p : test::MeasuredSamples(scene)) {
    s.hands.push_back(WorldFromHand(p, scene.options.setup));
    s.cams.push_back(p.cam_from_target);
  }
  const bool eih = scene.options.setup == Setup::kEyeInHand;
  s.x = eih ? scene.options.flange_from_cam : scene.options.base_from_cam;
  s.w = eih ? scene.options.base_from_target : scene.options.flange_from_target;
  return s;
}

class RobotWorldNoiseFree : public ::testing::TestWithParam<Setup> {};

TEST_P(RobotWorldNoiseFree, ClosedFormAndFitRecoverBothMounts) {
  std::mt19937_64 rng(test::TestSeed());
  for (int samples : {3, 20, 1000}) {
    SCOPED_TRACE(samples);
    sim::SceneOptions o;
    o.setup = GetParam();
    o.samples = samples;
    const Stations s = FromScene(sim::SynthesizeScene(o, rng));
    Pose x, w;
    std::string why;
    ASSERT_TRUE(RobotWorldClosedForm(s.hands, s.cams, &x, &w, &why)) << why;
    EXPECT_TRUE(test::IsNearPose(x, s.x, 1e-9, 1e-9));
    EXPECT_TRUE(test::IsNearPose(w, s.w, 1e-9, 1e-9));
    // From a start 2 deg and 2 cm off, the fit returns to the truth.
    const Pose off = MakePose(ExpSO3(Eigen::Vector3d(1, -1, 0.5).normalized() * 2.0 * kRadPerDeg),
                              Eigen::Vector3d(0.02, -0.01, 0.01));
    const RobotWorldFit fit = FitRobotWorld(s.hands, s.cams, x * off, off * w);
    ASSERT_TRUE(fit.ok) << fit.message;
    EXPECT_TRUE(test::IsNearPose(fit.hand_from_cam, s.x, 1e-9, 1e-9));
    EXPECT_TRUE(test::IsNearPose(fit.world_from_target, s.w, 1e-9, 1e-9));
    EXPECT_EQ(fit.residuals.size(), s.hands.size());
  }
}

INSTANTIATE_TEST_SUITE_P(RobotWorld, RobotWorldNoiseFree,
                         ::testing::Values(Setup::kEyeInHand, Setup::kEyeToHand));

// The analytic information J^T Sigma^-1 J against the one from central differences of the model's
// residuals (written out here from the definition in robot_world.h).
TEST(RobotWorld, InformationMatchesNumericJacobians) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions o;
  o.samples = 6;
  const Stations s = FromScene(sim::SynthesizeScene(o, rng));
  const double sr = 0.01, st = 0.002;
  const Matrix12d analytic = RobotWorldInformation(s.hands, s.x, s.w, sr, st);
  // Residual of station i at the perturbed mounts, as the model defines it.
  auto residual = [&](const Eigen::Matrix<double, 12, 1>& d, std::size_t i) {
    const Pose x = MakePose(s.x.linear() * ExpSO3(d.segment<3>(0)), s.x.translation() + d.segment<3>(3));
    const Pose w = MakePose(s.w.linear() * ExpSO3(d.segment<3>(6)), s.w.translation() + d.segment<3>(9));
    const Pose pred = x.inverse() * s.hands[i].inverse() * w;
    Eigen::Matrix<double, 6, 1> r;
    r << LogSO3(pred.linear().transpose() * s.cams[i].linear()) / sr,
        (s.cams[i].translation() - pred.translation()) / st;
    return r;
  };
  Matrix12d numeric = Matrix12d::Zero();
  const double h = 1e-6;
  for (std::size_t i = 0; i < s.hands.size(); ++i) {
    Eigen::Matrix<double, 6, 12> j;
    for (int p = 0; p < 12; ++p) {
      Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
      d[p] = h;
      const Eigen::Matrix<double, 6, 1> plus = residual(d, i);
      d[p] = -h;
      j.col(p) = (plus - residual(d, i)) / (2.0 * h);
    }
    numeric += j.transpose() * j;
  }
  EXPECT_LT((analytic - numeric).norm(), 1e-6 * analytic.norm());
}

TEST(RobotWorld, EstimatedNoiseLevelsMatchTheInjectedOnes) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions o;
  o.samples = 2000;
  sim::Scene scene = sim::SynthesizeScene(o, rng);
  sim::NoiseOptions noise;
  noise.target_rotation_sigma_deg = 0.05;
  noise.target_translation_sigma_m = 0.0005;
  sim::AddNoise(noise, rng, &scene);
  const Stations s = FromScene(scene);
  Pose x, w;
  std::string why;
  ASSERT_TRUE(RobotWorldClosedForm(s.hands, s.cams, &x, &w, &why)) << why;
  const RobotWorldFit fit = FitRobotWorld(s.hands, s.cams, x, w);
  ASSERT_TRUE(fit.ok) << fit.message;
  EXPECT_TRUE(fit.converged) << fit.message;
  // 3 x 2000 squared residuals per level: relative standard error of sigma 1/sqrt(2 * 6000) =
  // 0.9 %; 4 % is four of them plus the leverage left over.
  EXPECT_NEAR(fit.rotation_sigma_rad / (0.05 * kRadPerDeg), 1.0, 0.04);
  EXPECT_NEAR(fit.translation_sigma_m / 0.0005, 1.0, 0.04);
  EXPECT_EQ(fit.dof, 6 * 2000 - 12);
}

// PnP-like target poses: the translation noise larger along the camera's z (depth) than across.
void AddAnisotropicTranslationNoise(const Eigen::Vector3d& sigma_m, std::mt19937_64& rng,
                                    std::vector<Pose>* cams) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Pose& c : *cams)
    for (int k = 0; k < 3; ++k) c.translation()[k] += sigma_m[k] * normal(rng);
}

// The per-camera-axis translation levels: 0.3, 0.3, 1.5 mm are recovered from 2000 stations
// with 0.05 deg of rotation noise (relative standard error of each translation sigma
// 1/sqrt(2 * 2000) = 1.6 %; 6 % is about four of them).
TEST(RobotWorld, TranslationLevelsPerCameraAxisMatchTheInjectedOnes) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions o;
  o.samples = 2000;
  sim::Scene scene = sim::SynthesizeScene(o, rng);
  sim::NoiseOptions noise;
  noise.target_rotation_sigma_deg = 0.05;
  sim::AddNoise(noise, rng, &scene);
  Stations s = FromScene(scene);
  const Eigen::Vector3d sigma(0.0003, 0.0003, 0.0015);
  AddAnisotropicTranslationNoise(sigma, rng, &s.cams);
  Pose x, w;
  std::string why;
  ASSERT_TRUE(RobotWorldClosedForm(s.hands, s.cams, &x, &w, &why)) << why;
  const RobotWorldFit fit = FitRobotWorld(s.hands, s.cams, x, w);
  ASSERT_TRUE(fit.ok) << fit.message;
  EXPECT_TRUE(fit.converged) << fit.message;
  EXPECT_TRUE(fit.translation_per_axis);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit.translation_axis_sigma_m[k] / sigma[k], 1.0, 0.06) << k;
  EXPECT_NEAR(fit.rotation_sigma_rad / (0.05 * kRadPerDeg), 1.0, 0.04);
}

// Per-axis levels from 10 stations on (kPerAxisMinStations): over 100 seeded trials at n = 10 and
// 12 no level collapses (each stays above 0.1 of the injected sigma; a chi-square with the ~8
// degrees of freedom of one axis falls that low with probability below 1e-6).
TEST(RobotWorld, PerAxisLevelsDoNotCollapseWithFewStations) {
  for (int n : {10, 12}) {
    SCOPED_TRACE(n);
    std::mt19937_64 rng(test::TestSeed() + static_cast<std::uint64_t>(n));
    for (int t = 0; t < 100; ++t) {
      sim::SceneOptions o;
      o.samples = n;
      sim::Scene scene = sim::SynthesizeScene(o, rng);
      sim::NoiseOptions noise;
      noise.target_rotation_sigma_deg = 0.05;
      noise.target_translation_sigma_m = 0.0005;
      sim::AddNoise(noise, rng, &scene);
      const HandEyeResult r = SolveRobotWorld(test::MeasuredSamples(scene), {});
      ASSERT_TRUE(r.usable()) << "trial " << t << ": " << r.message;
      ASSERT_TRUE(r.robot_world.has_value());
      EXPECT_TRUE(r.robot_world->translation_per_axis);
      for (double level : r.robot_world->translation_axis_sigma_m)
        EXPECT_GT(level, 0.1 * 0.0005) << "trial " << t << ": " << r.message;
      EXPECT_GT(r.robot_world->rotation_sigma_rad, 0.1 * 0.05 * kRadPerDeg) << "trial " << t;
    }
  }
}

TEST(RobotWorld, RefusesTooFewStationsAndBadOptions) {
  std::vector<Pose> two(2, Pose::Identity());
  Pose x, w;
  std::string why;
  EXPECT_FALSE(RobotWorldClosedForm(two, two, &x, &w, &why));
  EXPECT_NE(why.find("at least 3"), std::string::npos) << why;
  EXPECT_FALSE(FitRobotWorld(two, two, x, w).ok);
  RobotWorldOptions o;
  o.rotation_sigma_rad = 0.001;  // one known level without the other
  std::vector<Pose> three(3, Pose::Identity());
  const RobotWorldFit fit = FitRobotWorld(three, three, x, w, o);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.message.find("both known noise levels"), std::string::npos) << fit.message;
  // Every rotation the same: the Kronecker sum has a repeated top singular value.
  EXPECT_FALSE(RobotWorldClosedForm(three, three, &x, &w, &why));
  EXPECT_NE(why.find("singular values"), std::string::npos) << why;
}

// Every AX = ZB registry method (ours and OpenCV's Shah and Li), through the registry as
// `handeye calibrate` runs it: both mounts to 1e-9 on noise-free data, in both setups.
class AxZbMethods : public ::testing::TestWithParam<std::tuple<std::string, Setup>> {};

TEST_P(AxZbMethods, RecoverBothMountsNoiseFree) {
  const auto& [name, setup] = GetParam();
  const MethodInfo* m = FindMethod(name);
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->estimates_target_mount);
  std::mt19937_64 rng(test::TestSeed());
  for (int samples : {3, 20, 500}) {
    SCOPED_TRACE(samples);
    sim::SceneOptions o;
    o.setup = setup;
    o.samples = samples;
    const sim::Scene scene = sim::SynthesizeScene(o, rng);
    SolverOptions options;
    options.setup = setup;
    const HandEyeResult r = m->solve(test::MeasuredSamples(scene), options);
    ASSERT_TRUE(r.usable()) << r.message;
    const Stations s = FromScene(scene);
    EXPECT_TRUE(test::IsNearPose(r.camera_mount(), s.x, 1e-9, 1e-9));
    EXPECT_TRUE(test::IsNearPose(r.target_mount(), s.w, 1e-9, 1e-9));
    EXPECT_EQ(r.residuals.size(), static_cast<std::size_t>(samples));
    if (name == "robot-world") {
      ASSERT_TRUE(r.robot_world.has_value());
      EXPECT_EQ(r.robot_world->residuals.size(), static_cast<std::size_t>(samples));
      EXPECT_TRUE(r.uncertainty.available);
      EXPECT_TRUE(r.target_uncertainty.available);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RobotWorld, AxZbMethods,
                         ::testing::Combine(::testing::Values("robot-world", "opencv-shah", "opencv-li"),
                                            ::testing::Values(Setup::kEyeInHand, Setup::kEyeToHand)),
                         [](const auto& info) {
                           std::string n = std::get<0>(info.param) +
                                           (std::get<1>(info.param) == Setup::kEyeInHand ? "_eih" : "_eth");
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// With the model's noise on the target poses, the maximum likelihood's error stays within three
// of its own reported 1-sigma (per mount, rotation and translation), and the 1-sigma itself is
// of the size the injected noise gives (the bound of RobotWorldInformation at the truth, within
// the 4 % the noise estimate from 6 n residuals carries at n = 200).
TEST(RobotWorld, NoisyErrorIsWithinItsReportedSigmaOfTheInjectedNoise) {
  std::mt19937_64 rng(test::TestSeed());
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(ToString(setup));
    sim::SceneOptions o;
    o.setup = setup;
    o.samples = 200;
    sim::Scene scene = sim::SynthesizeScene(o, rng);
    sim::NoiseOptions noise;
    noise.target_rotation_sigma_deg = 0.05;
    noise.target_translation_sigma_m = 0.0005;
    sim::AddNoise(noise, rng, &scene);
    SolverOptions options;
    options.setup = setup;
    const HandEyeResult r = SolveRobotWorld(test::MeasuredSamples(scene), options);
    ASSERT_TRUE(r.usable()) << r.message;
    const Stations s = FromScene(scene);
    const Matrix12d crb = RobotWorldInformation(s.hands, s.x, s.w, 0.05 * kRadPerDeg, 0.0005).inverse();
    const struct {
      const char* name;
      double error, reported, bound;
    } rows[] = {
        {"camera rotation", RotationDistanceRad(r.camera_mount(), s.x),
         r.uncertainty.rotation_sigma_deg * kRadPerDeg, std::sqrt(crb.block<3, 3>(0, 0).trace())},
        {"camera translation", TranslationDistanceM(r.camera_mount(), s.x),
         r.uncertainty.translation_sigma_m, std::sqrt(crb.block<3, 3>(3, 3).trace())},
        {"target rotation", RotationDistanceRad(r.target_mount(), s.w),
         r.target_uncertainty.rotation_sigma_deg * kRadPerDeg, std::sqrt(crb.block<3, 3>(6, 6).trace())},
        {"target translation", TranslationDistanceM(r.target_mount(), s.w),
         r.target_uncertainty.translation_sigma_m, std::sqrt(crb.block<3, 3>(9, 9).trace())},
    };
    for (const auto& row : rows) {
      SCOPED_TRACE(row.name);
      // |error| of a 3-dof Gaussian with RMS `reported`: above 3 of it with probability < 1e-3.
      EXPECT_LT(row.error, 3.0 * row.reported);
      EXPECT_NEAR(row.reported / row.bound, 1.0, 0.08);
    }
  }
}

// With 3 or 4 stations the translation residuals alone can be fitted exactly (3 n <= 12
// parameters), so each level on its own is not estimable: the fit keeps the closed form's ratio
// and estimates one scale. Every seeded trial at n = 3, 4 and 5 gives a usable answer with finite
// levels above the noise-free floor.
TEST(RobotWorld, FewStationsWithNoiseStayUsable) {
  for (int n : {3, 4, 5}) {
    SCOPED_TRACE(n);
    std::mt19937_64 rng(test::TestSeed() + static_cast<std::uint64_t>(n));
    for (int t = 0; t < 100; ++t) {
      sim::SceneOptions o;
      o.samples = n;
      sim::Scene scene = sim::SynthesizeScene(o, rng);
      sim::NoiseOptions noise;
      noise.target_rotation_sigma_deg = 0.05;
      noise.target_translation_sigma_m = 0.0005;
      sim::AddNoise(noise, rng, &scene);
      const HandEyeResult r = SolveRobotWorld(test::MeasuredSamples(scene), {});
      ASSERT_TRUE(r.usable()) << "trial " << t << ": " << r.message;
      ASSERT_TRUE(r.robot_world.has_value());
      EXPECT_GT(r.robot_world->translation_sigma_m, 1e-9) << "trial " << t;
      EXPECT_GT(r.robot_world->rotation_sigma_rad, 1e-9) << "trial " << t;
    }
  }
}

TEST(RobotWorld, BadOptionsAreInvalidInputNamingTheOption) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions o;
  o.samples = 10;
  const sim::Scene scene = sim::SynthesizeScene(o, rng);
  SolverOptions options;
  options.robot_world->max_iterations = 0;
  HandEyeResult r = SolveRobotWorld(test::MeasuredSamples(scene), options);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("max_iterations"), std::string::npos) << r.message;
  options = {};
  options.robot_world->translation_sigma_m = 0.001;  // one known level without the other
  r = SolveRobotWorld(test::MeasuredSamples(scene), options);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("both known noise levels"), std::string::npos) << r.message;
}

// Known noise levels are used as given: the 1-sigma is then the bound at the estimate.
TEST(RobotWorld, KnownNoiseLevelsAreUsedAsGiven) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions o;
  o.samples = 50;
  sim::Scene scene = sim::SynthesizeScene(o, rng);
  sim::NoiseOptions noise;
  noise.target_rotation_sigma_deg = 0.05;
  noise.target_translation_sigma_m = 0.0005;
  sim::AddNoise(noise, rng, &scene);
  SolverOptions options;
  options.robot_world->rotation_sigma_rad = 0.1 * kRadPerDeg;
  options.robot_world->translation_sigma_m = 0.002;
  const HandEyeResult r = SolveRobotWorld(test::MeasuredSamples(scene), options);
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_TRUE(r.robot_world.has_value());
  EXPECT_FALSE(r.robot_world->noise_estimated);
  EXPECT_DOUBLE_EQ(r.robot_world->translation_sigma_m, 0.002);
  EXPECT_NEAR(r.robot_world->rotation_sigma_rad, 0.1 * kRadPerDeg, 1e-15);
}

}  // namespace
}  // namespace handeye
