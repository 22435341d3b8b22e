// Our linear-time Tsai-Lenz and Park-Martin (lib/solvers/linear.h): the pair sets, agreement with
// OpenCV's cv::calibrateHandEye on the same (all) pairs, noise-free recovery with the linear-time
// pair set on a long recording in both setups, and the rotation filters. The noise-free, eye-to-
// hand, order and noise tests every pose method gets are in baselines_test.cpp (EveryBaseline).
#include <gtest/gtest.h>

#include <random>

#include "handeye/sim/scene.h"
#include "handeye/solvers/baselines.h"
#include "handeye/solvers/linear.h"
#include "handeye/solvers/robot_world.h"
#include "handeye/test/matchers.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

TEST(MotionPairs, CountsAndAutoSwitch) {
  MotionPairOptions o;
  const std::size_t n = 50;
  o.pairs = MotionPairs::kConsecutive;
  EXPECT_EQ(MotionPairIndices(n, o).size(), n - 1);
  o.pairs = MotionPairs::kStar;
  EXPECT_EQ(MotionPairIndices(n, o).size(), n - 1);
  o.pairs = MotionPairs::kStarConsecutive;
  const auto both = MotionPairIndices(n, o);
  EXPECT_EQ(both.size(), 2 * n - 4);  // the two consecutive pairs through the star centre overlap
  for (const auto& [i, j] : both) EXPECT_LT(i, j);
  o.pairs = MotionPairs::kAll;
  EXPECT_EQ(MotionPairIndices(n, o).size(), n * (n - 1) / 2);
  o.pairs = MotionPairs::kAuto;
  o.auto_all_max_samples = 49;
  EXPECT_EQ(MotionPairIndices(n, o).size(), 2 * n - 4);
  o.auto_all_max_samples = 50;
  EXPECT_EQ(MotionPairIndices(n, o).size(), n * (n - 1) / 2);
  MotionPairs parsed;
  for (MotionPairs p : {MotionPairs::kAuto, MotionPairs::kConsecutive, MotionPairs::kStar,
                        MotionPairs::kStarConsecutive, MotionPairs::kAll}) {
    ASSERT_TRUE(ParseMotionPairs(ToString(p), &parsed));
    EXPECT_EQ(parsed, p);
  }
  EXPECT_FALSE(ParseMotionPairs("every", &parsed));
}

// OpenCV 4.6 uses every pair and no filter: ours with kAll and the filters off must give the same
// answer to rounding on noisy data. Motions below 120 deg, where OpenCV's rot2quatMinimal keeps
// the scalar part positive as ours does; the OpenCV adapter's conditioning is off.
TEST(LinearTsaiPark, AgreesWithOpenCvOnTheSamePairs) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions scene_options;
  scene_options.max_roll_deg = 30.0;
  sim::Scene scene = sim::SynthesizeScene(scene_options, rng);
  sim::NoiseOptions noise;
  noise.target_rotation_sigma_deg = 0.1;
  noise.target_translation_sigma_m = 0.001;
  sim::AddNoise(noise, rng, &scene);
  const std::vector<PoseSample> samples = test::MeasuredSamples(scene);
  SolverOptions options;
  options.opencv_condition_rotation = false;
  options.motion_pairs->pairs = MotionPairs::kAll;
  options.motion_pairs->min_pair_rotation_deg = 0.0;
  options.motion_pairs->max_pair_rotation_margin_deg = 0.0;
  const struct {
    HandEyeResult ours, theirs;
  } cases[] = {{SolveTsai(samples, options), SolveOpenCv(samples, OpenCvMethod::kTsai, options)},
               {SolvePark(samples, options), SolveOpenCv(samples, OpenCvMethod::kPark, options)}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.ours.method);
    ASSERT_TRUE(c.ours.usable()) << c.ours.message;
    ASSERT_TRUE(c.theirs.usable()) << c.theirs.message;
    // Same equations, different factorisations (normal equations vs SVD): agreement to ~1e-12
    // times the condition number; 1e-9 leaves margin. The noisy answer is far from the truth
    // (0.1 deg noise), so this is agreement, not recovery.
    EXPECT_TRUE(test::IsNearPose(c.ours.flange_from_cam, c.theirs.flange_from_cam, 1e-9, 1e-9));
    EXPECT_GT(TranslationDistanceM(c.ours.flange_from_cam, scene.options.flange_from_cam), 1e-6);
  }
}

class LongRecording : public ::testing::TestWithParam<Setup> {};

TEST_P(LongRecording, NoiseFreeRecoveryWithLinearTimePairs) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions scene_options;
  scene_options.setup = GetParam();
  scene_options.samples = 1000;
  const sim::Scene scene = sim::SynthesizeScene(scene_options, rng);
  SolverOptions options;
  options.setup = GetParam();  // kAuto: 1000 > 200 samples, star + consecutive
  for (auto solve : {&SolveTsai, &SolvePark}) {
    const HandEyeResult r = solve(test::MeasuredSamples(scene), options);
    SCOPED_TRACE(r.method);
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_NE(r.message.find("star+consecutive"), std::string::npos) << r.message;
    EXPECT_TRUE(test::IsNearPose(r.camera_mount(), test::TrueCameraMount(scene), 1e-9, 1e-9));
  }
}

INSTANTIATE_TEST_SUITE_P(LinearTsaiPark, LongRecording,
                         ::testing::Values(Setup::kEyeInHand, Setup::kEyeToHand));

// The default above auto_all_max_samples: the star + consecutive estimate refined over the
// absolute poses by the AX = ZB maximum likelihood, so it lands on robot-world's optimum; an
// explicit --pairs star+consecutive is the closed form alone.
TEST(LinearTsaiPark, DefaultAboveTheAllPairsLimitIsRefinedOverTheAbsolutePoses) {
  std::mt19937_64 rng(test::TestSeed());
  sim::SceneOptions scene_options;
  scene_options.samples = 500;
  sim::Scene scene = sim::SynthesizeScene(scene_options, rng);
  sim::NoiseOptions noise;
  noise.target_rotation_sigma_deg = 0.05;
  noise.target_translation_sigma_m = 0.0005;
  sim::AddNoise(noise, rng, &scene);
  const std::vector<PoseSample> samples = test::MeasuredSamples(scene);
  const HandEyeResult ml = SolveRobotWorld(samples, {});
  ASSERT_TRUE(ml.usable()) << ml.message;
  SolverOptions star;
  star.motion_pairs->pairs = MotionPairs::kStarConsecutive;
  for (auto solve : {&SolveTsai, &SolvePark}) {
    const HandEyeResult r = solve(samples, {});
    SCOPED_TRACE(r.method);
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_NE(r.message.find("refined by the maximum likelihood"), std::string::npos) << r.message;
    // The same optimum from two starts: equal far below its 1-sigma (1e-3 of it).
    EXPECT_TRUE(test::IsNearPose(r.camera_mount(), ml.camera_mount(),
                                 1e-3 * ml.uncertainty.rotation_sigma_deg * 3.14159265358979323846 / 180.0,
                                 1e-3 * ml.uncertainty.translation_sigma_m));
    const HandEyeResult s = solve(samples, star);
    ASSERT_TRUE(s.usable()) << s.message;
    EXPECT_EQ(s.message.find("refined"), std::string::npos) << s.message;
  }
}

TEST(LinearTsaiPark, SmallRotationFilterAndBadOptions) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizeScene({}, rng);
  SolverOptions options;
  // Tsai keeps pairs rotating by [min, 180 - margin] = [89.9, 90.1] deg: of the 19 consecutive
  // pairs of random views (10-180 deg apart), fewer than two fall in that window.
  options.motion_pairs->pairs = MotionPairs::kConsecutive;
  options.motion_pairs->min_pair_rotation_deg = 89.9;
  options.motion_pairs->max_pair_rotation_margin_deg = 89.9;
  const HandEyeResult tsai = SolveTsai(test::MeasuredSamples(scene), options);
  EXPECT_EQ(tsai.status, SolveStatus::kDegenerate) << tsai.message;
  EXPECT_NE(tsai.message.find("motion pairs"), std::string::npos) << tsai.message;
  options.motion_pairs->min_pair_rotation_deg = -1.0;
  EXPECT_EQ(SolvePark(test::MeasuredSamples(scene), options).status, SolveStatus::kInvalidInput);
}

}  // namespace
}  // namespace handeye
