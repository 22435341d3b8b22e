// The result guard at the registry (GuardedMethod / GuardResult, validate.h): a deliberately
// broken fake solver cannot get a NaN, a non-rotation, an untouched identity, a result it did not
// finish, or an exception out as an answer. Every registry entry is wrapped (Methods()).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/validate.h"
#include "handeye/test/matchers.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

using Breaker = std::function<void(HandEyeResult*)>;

// A fake pose method: the honest answer (truth through FinishResult), then `breaker` spoils it.
MethodInfo FakeMethod(const Pose& truth, Breaker breaker) {
  MethodInfo m;
  m.name = "fake";
  m.input = MethodInput::kTargetPoses;
  m.solve = [truth, breaker](const std::vector<PoseSample>& s, const SolverOptions& o) {
    HandEyeResult r;
    BeginResult("fake", CheckSamples(s, o), o.setup, &r);
    FinishResult(s, truth, SolveStatus::kConverged, "fake converged", o, &r);
    if (breaker) breaker(&r);
    return r;
  };
  return GuardedMethod(m);
}

class Guard : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(test::TestSeed());
    scene_ = sim::SynthesizeScene({}, rng);
    samples_ = test::MeasuredSamples(scene_);
  }
  HandEyeResult Run(Breaker breaker) {
    return FakeMethod(test::TrueCameraMount(scene_), std::move(breaker)).solve(samples_, {});
  }
  // A broken result must come out failed, with the problem named and no transform in it.
  void ExpectCaught(const HandEyeResult& r, const std::string& words) {
    EXPECT_FALSE(r.usable());
    EXPECT_EQ(r.status, SolveStatus::kNumericalFailure);
    EXPECT_NE(r.message.find("result guard: " + words), std::string::npos) << r.message;
    EXPECT_TRUE(r.flange_from_cam.matrix().isIdentity(0.0));
    EXPECT_TRUE(r.base_from_target.matrix().isIdentity(0.0));
  }
  sim::Scene scene_;
  std::vector<PoseSample> samples_;
};

TEST_F(Guard, HonestFakePassesUnchanged) {
  const HandEyeResult r = Run(nullptr);
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_EQ(r.message, "fake converged");
  // Noise-free data and the true mount: FinishResult's consensus is exact to rounding.
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, test::TrueCameraMount(scene_), 0.0, 0.0));
}

TEST_F(Guard, NaNAfterFinishIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->flange_from_cam.translation().x() = std::nan(""); }),
               "camera mount is not finite");
}

TEST_F(Guard, InfiniteTargetMountIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) {
                 r->base_from_target.translation().z() = std::numeric_limits<double>::infinity();
               }),
               "target mount is not finite");
}

TEST_F(Guard, NonRotationIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->flange_from_cam.linear() *= 1.001; }), "camera mount: ");
}

TEST_F(Guard, ReflectionIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->flange_from_cam.linear().col(0) *= -1.0; }),
               "camera mount: ");
}

TEST_F(Guard, NonRigidLastRowIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->flange_from_cam.matrix()(3, 0) = 0.5; }),
               "camera mount is not rigid");
}

TEST_F(Guard, UntouchedIdentityIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->flange_from_cam = Pose::Identity(); }),
               "camera mount is the untouched identity");
}

TEST_F(Guard, ResultNotFinishedIsCaught) {
  // A solver that builds its answer by hand and skips FinishResult has no residuals.
  ExpectCaught(Run([](HandEyeResult* r) { r->residuals.clear(); }), "no residual");
}

TEST_F(Guard, ResidualsThatDoNotAddUpAreCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->residuals.pop_back(); }), "19 residuals and 0 rejected");
}

TEST_F(Guard, ResidualOfAnUnknownSampleIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->residuals[3].id = "ghost"; }), "a residual names sample 'ghost'");
}

TEST_F(Guard, NaNResidualIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->residuals[0].translation_m = std::nan(""); }),
               "the residual of sample");
}

TEST_F(Guard, WrongSetupIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->setup = Setup::kEyeToHand; }), "the result is for eye-to-hand");
}

TEST_F(Guard, ResultOfAnotherMethodIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) { r->method = "opencv-tsai"; }), "the result names method 'opencv-tsai'");
}

TEST_F(Guard, FailureWithoutMessageIsCaught) {
  ExpectCaught(Run([](HandEyeResult* r) {
                 r->status = SolveStatus::kDegenerate;
                 r->message.clear();
               }),
               "a failed result without a message");
}

TEST_F(Guard, SolverReportIsKeptInTheMessage) {
  const HandEyeResult r = Run([](HandEyeResult* x) { x->flange_from_cam.translation().x() = std::nan(""); });
  EXPECT_NE(r.message.find("(the solver reported converged: fake converged)"), std::string::npos) << r.message;
}

TEST_F(Guard, ExceptionBecomesAStatus) {
  MethodInfo m;
  m.name = "thrower";
  m.solve = [](const std::vector<PoseSample>&, const SolverOptions&) -> HandEyeResult {
    throw std::runtime_error("SVD did not converge");
  };
  const HandEyeResult r = GuardedMethod(m).solve(samples_, {});
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.status, SolveStatus::kNumericalFailure);
  EXPECT_EQ(r.method, "thrower");
  EXPECT_NE(r.message.find("SVD did not converge"), std::string::npos) << r.message;
}

TEST(GuardFixedPoint, BrokenFakeFixedPointSolverIsCaught) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options o;
  o.test_samples = 0;
  o.outlier_count = 0;
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
  MethodInfo m;
  m.name = "fake-points";
  m.input = MethodInput::kFixedPoints;
  const Pose truth = scene.flange_from_cam;
  for (const bool broken : {false, true}) {
    SCOPED_TRACE(broken ? "broken" : "honest");
    m.solve_points = [truth, broken](const std::vector<FixedPointSample>& s, const SolverOptions& opt) {
      HandEyeResult r;
      BeginResult("fake-points", CheckPointSamples(s, opt), opt.setup, &r);
      std::vector<std::size_t> all(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) all[i] = i;
      FinishFixedPointResult(s, all, truth, SolveStatus::kConverged, "ok", opt, &r);
      if (broken) r.flange_from_cam.linear() = 2.0 * r.flange_from_cam.linear();
      return r;
    };
    const HandEyeResult r = GuardedMethod(m).solve_points(scene.train_true, {});
    EXPECT_EQ(r.usable(), !broken) << r.message;
    if (broken) {
      EXPECT_NE(r.message.find("result guard: camera mount: rotation is not orthonormal"), std::string::npos)
          << r.message;
    }
  }
}

TEST(GuardRegistry, EveryMethodAnswersBadInputWithAStatus) {
  // Points behind the camera: every registry method returns (never throws) a failed result that
  // names itself and says why.
  std::mt19937_64 rng(test::TestSeed());
  const std::vector<PoseSample> poses = test::MeasuredSamples(sim::SynthesizeScene({}, rng));
  std::vector<FixedPointSample> points;
  for (const PoseSample& p : poses) points.push_back({p.id, p.base_from_flange, {{0, {0, 0, -1}}}, std::nullopt});
  for (const MethodInfo& m : Methods()) {
    SCOPED_TRACE(m.name);
    HandEyeResult r;
    // The corner method gets a dataset without a single image.
    ASSERT_NO_THROW(r = m.input == MethodInput::kTargetPoses ? m.solve(poses, {})
                        : m.input == MethodInput::kCorners   ? m.solve_corners(CornerDataset{}, {})
                                                             : m.solve_points(points, {}));
    EXPECT_EQ(r.method, m.name);
    EXPECT_FALSE(r.message.empty());
    if (m.input != MethodInput::kTargetPoses) {
      EXPECT_FALSE(r.usable());
    }
  }
}

}  // namespace
}  // namespace handeye
