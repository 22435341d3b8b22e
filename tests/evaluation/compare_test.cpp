// The compare runner (compare.h) and the Monte Carlo runner (monte_carlo.h).
#include "handeye/evaluation/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/evaluation/monte_carlo.h"
#include "handeye/sim/scene.h"
#include "handeye/test/budget.h"
#include "handeye/test/seed.h"

namespace handeye::evaluation {
namespace {

std::vector<const MethodInfo*> AllMethods() {
  std::vector<const MethodInfo*> m;
  // Not the grid methods (planned motions only) nor the corner method (images only).
  for (const MethodInfo& info : Methods())
    if (!info.needs_plan && info.input != MethodInput::kCorners) m.push_back(&info);
  return m;
}

// A noise-free chessboard dataset in memory: target poses exact, truth known.
io::Dataset NoiseFreeDataset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const sim::Scene scene = sim::SynthesizeScene({}, rng);
  io::Dataset d;
  d.dir = "in-memory/noise-free";
  d.layout = "visp";
  d.board = scene.options.board;
  for (const sim::SimSample& s : scene.samples) {
    io::DatasetSample ds;
    ds.id = s.id;
    ds.base_from_flange = s.base_from_flange_true;
    ds.cam_from_target = s.cam_from_target_true;
    d.samples.push_back(ds);
  }
  io::Truth truth;
  truth.flange_from_cam = scene.flange_from_cam;
  truth.base_from_target = scene.base_from_target;
  d.truth = truth;
  return d;
}

TEST(CompareOnDataset, NoiseFreeEveryMethodRecoversTheTruthAndTheyAgree) {
  const io::Dataset d = NoiseFreeDataset(test::TestSeed());
  int calls = 0, last_done = 0;
  const std::vector<const MethodInfo*> methods = AllMethods();
  const DatasetComparison c = CompareOnDataset(d, methods, SolverOptions{}, CompareOptions{},
                                               [&](const Progress& p) { ++calls; last_done = p.done; EXPECT_EQ(p.total, static_cast<int>(methods.size())); });
  EXPECT_EQ(calls, static_cast<int>(methods.size()));
  EXPECT_EQ(last_done, calls);
  EXPECT_EQ(c.name, "noise-free");
  EXPECT_EQ(c.truth_points_source, "truth.yaml target pose and the board corners");
  ASSERT_EQ(c.runs.size(), methods.size());
  for (const MethodRun& run : c.runs) {
    SCOPED_TRACE("method=" + run.method);
    ASSERT_TRUE(run.ran) << run.not_run_reason;
    ASSERT_TRUE(run.result.usable()) << run.result.message;
    EXPECT_GT(run.wall_s, 0.0);
    ASSERT_TRUE(run.truth_error);
    // Noise-free input: machine precision on rotations of O(1 rad) and translations of O(0.1 m),
    // with a margin for the iterative methods' stopping tolerances (1e-13 relative steps) and the
    // error growth of OpenCV's SVD/QR pipelines: 1e-7 deg (2e-9 rad) and 1e-9 m.
    EXPECT_LT(run.truth_error->rotation_deg, 1e-7);
    EXPECT_LT(run.truth_error->translation_m, 1e-9);
    ASSERT_TRUE(run.point_spread);
    EXPECT_LT(run.point_spread->max_distance_m, 1e-9);
    ASSERT_TRUE(run.crossval);
    EXPECT_TRUE(run.crossval->ok) << run.crossval->message;
    EXPECT_LT(run.crossval->max_m, 1e-9);
    ASSERT_TRUE(run.point_accuracy);
    EXPECT_EQ(run.point_accuracy->samples.size(), d.samples.size());
    EXPECT_LT(run.point_accuracy->max_distance_m, 1e-9);
    EXPECT_FALSE(run.point_fluctuation);  // there is a truth
  }
  const std::size_t n = c.runs.size();
  ASSERT_EQ(c.agreement.size(), n * (n - 1) / 2);
  for (const Agreement& a : c.agreement) {
    EXPECT_LT(a.rotation_deg, 2e-7) << a.a << " vs " << a.b;
    EXPECT_LT(a.translation_m, 2e-9) << a.a << " vs " << a.b;
  }
}

TEST(CompareOnDataset, WithoutTruthTheReferencePointFluctuatesAroundItsMean) {
  io::Dataset d = NoiseFreeDataset(test::TestSeed());
  d.truth.reset();
  const DatasetComparison c = CompareOnDataset(d, {FindMethod("opencv-park")}, SolverOptions{});
  ASSERT_EQ(c.runs.size(), 1u);
  const MethodRun& run = c.runs.front();
  EXPECT_FALSE(run.truth_error);
  EXPECT_FALSE(run.point_accuracy);
  ASSERT_TRUE(run.point_fluctuation);
  EXPECT_EQ(run.point_fluctuation->point_id, 0);
  EXPECT_EQ(run.point_fluctuation->samples.size(), d.samples.size());
  EXPECT_LT(run.point_fluctuation->max_distance_m, 1e-9);
}

TEST(CompareOnDataset, ASkippedMethodIsNotRunWithTheGivenReasonAndTheOthersStillRun) {
  const io::Dataset d = NoiseFreeDataset(test::TestSeed());
  CompareOptions o;
  o.run_crossval = false;
  o.skip["opencv-tsai"] = "skipped for the test";
  const DatasetComparison c = CompareOnDataset(d, {FindMethod("opencv-tsai"), FindMethod("opencv-park")}, SolverOptions{}, o);
  ASSERT_EQ(c.runs.size(), 2u);
  EXPECT_FALSE(c.runs[0].ran);
  EXPECT_EQ(c.runs[0].not_run_reason, "skipped for the test");
  EXPECT_EQ(c.runs[0].method, "opencv-tsai");  // registry order kept
  EXPECT_TRUE(c.runs[1].ran);
  EXPECT_TRUE(c.runs[1].result.usable());
  EXPECT_TRUE(c.agreement.empty());  // only one method ran
}

TEST(WhyNotRun, NamesTheMissingInput) {
  DatasetInputs in;
  in.no_poses = "the dataset has no target poses (no pose_cPo files, no images)";
  FixedPointObservations fp;
  fp.point_source = "point files";
  fp.samples.resize(2);
  in.points = fp;
  SolverOptions o;
  const std::string park = WhyNotRun(*FindMethod("opencv-park"), in, o);
  EXPECT_NE(park.find("needs target poses"), std::string::npos) << park;
  EXPECT_NE(park.find("no pose_cPo files"), std::string::npos) << park;
  const std::string a = WhyNotRun(*FindMethod("method-a"), in, o);
  EXPECT_NE(a.find("besides the points"), std::string::npos) << a;
  const std::string y = WhyNotRun(*FindMethod("yang2025"), in, o);
  EXPECT_NE(y.find("only 2 samples have fixed points; at least 3"), std::string::npos) << y;
  in.points->samples.resize(3);
  EXPECT_EQ(WhyNotRun(*FindMethod("yang2025"), in, o), "");
}

TEST(StatsOf, MedianAndPercentileInterpolateBetweenOrderStatistics) {
  const ErrorStats s = StatsOf({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);  // position 0.95 * 3 = 2.85 between 3 and 4
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(StatsOf({}).count, 0);
}

TEST(RunMonteCarlo, DeterministicBoundScalesWithNoiseAndStatisticsAreOrdered) {
  MonteCarloOptions o;
  o.trials = test::Trials(4, 2);  // 2 under the sanitizers (test/budget.h): 150 s there instead of 300
  o.noise_levels = {0.5, 1.0};
  o.scene.outlier_count = 0;
  o.seed = test::TestSeed();
  // One method of each input kind: target poses, fixed points, corner pixels.
  const std::vector<const MethodInfo*> methods = {FindMethod("opencv-park"), FindMethod("method-b"),
                                                  FindMethod("reprojection")};
  int calls = 0;
  const MonteCarloResult r = RunMonteCarlo(methods, o, [&](const Progress& p) { ++calls; EXPECT_EQ(p.total, 2 * o.trials); });
  EXPECT_EQ(calls, 2 * o.trials);
  ASSERT_EQ(r.methods.size(), 3u);
  ASSERT_EQ(r.levels.size(), 2u);
  ASSERT_EQ(r.cells.size(), 6u);
  for (const MonteCarloCell& c : r.cells) {
    SCOPED_TRACE(c.method + " at " + std::to_string(c.noise_level));
    EXPECT_EQ(c.trials, o.trials);
    EXPECT_EQ(c.failed, 0) << c.first_failure;
    EXPECT_EQ(c.rotation_deg.count, o.trials);
    EXPECT_LE(c.rotation_deg.median, c.rotation_deg.p95);
    EXPECT_LE(c.rotation_deg.p95, c.rotation_deg.max);
    EXPECT_GT(c.translation_mm.median, 0.0);
  }
  // The bound is linear in the noise sigmas (all scale together; the 1e-6 m floor is 3 orders
  // below the 0.25 mm depth sigma at 0.3 m of level 0.5), and the scenes of a level depend only on
  // the seed, so level 1 doubles level 0.5 up to the scene differences between levels: 20 % for
  // the mean over 4 scenes, sqrt(2) times that over 2.
  ASSERT_EQ(r.levels[0].crb_trials, o.trials);
  const double ratio = r.levels[1].crb_translation_mm / r.levels[0].crb_translation_mm;
  EXPECT_NEAR(ratio, 2.0, 0.4 * std::sqrt(4.0 / o.trials));
  const MonteCarloResult again = RunMonteCarlo(methods, o);
  EXPECT_EQ(again.cells[3].translation_errors_mm, r.cells[3].translation_errors_mm);

  o.noise_levels = {0.0};
  EXPECT_THROW(RunMonteCarlo(methods, o), std::runtime_error);
  o.noise_levels = {1.0};
  o.scenario = "nope";
  EXPECT_THROW(RunMonteCarlo(methods, o), std::runtime_error);
}

}  // namespace
}  // namespace handeye::evaluation
