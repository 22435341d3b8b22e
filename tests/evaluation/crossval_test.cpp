// Ground-truth-free metrics of fixed-point results (crossval.h) and the conversion of target
// poses to corner points (observations.h).
#include "handeye/evaluation/crossval.h"

#include <gtest/gtest.h>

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
  const FixedPointObservations fp = FixedPointsFromTargetPoses(TargetObservations(scene), scene.options.board);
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
  EXPECT_THROW(FixedPointsFromTargetPoses(TargetObservations(scene), incomplete), ObservationError);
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

TEST(CrossValidate, NoiseFreePredictionsAreExactAndFailuresAreCounted) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizeScene({}, rng);
  const FixedPointObservations fp = FixedPointsFromTargetPoses(TargetObservations(scene), scene.options.board);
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

}  // namespace
}  // namespace handeye::evaluation
