// Bad and degenerate input to every method: the right status and a message naming the sample,
// never an answer (CV #17986 NaN, #24871 small rotations; DESIGN.md section 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "handeye/sim/scene.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/validate.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

class BadInput : public ::testing::TestWithParam<std::string> {
 protected:
  HandEyeResult Solve(const std::vector<PoseSample>& samples, const SolverOptions& o = {}) const {
    const HandEyeResult r = FindMethod(GetParam())->solve(samples, o);
    // Whatever the failure, no answer leaves: usable() is false and the message says why.
    EXPECT_FALSE(r.usable());
    EXPECT_FALSE(r.message.empty());
    return r;
  }
  std::vector<PoseSample> GoodSamples() {
    std::mt19937_64 rng(test::TestSeed());
    return test::MeasuredSamples(sim::SynthesizeScene({}, rng));
  }
};

TEST_P(BadInput, FewerThanThreeSamples) {
  std::vector<PoseSample> s = GoodSamples();
  s.resize(2);
  const HandEyeResult r = Solve(s);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("at least 3 samples"), std::string::npos) << r.message;
}

TEST_P(BadInput, NaNInARobotPoseNamesTheSample) {
  std::vector<PoseSample> s = GoodSamples();
  s[4].base_from_flange.translation().y() = std::nan("");
  const HandEyeResult r = Solve(s);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("sample " + s[4].id + ":"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("non-finite"), std::string::npos) << r.message;
}

TEST_P(BadInput, NonOrthonormalTargetRotationNamesTheSample) {
  std::vector<PoseSample> s = GoodSamples();
  s[2].cam_from_target.linear()(0, 0) *= 1.01;
  const HandEyeResult r = Solve(s);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("sample " + s[2].id + ": target pose"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("not orthonormal"), std::string::npos) << r.message;
}

TEST_P(BadInput, DuplicateIds) {
  std::vector<PoseSample> s = GoodSamples();
  s[3].id = s[1].id;
  const HandEyeResult r = Solve(s);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("appears twice"), std::string::npos) << r.message;
}

TEST_P(BadInput, RotationsAboutASingleAxisAreDegenerate) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizeSingleAxisScene({}, Eigen::Vector3d(0.2, 0.3, 1.0), rng);
  const HandEyeResult r = Solve(test::MeasuredSamples(scene));
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
  EXPECT_NE(r.message.find("same axis"), std::string::npos) << r.message;
}

TEST_P(BadInput, PureTranslationsAreDegenerate) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Scene scene = sim::SynthesizePureTranslationScene({}, rng);
  const HandEyeResult r = Solve(test::MeasuredSamples(scene));
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
  EXPECT_NE(r.message.find("fewer than two robot motions"), std::string::npos) << r.message;
}

TEST_P(BadInput, TinyRotationsAreDegenerate) {
  // Every station within 0.5 deg of the first orientation: below min_motion_rotation_deg = 1.
  std::vector<PoseSample> s = GoodSamples();
  const Pose first = s[0].base_from_flange;
  const Pose target = first * s[0].cam_from_target;  // keep the chain consistent: cam == flange
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double a = 0.004 * static_cast<double>(i % 3);
    s[i].base_from_flange = first * MakePose(ExpSO3(Eigen::Vector3d(a, 0.5 * a, 0)),
                                             Eigen::Vector3d(0.01 * static_cast<double>(i), 0, 0));
    s[i].cam_from_target = s[i].base_from_flange.inverse() * target;
  }
  const HandEyeResult r = Solve(s);
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
}

TEST_P(BadInput, InvalidOptions) {
  SolverOptions o;
  o.min_samples = 1;
  const HandEyeResult r = Solve(GoodSamples(), o);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("min_samples"), std::string::npos) << r.message;
}

INSTANTIATE_TEST_SUITE_P(Baselines, BadInput,
                         ::testing::Values("opencv-tsai", "opencv-park", "opencv-horaud",
                                           "opencv-andreff", "opencv-daniilidis", "visp"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(FinishResult, RejectsNonFiniteAndNonRotationAndUntouchedIdentity) {
  std::vector<PoseSample> samples = {{"1", Pose::Identity(), Pose::Identity()}};
  HandEyeResult r;
  Pose x = MakePose(ExpSO3(Eigen::Vector3d(0.1, 0, 0)), Eigen::Vector3d(0, 0, 0.1));
  x.translation().x() = std::nan("");
  FinishResult(samples, x, SolveStatus::kConverged, "", {}, &r);
  EXPECT_EQ(r.status, SolveStatus::kNumericalFailure);
  x.translation().x() = 0.0;
  x.linear()(1, 1) = 2.0;
  FinishResult(samples, x, SolveStatus::kConverged, "", {}, &r);
  EXPECT_EQ(r.status, SolveStatus::kNumericalFailure);
  FinishResult(samples, Pose::Identity(), SolveStatus::kConverged, "", {}, &r);
  EXPECT_EQ(r.status, SolveStatus::kNumericalFailure);
  EXPECT_NE(r.message.find("untouched identity"), std::string::npos);
  EXPECT_FALSE(r.usable());
}

}  // namespace
}  // namespace handeye
