// Every baseline on simulated data: noise-free recovery to 1e-9, order invariance, eye-to-hand,
// and errors under noise bounded by a multiple of the injected sigma.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "handeye/sim/scene.h"
#include "handeye/solvers/baselines.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/matchers.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class EveryBaseline : public ::testing::TestWithParam<std::string> {
 protected:
  const MethodInfo& method() const { return *FindMethod(GetParam()); }
};

std::vector<std::string> BaselineNames() {
  std::vector<std::string> names;
  for (const MethodInfo& m : Methods())
    if (m.input == MethodInput::kTargetPoses && !m.needs_plan) names.push_back(m.name);
  return names;
}

TEST_P(EveryBaseline, RecoversNoiseFreeEyeInHandToMachinePrecision) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizeScene({}, rng);
  const HandEyeResult r = method().solve(test::MeasuredSamples(scene), {});
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_EQ(r.setup, Setup::kEyeInHand);
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, scene.options.flange_from_cam, 1e-9, 1e-9));
  EXPECT_TRUE(test::IsNearPose(r.base_from_target, scene.options.base_from_target, 1e-9, 1e-9));
  ASSERT_EQ(r.residuals.size(), scene.samples.size());
  for (const SampleResidual& res : r.residuals) {
    EXPECT_LE(res.translation_m, 1e-9) << res.id;
    EXPECT_LE(res.rotation_deg, 1e-7) << res.id;
  }
}

TEST_P(EveryBaseline, RecoversNoiseFreeEyeToHandToMachinePrecision) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions options;
  options.setup = Setup::kEyeToHand;
  const sim::Scene scene = sim::SynthesizeScene(options, rng);
  SolverOptions solver;
  solver.setup = Setup::kEyeToHand;
  const HandEyeResult r = method().solve(test::MeasuredSamples(scene), solver);
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_EQ(r.setup, Setup::kEyeToHand);
  EXPECT_TRUE(test::IsNearPose(r.base_from_cam, scene.options.base_from_cam, 1e-9, 1e-9));
  EXPECT_TRUE(test::IsNearPose(r.flange_from_target, scene.options.flange_from_target, 1e-9, 1e-9));
}

TEST_P(EveryBaseline, AnswerDoesNotDependOnSampleOrder) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Scene scene = sim::SynthesizeScene({}, rng);
  std::vector<PoseSample> samples = test::MeasuredSamples(scene);
  std::vector<PoseSample> shuffled = samples;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  // Noise-free: exactly the same answer in any order.
  const HandEyeResult a = method().solve(samples, {});
  const HandEyeResult b = method().solve(shuffled, {});
  ASSERT_TRUE(a.usable() && b.usable()) << a.message << " / " << b.message;
  EXPECT_TRUE(test::IsNearPose(a.flange_from_cam, b.flange_from_cam, 1e-9, 1e-9));
  // With noise, OpenCV forms each pair (i, j) in list order, and the pair (j, i) weighs the
  // translation equations by a different R_A once R_X is noisy; ViSP's VVS stops at a threshold.
  // Measured (2026-12-13): order changes the answer by at most 0.07 sigma_t and 0.01 sigma_r.
  // Asserted: below 0.2 sigma, i.e. far inside the error the noise itself causes.
  const double sigma_r_rad = 0.05 * kDegToRad, sigma_t_m = 0.0005;
  sim::NoiseOptions noise;
  noise.target_rotation_sigma_deg = 0.05;
  noise.target_translation_sigma_m = sigma_t_m;
  sim::AddNoise(noise, rng, &scene);
  samples = test::MeasuredSamples(scene);
  std::map<std::string, PoseSample> by_id;
  for (const PoseSample& s : samples) by_id[s.id] = s;
  for (PoseSample& s : shuffled) s = by_id.at(s.id);
  const HandEyeResult c = method().solve(samples, {});
  const HandEyeResult d = method().solve(shuffled, {});
  ASSERT_TRUE(c.usable() && d.usable()) << c.message << " / " << d.message;
  EXPECT_TRUE(test::IsNearPose(c.flange_from_cam, d.flange_from_cam, 0.2 * sigma_r_rad, 0.2 * sigma_t_m));
}

// The trap the conditioning guards: a camera looking down in eye-to-hand has a hand-eye rotation
// near 180 deg, where OpenCV 4.6's Tsai (tan(theta/2) parameters), Horaud and Daniilidis
// (quaternion signs, CV #24871) return a wrong rotation with no error. As OpenCV comes, at least
// one of them fails on this noise-free scene; conditioned, all recover it (test above).
TEST(OpenCvConditioning, RawOpenCvFailsNearHalfTurnAndConditionedDoesNot) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions options;
  options.setup = Setup::kEyeToHand;
  const sim::Scene scene = sim::SynthesizeScene(options, rng);
  ASSERT_GT(RotationDistanceRad(Pose::Identity(), scene.base_from_cam), 170.0 * kDegToRad);
  SolverOptions raw;
  raw.setup = Setup::kEyeToHand;
  raw.opencv_condition_rotation = false;
  SolverOptions conditioned = raw;
  conditioned.opencv_condition_rotation = true;
  int raw_failures = 0;
  for (OpenCvMethod m : {OpenCvMethod::kTsai, OpenCvMethod::kHoraud, OpenCvMethod::kDaniilidis}) {
    const HandEyeResult r = SolveOpenCv(test::MeasuredSamples(scene), m, raw);
    if (!r.usable() || RotationDistanceRad(r.base_from_cam, scene.base_from_cam) > 1e-6) ++raw_failures;
    const HandEyeResult c = SolveOpenCv(test::MeasuredSamples(scene), m, conditioned);
    ASSERT_TRUE(c.usable()) << c.message;
    EXPECT_TRUE(test::IsNearPose(c.base_from_cam, scene.base_from_cam, 1e-9, 1e-9));
  }
  EXPECT_GE(raw_failures, 1);
}

// Errors under noise. Noise on cam_from_target: sigma_r per axis, sigma_t per axis, 20 stations,
// 50 seeded trials, sigma_r = 0.05 deg, sigma_t = 0.5 mm. A solver that ignored the data would be
// off by degrees and centimetres, i.e. hundreds of sigma.
// Reference run, 2026-12-13 (OpenCV 4.6.0, ViSP 3.5.0; ratios error / sigma, median and p95):
//   opencv-tsai 0.73 1.25 | 0.74 1.69     opencv-park 0.50 1.04 | 0.87 1.93
//   opencv-horaud 0.52 1.21 | 0.75 1.69   opencv-andreff 0.54 1.40 | 1.33 3.23
//   opencv-daniilidis 0.55 0.99 | 0.78 1.78   visp 0.62 1.34 | 0.71 1.69
// (rotation | translation). One set of factors for all methods, about 1.4x the worst of them.
constexpr double kRotMedianFactor = 1.0, kRotP95Factor = 2.0;
constexpr double kTransMedianFactor = 2.0, kTransP95Factor = 4.5;

struct ErrorStats {
  double rot_median_deg, rot_p95_deg, trans_median_m, trans_p95_m;
};

ErrorStats RunTrials(const MethodInfo& method, double sigma_r_deg, double sigma_t_m, int trials,
                     std::uint64_t seed) {
  std::vector<double> rot, trans;
  std::mt19937_64 rng(seed);
  for (int k = 0; k < trials; ++k) {
    sim::Scene scene = sim::SynthesizeScene({}, rng);
    sim::NoiseOptions noise;
    noise.target_rotation_sigma_deg = sigma_r_deg;
    noise.target_translation_sigma_m = sigma_t_m;
    sim::AddNoise(noise, rng, &scene);
    const HandEyeResult r = method.solve(test::MeasuredSamples(scene), {});
    EXPECT_TRUE(r.usable()) << r.message;
    rot.push_back(RotationDistanceRad(r.flange_from_cam, scene.options.flange_from_cam) / kDegToRad);
    trans.push_back(TranslationDistanceM(r.flange_from_cam, scene.options.flange_from_cam));
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  return {quantile(rot, 0.5), quantile(rot, 0.95), quantile(trans, 0.5), quantile(trans, 0.95)};
}

TEST_P(EveryBaseline, ErrorUnderNoiseIsBoundedByTheInjectedSigma) {
  const double sigma_r_deg = 0.05, sigma_t_m = 0.0005;
  const ErrorStats s = RunTrials(method(), sigma_r_deg, sigma_t_m, 50, test::TestSeed());
  RecordProperty("rot_median_over_sigma", std::to_string(s.rot_median_deg / sigma_r_deg));
  RecordProperty("rot_p95_over_sigma", std::to_string(s.rot_p95_deg / sigma_r_deg));
  RecordProperty("trans_median_over_sigma", std::to_string(s.trans_median_m / sigma_t_m));
  RecordProperty("trans_p95_over_sigma", std::to_string(s.trans_p95_m / sigma_t_m));
  EXPECT_LE(s.rot_median_deg, kRotMedianFactor * sigma_r_deg);
  EXPECT_LE(s.rot_p95_deg, kRotP95Factor * sigma_r_deg);
  EXPECT_LE(s.trans_median_m, kTransMedianFactor * sigma_t_m);
  EXPECT_LE(s.trans_p95_m, kTransP95Factor * sigma_t_m);
}

TEST_P(EveryBaseline, ErrorScalesWithNoise) {
  // STYLE.md: the mean error at 2 sigma is 1.5-2.5x the error at sigma for a solver that uses the
  // data; the same seed draws the same scenes and noise directions at both levels.
  const std::uint64_t seed = test::TestSeed();
  const ErrorStats a = RunTrials(method(), 0.05, 0.0005, 30, seed);
  const ErrorStats b = RunTrials(method(), 0.10, 0.0010, 30, seed);
  EXPECT_GE(b.rot_median_deg / a.rot_median_deg, 1.5);
  EXPECT_LE(b.rot_median_deg / a.rot_median_deg, 2.5);
  EXPECT_GE(b.trans_median_m / a.trans_median_m, 1.5);
  RecordProperty("trans_ratio", std::to_string(b.trans_median_m / a.trans_median_m));
  // Andreff's linear Kronecker solve is biased: its translation error grows faster than the noise
  // (measured 2.99x at 2 sigma, 2026-12-13); every other method stays linear.
  EXPECT_LE(b.trans_median_m / a.trans_median_m, GetParam() == "opencv-andreff" ? 3.5 : 2.5);
}

TEST_P(EveryBaseline, NeverPrints) {
  // The library never prints (ViSP 3.5 does, inside vpHandEyeCalibration::calibrate).
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizeScene({}, rng);
  ::testing::internal::CaptureStdout();
  const HandEyeResult r = method().solve(test::MeasuredSamples(scene), {});
  const std::string printed = ::testing::internal::GetCapturedStdout();
  EXPECT_TRUE(r.usable()) << r.message;
  EXPECT_EQ(printed, "");
}

INSTANTIATE_TEST_SUITE_P(Baselines, EveryBaseline, ::testing::ValuesIn(BaselineNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace handeye
