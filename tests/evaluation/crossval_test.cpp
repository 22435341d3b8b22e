// Ground-truth-free metrics of fixed-point results (crossval.h) and the conversion of target
// poses to corner points (observations.h).
#include "handeye/evaluation/crossval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "handeye/evaluation/observations.h"
#include "handeye/sim/scene.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye::evaluation {
namespace {

Observations TargetObservations(const sim::Scene& scene) {
  Observations obs;
  obs.samples = test::MeasuredSamples(scene);
  obs.target_source = "pose_cPo files";
  obs.dropped = {{"99", "no target pose"}};
  return obs;
}

TEST(FixedPointsFromTargetPoses, CornersInTheCameraFrameWithTheirIndex) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizeScene({}, rng);
  const FixedPointObservations fp = FixedPointsFromTargetPoses(TargetObservations(scene), TargetSpec::Chessboard(scene.options.board));
  ASSERT_EQ(fp.samples.size(), scene.samples.size());
  ASSERT_EQ(fp.dropped.size(), 1u);
  EXPECT_TRUE(fp.all_have_target_pose);
  const auto corners = scene.options.board.CornersInTarget();
  const FixedPointSample& s = fp.samples[3];
  ASSERT_EQ(s.points.size(), corners.size());
  EXPECT_EQ(s.points[7].point_id, 7);
  EXPECT_LT((s.points[7].p_in_cam - scene.samples[3].cam_from_target * corners[7]).norm(), 1e-15);
  // Noise-free: every corner maps to the same base-frame point in every sample.
  const SpreadSummary spread = FixedPointSpread(fp.samples, scene.flange_from_cam, Setup::kEyeInHand);
  EXPECT_EQ(spread.points.size(), corners.size());
  EXPECT_LT(spread.max_distance_m, 1e-12);
  EXPECT_LT((spread.points[0].mean_m - scene.base_from_target * corners[0]).norm(), 1e-12);

  BoardSpec incomplete;
  incomplete.cols = 9;
  incomplete.rows = 6;
  EXPECT_THROW(FixedPointsFromTargetPoses(TargetObservations(scene), TargetSpec::Chessboard(incomplete)), ObservationError);
  EXPECT_THROW(FixedPointsFromTargetPoses(TargetObservations(scene), std::nullopt), ObservationError);
}

TEST(FixedPointSpread, MeanRangeAndStdOfKnownPredictions) {
  // X = identity, the point at the camera origin: predictions are the flange positions.
  std::vector<FixedPointSample> samples(3);
  const double xs[3] = {0.0, 0.002, 0.004};
  for (int i = 0; i < 3; ++i) {
    samples[i].id = std::to_string(i + 1);
    samples[i].base_from_flange = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(xs[i], 0.5, 0.0));
    samples[i].points = {{4, Eigen::Vector3d::Zero()}};
  }
  const SpreadSummary s = FixedPointSpread(samples, Pose::Identity(), Setup::kEyeInHand);
  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_EQ(s.points[0].point_id, 4);
  EXPECT_NEAR(s.points[0].mean_m.x(), 0.002, 1e-15);
  EXPECT_NEAR(s.points[0].range_m.x(), 0.004, 1e-15);
  EXPECT_NEAR(s.points[0].std_m.x(), 0.002, 1e-15);  // n - 1
  EXPECT_NEAR(s.mean_distance_m, 0.004 / 3.0, 1e-15);
  EXPECT_NEAR(s.max_distance_m, 0.002, 1e-15);
}

TEST(CrossValidate, NoiseFreePredictionsAreExactLabelledAndFailuresAreCounted) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizeScene({}, rng);
  const FixedPointObservations fp = FixedPointsFromTargetPoses(TargetObservations(scene), TargetSpec::Chessboard(scene.options.board));
  const MethodInfo* method = nullptr;
  for (const MethodInfo& m : Methods())
    if (m.input == MethodInput::kFixedPoints && !method) method = &m;
  ASSERT_NE(method, nullptr);
  const CrossValidationResult cv = CrossValidate(fp.samples, method->solve_points, SolverOptions{});
  ASSERT_TRUE(cv.ok) << cv.message;
  EXPECT_EQ(cv.folds, 5);
  EXPECT_EQ(cv.failed_folds, 0);
  EXPECT_EQ(cv.errors_m.size(), fp.samples.size() * fp.samples[0].points.size());
  EXPECT_LT(cv.max_m, 1e-9);
  // Every error names its held-out sample; each sample is scored once per point.
  ASSERT_EQ(cv.error_sample_ids.size(), cv.errors_m.size());
  std::map<std::string, std::size_t> count;
  for (const std::string& id : cv.error_sample_ids) ++count[id];
  ASSERT_EQ(count.size(), fp.samples.size());
  for (const FixedPointSample& s : fp.samples) EXPECT_EQ(count[s.id], s.points.size()) << s.id;
  const PairedComparison self = ComparePerSample(cv, cv);
  ASSERT_TRUE(self.ok) << self.message;
  EXPECT_EQ(self.mean_difference_m2, 0.0);
  EXPECT_EQ(self.a_better, 0);

  // A solver that never gives a usable answer: every fold fails, nothing is scored.
  const PointSolver failing = [](const std::vector<FixedPointSample>&, const SolverOptions&) {
    HandEyeResult r;
    r.message = "always degenerate";
    r.status = SolveStatus::kDegenerate;
    return r;
  };
  const CrossValidationResult bad = CrossValidate(fp.samples, failing, SolverOptions{});
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.failed_folds, 5);
  EXPECT_NE(bad.message.find("always degenerate"), std::string::npos) << bad.message;

  CrossValidationOptions one;
  one.folds = 1;
  EXPECT_FALSE(CrossValidate(fp.samples, method->solve_points, SolverOptions{}, one).ok);
}

// Hand-made fold errors: sample "a" has errors 1 and 3 (MSE 5) under the first method and 1, 1
// (MSE 1) under the second, sample "b" 2 (MSE 4) and 1 (MSE 1), sample "c" 0 and 1 (MSE 0 and 1):
// differences 4, 3, -1, mean 2, sample variance ((2)^2 + 1 + 3^2) / 2 = 7, standard error sqrt(7/3).
TEST(ComparePerSample, MeanAndStandardErrorOfThePerSampleDifferences) {
  CrossValidationResult x, y;
  x.errors_m = {1, 3, 2, 0};
  x.error_sample_ids = {"a", "a", "b", "c"};
  y.errors_m = {1, 1, 1, 1};
  y.error_sample_ids = {"a", "a", "b", "c"};
  const PairedComparison p = ComparePerSample(x, y);
  ASSERT_TRUE(p.ok) << p.message;
  EXPECT_EQ(p.samples, 3);
  EXPECT_EQ(p.a_better, 1);
  EXPECT_NEAR(p.mean_difference_m2, 2.0, 1e-15);
  EXPECT_NEAR(p.standard_error_m2, std::sqrt(7.0 / 3.0), 1e-15);
  // A sample only one of them scored is left out; fewer than two in common is not a comparison.
  y.error_sample_ids = {"a", "a", "d", "e"};
  EXPECT_FALSE(ComparePerSample(x, y).ok);
}

}  // namespace
}  // namespace handeye::evaluation
