// Properties every registry method must have (iterated over Methods(), so a new method is covered
// when it is registered; methods of other input kinds get the fixed-point versions):
//   order      permuting the samples gives the same answer
//   base       a change of base frame G (base' = G base) leaves the camera mount unchanged and moves
//              the target mount to G * target (eye-in-hand)
//   units      millimetres instead of metres (every length x1000, and the solver's length options
//              with it) give the same rotation and 1000 x the translation
//   duality    the eye-in-hand data with inverted robot poses, solved as eye-to-hand, give
//              base_from_cam = the eye-in-hand flange_from_cam (the documented input
//              transformation, DESIGN.md)
//   outlier    (methods that screen: their result records a screening) one gross outlier is
//              rejected, and the answer moves by less than the noise
// Noise-free data: every property to numeric precision (1e-9 rad, 1e-9 m, relative for mm).
// Noisy data: within a fraction of the noise (tolerances derived below, per property).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/matchers.h"
#include "handeye/test/scene_samples.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// A change of base frame that moves and turns everything: 30 deg about a tilted axis, 1.2 m away.
Pose BaseChange() {
  return MakePose(ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.4).normalized() * 30.0 * kDegToRad),
                  Eigen::Vector3d(1.2, -0.4, 0.25));
}

Pose ScaleTranslation(Pose p, double s) {
  p.translation() *= s;
  return p;
}

std::string TestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

std::vector<std::string> NamesOf(MethodInput input) {
  std::vector<std::string> names;
  for (const MethodInfo& m : Methods())
    if (m.input == input && !m.needs_plan) names.push_back(m.name);
  return names;
}

// ---------------------------------------------------------------------------------------------
// Methods on target poses (AX = XB).

// Methods whose estimate weighs rotation against translation (one joint least-squares problem), so
// that the length unit changes the answer under noise: Andreff's Kronecker system, Daniilidis'
// dual quaternion SVD, ViSP's VVS refinement. Tsai, Park and Horaud solve the rotation first, from
// rotations only. A new method that couples them belongs here (the units test says so if not).
bool CouplesRotationAndTranslation(const std::string& name) {
  return name == "opencv-andreff" || name == "opencv-daniilidis" || name == "visp";
}

class PoseMethodProperties : public ::testing::TestWithParam<std::string> {
 protected:
  // Noise of the noisy scene: 0.05 deg and 0.5 mm on every target pose, the level of
  // tests/solvers/baselines_test.cpp (a good PnP on a 9x6 board at 0.3-0.6 m).
  static constexpr double kSigmaRotDeg = 0.05;
  static constexpr double kSigmaTransM = 0.0005;

  void SetUp() override {
    std::mt19937_64 rng(test::TestSeed());
    scene_ = sim::SynthesizeScene({}, rng);
    clean_ = test::MeasuredSamples(scene_);
    sim::NoiseOptions noise;
    noise.target_rotation_sigma_deg = kSigmaRotDeg;
    noise.target_translation_sigma_m = kSigmaTransM;
    sim::AddNoise(noise, rng, &scene_);
    noisy_ = test::MeasuredSamples(scene_);
  }
  HandEyeResult Solve(const std::vector<PoseSample>& s, const SolverOptions& o = {}) const {
    HandEyeResult r = FindMethod(GetParam())->solve(s, o);
    EXPECT_TRUE(r.usable()) << r.message;
    return r;
  }
  // Tolerance on noisy data for a property that holds exactly in exact arithmetic but that an
  // iterative or pair-ordered solver only approaches: 0.2 sigma, far inside the error the noise
  // itself causes (about 1 sigma, baselines_test). Order is the loosest: OpenCV forms pairs in
  // list order (baselines_test measured 0.07 sigma_t).
  ::testing::AssertionResult NearNoisy(const Pose& a, const Pose& b) const {
    return test::IsNearPose(a, b, 0.2 * kSigmaRotDeg * kDegToRad, 0.2 * kSigmaTransM);
  }
  sim::Scene scene_;
  std::vector<PoseSample> clean_, noisy_;
};

TEST_P(PoseMethodProperties, SampleOrder) {
  std::mt19937_64 rng(test::TestSeed() + 1);
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<PoseSample> shuffled = *data;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    std::reverse(shuffled.begin(), shuffled.end());
    const HandEyeResult a = Solve(*data), b = Solve(shuffled);
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(a.flange_from_cam, b.flange_from_cam, 1e-9, 1e-9));
    } else {
      EXPECT_TRUE(NearNoisy(a.flange_from_cam, b.flange_from_cam));
    }
  }
}

TEST_P(PoseMethodProperties, BaseFrameChange) {
  const Pose g = BaseChange();
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<PoseSample> moved = *data;
    for (PoseSample& s : moved) s.base_from_flange = g * s.base_from_flange;
    const HandEyeResult a = Solve(*data), b = Solve(moved);
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(b.flange_from_cam, a.flange_from_cam, 1e-9, 1e-9));
      EXPECT_TRUE(test::IsNearPose(b.base_from_target, g * a.base_from_target, 1e-9, 1e-9));
    } else {
      EXPECT_TRUE(NearNoisy(b.flange_from_cam, a.flange_from_cam));
      EXPECT_TRUE(NearNoisy(b.base_from_target, g * a.base_from_target));
    }
  }
}

TEST_P(PoseMethodProperties, MillimetresInsteadOfMetres) {
  // No SolverOptions field is a length for these methods: nothing else to scale.
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<PoseSample> mm = *data;
    for (PoseSample& s : mm) {
      s.base_from_flange = ScaleTranslation(s.base_from_flange, 1000.0);
      s.cam_from_target = ScaleTranslation(s.cam_from_target, 1000.0);
    }
    const HandEyeResult a = Solve(*data), b = Solve(mm);
    const Pose back = ScaleTranslation(b.flange_from_cam, 1e-3);
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(back, a.flange_from_cam, 1e-9, 1e-9));
    } else if (CouplesRotationAndTranslation(GetParam())) {
      // These fit rotation and translation in one least-squares problem, so the unit sets the
      // weight of one against the other: the answer depends on it. Measured here (2026-12-13,
      // this seed): rotation moves by 1.1 sigma_r (andreff), 1.8 (daniilidis), 2.0 (visp);
      // translation by at most 1.5 sigma_t. Asserted: within 3 sigma, i.e. comparable to the noise,
      // never a wrong answer. Users: give lengths in metres (docs/reliability.md).
      EXPECT_TRUE(test::IsNearPose(back, a.flange_from_cam, 3.0 * kSigmaRotDeg * kDegToRad,
                                   3.0 * kSigmaTransM));
    } else {
      EXPECT_TRUE(NearNoisy(back, a.flange_from_cam));
    }
  }
}

TEST_P(PoseMethodProperties, EyeInHandEyeToHandDuality) {
  // Inverting the robot poses and declaring eye-to-hand hands the solver the same motions; the
  // answer must be the same transform, now named base_from_cam, to rounding (1e-9 even with noise:
  // only the two inversions differ).
  SolverOptions e2h;
  e2h.setup = Setup::kEyeToHand;
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<PoseSample> inverted = *data;
    for (PoseSample& s : inverted) s.base_from_flange = s.base_from_flange.inverse();
    const HandEyeResult a = Solve(*data), b = Solve(inverted, e2h);
    EXPECT_EQ(b.setup, Setup::kEyeToHand);
    EXPECT_TRUE(test::IsNearPose(b.base_from_cam, a.flange_from_cam, 1e-9, 1e-9));
    EXPECT_TRUE(test::IsNearPose(b.flange_from_target, a.base_from_target, 1e-9, 1e-9));
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, PoseMethodProperties,
                         ::testing::ValuesIn(NamesOf(MethodInput::kTargetPoses)), TestName);

// ---------------------------------------------------------------------------------------------
// Methods on fixed points (seed 000 and after).

class FixedPointScene : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(test::TestSeed());
    sim::Yang2025Options o;
    o.test_samples = 0;
    o.outlier_count = 0;
    scene_ = sim::SynthesizeYang2025(o, rng);
    clean_ = scene_.train_true;
    noisy_ = scene_.train;
    // 1-sigma noise of one measured point: depth noise at the largest range, 0.5 m,
    // sigma_z = depth_noise_fraction * 0.5 m = 2.5 mm (it dominates the lateral 0.3 px * 0.5 m /
    // 650 px = 0.23 mm). Rotation: that over the 0.3 m lever of the nearest views.
    sigma_point_m_ = o.depth_noise_fraction * o.max_distance_m;
    sigma_rot_rad_ = sigma_point_m_ / o.min_distance_m;
  }
  // On noisy data: a tenth of the point noise. The properties hold exactly in exact arithmetic;
  // what is left is the LM's stopping point and the order of consecutive differences (yang2025 and
  // method-b are order-dependent by construction, docs/METHOD_YANG2025.md).
  ::testing::AssertionResult NearNoisy(const Pose& a, const Pose& b, double factor = 0.1) const {
    return test::IsNearPose(a, b, factor * sigma_rot_rad_, factor * sigma_point_m_);
  }
  sim::Yang2025Scene scene_;
  std::vector<FixedPointSample> clean_, noisy_;
  double sigma_point_m_ = 0.0, sigma_rot_rad_ = 0.0;
};

class FixedPointMethodProperties : public FixedPointScene,
                                   public ::testing::WithParamInterface<std::string> {
 protected:
  const MethodInfo& method() const { return *FindMethod(GetParam()); }
  HandEyeResult Solve(const std::vector<FixedPointSample>& s, const SolverOptions& o = {}) const {
    HandEyeResult r = method().solve_points(s, o);
    EXPECT_TRUE(r.usable()) << r.message;
    return r;
  }
};

// Order-dependent methods (their registry notes say "order-dependent") are held to the noise
// level on noisy data, the others to a tenth of it.
double OrderFactor(const MethodInfo& m) {
  return m.notes.find("order-dependent") != std::string::npos ? 1.0 : 0.1;
}

TEST_P(FixedPointMethodProperties, SampleOrder) {
  std::mt19937_64 rng(test::TestSeed() + 1);
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<FixedPointSample> shuffled = *data;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    const HandEyeResult a = Solve(*data), b = Solve(shuffled);
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(a.flange_from_cam, b.flange_from_cam, 1e-9, 1e-9));
    } else {
      EXPECT_TRUE(NearNoisy(a.flange_from_cam, b.flange_from_cam, OrderFactor(method())));
    }
  }
}

TEST_P(FixedPointMethodProperties, BaseFrameChange) {
  const Pose g = BaseChange();
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<FixedPointSample> moved = *data;
    for (FixedPointSample& s : moved) s.base_from_flange = g * s.base_from_flange;
    const HandEyeResult a = Solve(*data), b = Solve(moved);
    const Eigen::Vector3d moved_point = g * a.base_from_target.translation();
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(b.flange_from_cam, a.flange_from_cam, 1e-9, 1e-9));
      EXPECT_LE((b.base_from_target.translation() - moved_point).norm(), 1e-9);
    } else {
      EXPECT_TRUE(NearNoisy(b.flange_from_cam, a.flange_from_cam));
      EXPECT_LE((b.base_from_target.translation() - moved_point).norm(), 0.1 * sigma_point_m_);
    }
  }
}

TEST_P(FixedPointMethodProperties, MillimetresInsteadOfMetres) {
  // Every length x1000, and every length option with it: depth sigma = k z^2 becomes
  // (k / 1000) z_mm^2 in mm, the floor and the 2 mm z-range criterion x1000.
  SolverOptions mm_options;
  FixedPointOptions& f = mm_options.fixed_point;
  f.depth_sigma_at_1m_m /= 1000.0;
  f.sigma_floor_m *= 1000.0;
  f.z_range_m *= 1000.0;
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<FixedPointSample> mm = *data;
    for (FixedPointSample& s : mm) {
      s.base_from_flange = ScaleTranslation(s.base_from_flange, 1000.0);
      for (PointObservation& p : s.points) p.p_in_cam *= 1000.0;
      if (s.cam_from_target) s.cam_from_target = ScaleTranslation(*s.cam_from_target, 1000.0);
    }
    const HandEyeResult a = Solve(*data), b = Solve(mm, mm_options);
    const Pose back = ScaleTranslation(b.flange_from_cam, 1e-3);
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(back, a.flange_from_cam, 1e-9, 1e-9));
    } else {
      EXPECT_TRUE(NearNoisy(back, a.flange_from_cam));
    }
  }
}

TEST_P(FixedPointMethodProperties, EyeInHandEyeToHandDuality) {
  SolverOptions e2h;
  e2h.setup = Setup::kEyeToHand;
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<FixedPointSample> inverted = *data;
    for (FixedPointSample& s : inverted) s.base_from_flange = s.base_from_flange.inverse();
    const HandEyeResult a = Solve(*data), b = Solve(inverted, e2h);
    EXPECT_EQ(b.setup, Setup::kEyeToHand);
    // Noise-free: 1e-9. Noisy: the two runs differ only by the rounding of the two inversions, but
    // the LM (relative step tolerance 1e-13) stops on a cost surface that noise makes shallow, and
    // consecutive differences amplify the rounding: measured 1.1e-8 rad (method-b), 1e-7 allowed.
    const double tol = data == &clean_ ? 1e-9 : 1e-7;
    EXPECT_TRUE(test::IsNearPose(b.base_from_cam, a.flange_from_cam, tol, tol));
    EXPECT_LE((b.flange_from_target.translation() - a.base_from_target.translation()).norm(), tol);
  }
}

// Robust methods are those whose result records an outlier screening (closed-loop's chi-square,
// yang2025's Z-score): found by running each fixed-point method, so a new screening method is
// covered when it is registered.
TEST_F(FixedPointScene, OneGrossOutlierMovesARobustAnswerLessThanTheNoise) {
  int robust = 0;
  for (const MethodInfo& m : Methods()) {
    if (m.input != MethodInput::kFixedPoints) continue;
    const HandEyeResult clean = m.solve_points(noisy_, {});
    ASSERT_TRUE(clean.usable()) << m.name << ": " << clean.message;
    if (clean.screening.empty()) continue;
    SCOPED_TRACE(m.name);
    ++robust;
    // One sample's points moved by 5 cm (20 sigma of a point) in the camera frame: a gross error
    // (a wrong depth reading or a mismatched corner), not noise.
    std::vector<FixedPointSample> spoiled = noisy_;
    const std::size_t k = spoiled.size() / 2;
    for (PointObservation& p : spoiled[k].points) p.p_in_cam += Eigen::Vector3d(0.03, -0.02, 0.035);
    const HandEyeResult r = m.solve_points(spoiled, {});
    ASSERT_TRUE(r.usable()) << r.message;
    const bool rejected =
        std::any_of(r.rejected.begin(), r.rejected.end(),
                    [&](const RejectedSample& x) { return x.id == spoiled[k].id; });
    EXPECT_TRUE(rejected) << "outlier sample " << spoiled[k].id << " was not rejected";
    // Less than the noise: within one point sigma (translation) and its rotation equivalent of
    // the answer on the same data without the outlier.
    EXPECT_TRUE(NearNoisy(r.flange_from_cam, clean.flange_from_cam, 1.0));
  }
  EXPECT_GE(robust, 1) << "no registered method screens outliers";
}

INSTANTIATE_TEST_SUITE_P(Registry, FixedPointMethodProperties,
                         ::testing::ValuesIn(NamesOf(MethodInput::kFixedPoints)), TestName);

// Every method is in one of the two suites above, except the two kinds that random stations cannot
// feed: the grid methods (planned motions only; their order, frame and unit checks are in
// solvers/grid) and the corner method (images; solvers/reprojection). These are listed here by
// name, so a new method of any other kind must get its own version of these properties before it
// can be registered.
TEST(Properties, EveryRegisteredMethodIsCovered) {
  std::vector<std::string> uncovered;
  for (const MethodInfo& m : Methods())
    if (m.needs_plan || m.input == MethodInput::kCorners) uncovered.push_back(m.name);
    else EXPECT_TRUE(m.input == MethodInput::kTargetPoses || m.input == MethodInput::kFixedPoints) << m.name;
  EXPECT_EQ(uncovered, (std::vector<std::string>{"grid", "grid-directions-circle", "grid-directions-two-point",
                                                  "grid-registration-circle", "grid-registration-two-point",
                                                  "grid-sphere", "grid-linear", "reprojection"}));
}

}  // namespace
}  // namespace handeye
