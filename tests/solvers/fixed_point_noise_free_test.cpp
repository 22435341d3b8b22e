// Fixed-point methods (seed 000) on noise-free data: every method recovers the truth to 1e-9, in
// any sample order, with one or every corner, in both setups; bad input gets the right status,
// naming the sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "handeye/sim/yang2025.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

std::vector<std::string> FixedPointNames() {
  std::vector<std::string> names;
  for (const MethodInfo& m : Methods())
    if (m.input == MethodInput::kFixedPoints) names.push_back(m.name);
  return names;
}

class EveryFixedPointMethod : public ::testing::TestWithParam<std::string> {
 protected:
  const MethodInfo& method() const { return *FindMethod(GetParam()); }
};

sim::Yang2025Scene NoiseFreeScene(std::mt19937_64& rng, std::vector<int> ids = {0}) {
  sim::Yang2025Options o;
  o.point_ids = std::move(ids);
  o.test_samples = 0;
  o.outlier_count = 0;
  return sim::SynthesizeYang2025(o, rng);
}

TEST(FixedPointRegistry, MethodsAreRegisteredForPointInput) {
  for (const char* name : {"yang2025", "method-b", "method-a", "closed-loop"}) {
    SCOPED_TRACE(name);
    const MethodInfo* m = FindMethod(name);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->input, MethodInput::kFixedPoints);
    EXPECT_TRUE(m->solve_points);
    EXPECT_FALSE(m->solve);
  }
  EXPECT_NE(FindMethod("method-a")->needs.find("cam_from_target"), std::string::npos);
}

TEST_P(EveryFixedPointMethod, RecoversNoiseFreeSinglePointToMachinePrecision) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoiseFreeScene(rng);
  const HandEyeResult r = method().solve_points(scene.train_true, {});
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_EQ(r.method, GetParam());
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, scene.flange_from_cam, 1e-9, 1e-9));
  EXPECT_LE((r.base_from_target.translation() - scene.points_in_base[0].second).norm(), 1e-9);
  EXPECT_TRUE(r.base_from_target.linear().isIdentity(0.0));
  EXPECT_TRUE(r.rejected.empty());
  ASSERT_EQ(r.residuals.size(), scene.train_true.size());
  for (const SampleResidual& res : r.residuals) {
    EXPECT_LE(res.translation_m, 1e-9) << res.id;
    EXPECT_EQ(res.rotation_deg, 0.0) << res.id;
  }
}

TEST_P(EveryFixedPointMethod, NoiseFreeAnswerDoesNotDependOnSampleOrder) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoiseFreeScene(rng);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<FixedPointSample> shuffled = scene.train_true;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    const HandEyeResult r = method().solve_points(shuffled, {});
    ASSERT_TRUE(r.usable()) << r.message;
    ASSERT_TRUE(test::IsNearPose(r.flange_from_cam, scene.flange_from_cam, 1e-9, 1e-9));
  }
}

TEST_P(EveryFixedPointMethod, RecoversNoiseFreeEveryCornerToMachinePrecision) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoiseFreeScene(rng, sim::AllCornerIds(sim::Yang2025Board()));
  const HandEyeResult r = method().solve_points(scene.train_true, {});
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, scene.flange_from_cam, 1e-9, 1e-9));
  // Corner 0 is the target origin.
  EXPECT_LE((r.base_from_target.translation() - scene.base_from_target.translation()).norm(), 1e-9);
}

TEST_P(EveryFixedPointMethod, RecoversNoiseFreeEyeToHand) {
  // Eye-to-hand: a point fixed on the flange, the camera fixed in the base,
  // p_in_flange = flange_from_base_i * base_from_cam * p_in_cam_i. The eye-in-hand scene with its
  // robot poses inverted is such a data set, with base_from_cam = the scene's flange_from_cam.
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoiseFreeScene(rng);
  std::vector<FixedPointSample> samples = scene.train_true;
  for (FixedPointSample& s : samples) s.base_from_flange = s.base_from_flange.inverse();
  SolverOptions o;
  o.setup = Setup::kEyeToHand;
  const HandEyeResult r = method().solve_points(samples, o);
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_EQ(r.setup, Setup::kEyeToHand);
  EXPECT_TRUE(test::IsNearPose(r.base_from_cam, scene.flange_from_cam, 1e-9, 1e-9));
}

TEST_P(EveryFixedPointMethod, RejectsBadInputNamingTheSample) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoiseFreeScene(rng);
  const std::vector<FixedPointSample>& good = scene.train_true;
  auto expect = [&](std::vector<FixedPointSample> s, SolveStatus status, const std::string& text) {
    const HandEyeResult r = method().solve_points(s, {});
    EXPECT_EQ(r.status, status) << r.message;
    EXPECT_NE(r.message.find(text), std::string::npos) << r.message;
    EXPECT_FALSE(r.usable());
  };
  expect({good[0], good[1]}, SolveStatus::kInvalidInput, "at least 3");
  {
    auto s = good;
    s[4].id = s[2].id;
    expect(s, SolveStatus::kInvalidInput, "sample id 3 appears twice");
  }
  {
    auto s = good;
    s[5].points[0].p_in_cam.x() = std::nan("");
    expect(s, SolveStatus::kInvalidInput, "sample 6: point 0 has a non-finite");
  }
  {
    auto s = good;
    s[6].base_from_flange.linear()(0, 0) += 1e-3;
    expect(s, SolveStatus::kInvalidInput, "sample 7: robot pose");
  }
  {
    auto s = good;
    s[7].points.clear();
    expect(s, SolveStatus::kInvalidInput, "sample 8: has no point");
  }
  {
    auto s = good;
    s[8].points.push_back(s[8].points[0]);
    expect(s, SolveStatus::kInvalidInput, "sample 9: point id 0 appears twice");
  }
  {
    // Pure translations: the robot never rotates.
    auto s = good;
    for (FixedPointSample& x : s) x.base_from_flange.linear() = good[0].base_from_flange.linear();
    expect(s, SolveStatus::kDegenerate, "degenerate motion");
  }
}

INSTANTIATE_TEST_SUITE_P(FixedPoint, EveryFixedPointMethod, ::testing::ValuesIn(FixedPointNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(MethodA, MissingTargetPoseIsInvalidInputNamingTheSample) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoiseFreeScene(rng);
  std::vector<FixedPointSample> s = scene.train_true;
  s[3].cam_from_target.reset();
  const HandEyeResult r = FindMethod("method-a")->solve_points(s, {});
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("sample 4"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("cam_from_target"), std::string::npos) << r.message;
}

TEST(FixedPointLinear, TooFewSamplesForOnePointIsDegenerate) {
  // Four samples of one point: 9 equations for the 12 unknowns of eq. (10), 12 for the 15 of the
  // joint form.
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoiseFreeScene(rng);
  const std::vector<FixedPointSample> four(scene.train_true.begin(), scene.train_true.begin() + 4);
  for (const char* name : {"yang2025", "method-b", "closed-loop"}) {
    SCOPED_TRACE(name);
    const HandEyeResult r = FindMethod(name)->solve_points(four, {});
    EXPECT_EQ(r.status, SolveStatus::kDegenerate) << r.message;
    EXPECT_NE(r.message.find("5"), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace handeye
