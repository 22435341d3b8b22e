// Properties every registry method must have (iterated over Methods(), so a new method is covered
// when it is registered): four suites by input, AX = XB methods on random stations, grid methods
// (needs_plan) on the stations of a jia2024 plan, fixed-point methods on the yang2025 scene, and
// corner methods (reprojection) on simulated corners:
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
#include <cstdio>
#include <map>
#include <random>

#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/sim/corners.h"
#include "handeye/sim/jia2024.h"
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

// The transformations of the properties, for every sample type with a robot pose.
template <typename Sample>
std::vector<Sample> BaseChanged(std::vector<Sample> v, const Pose& g) {
  for (Sample& s : v) s.base_from_flange = g * s.base_from_flange;
  return v;
}
template <typename Sample>
std::vector<Sample> RobotPosesInverted(std::vector<Sample> v) {
  for (Sample& s : v) s.base_from_flange = s.base_from_flange.inverse();
  return v;
}
std::vector<PoseSample> InMillimetres(std::vector<PoseSample> v) {
  for (PoseSample& s : v) {
    s.base_from_flange = ScaleTranslation(s.base_from_flange, 1000.0);
    s.cam_from_target = ScaleTranslation(s.cam_from_target, 1000.0);
  }
  return v;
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

// The methods the registry declares dependent on the length unit or the base frame under noise
// (MethodInfo::depends_on_length_unit, depends_on_base_frame): held to the size measured below
// instead of the exact property; every other method keeps the exact one. A new method that needs
// the exemption says so in its registry entry (the test fails otherwise).
bool DependsOnLengthUnit(const std::string& name) { return FindMethod(name)->depends_on_length_unit; }
bool DependsOnBaseFrame(const std::string& name) { return FindMethod(name)->depends_on_base_frame; }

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
  // The looser bound of a declared dependence (DependsOnLengthUnit, DependsOnBaseFrame).
  ::testing::AssertionResult NearThreeSigma(const Pose& a, const Pose& b) const {
    return test::IsNearPose(a, b, 3.0 * kSigmaRotDeg * kDegToRad, 3.0 * kSigmaTransM);
  }
  // How far a declared dependence moved the noisy answer, in sigma of one input pose.
  void PrintMoved(const char* what, const char* mount, const Pose& a, const Pose& b) const {
    std::printf("%s: the %s moves the %s mount by %.2f sigma_r, %.2f sigma_t\n", GetParam().c_str(),
                what, mount, RotationDistanceRad(a, b) / (kSigmaRotDeg * kDegToRad),
                TranslationDistanceM(a, b) / kSigmaTransM);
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
    const HandEyeResult a = Solve(*data), b = Solve(BaseChanged(*data, g));
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(b.flange_from_cam, a.flange_from_cam, 1e-9, 1e-9));
      EXPECT_TRUE(test::IsNearPose(b.base_from_target, g * a.base_from_target, 1e-9, 1e-9));
    } else if (DependsOnBaseFrame(GetParam())) {
      // OpenCV's AX = ZB baselines solve for base_from_world with the base's offset as the lever
      // arm of every rotation error in their translation equations, so the base frame weighs the
      // stations differently. Measured (printed below; this seed, |t_G| = 1.3 m; table in
      // docs/reliability.md section 2): camera mount 1.3 sigma_t (shah), 0.26 sigma_r and 2.8
      // sigma_t (li); target mount 1.0 sigma_t (shah), 8.7 sigma_t = 4.4 mm (li). Asserted: the
      // camera mount within 3 sigma, comparable to the noise; the target mount, whose position is
      // the one the base change moves, within 3 sigma_t plus the lever arm of 3 sigma_r over
      // |t_G| (3.4 mm here).
      PrintMoved("base frame", "camera", b.flange_from_cam, a.flange_from_cam);
      PrintMoved("base frame", "target", b.base_from_target, g * a.base_from_target);
      EXPECT_TRUE(NearThreeSigma(b.flange_from_cam, a.flange_from_cam));
      const double lever_m = 3.0 * kSigmaRotDeg * kDegToRad * g.translation().norm();
      EXPECT_TRUE(test::IsNearPose(b.base_from_target, g * a.base_from_target,
                                   3.0 * kSigmaRotDeg * kDegToRad, 3.0 * kSigmaTransM + lever_m));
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
    const HandEyeResult a = Solve(*data), b = Solve(InMillimetres(*data));
    const Pose back = ScaleTranslation(b.flange_from_cam, 1e-3);
    if (data == &clean_) {
      EXPECT_TRUE(test::IsNearPose(back, a.flange_from_cam, 1e-9, 1e-9));
    } else if (DependsOnLengthUnit(GetParam())) {
      // These fit rotation and translation in one least-squares problem, so the unit sets the
      // weight of one against the other: the answer depends on it. Measured (printed below; this
      // seed): docs/reliability.md section 2. Asserted: within 3 sigma, i.e. comparable to the
      // noise, never a wrong answer. Users: give lengths in metres (docs/reliability.md).
      PrintMoved("length unit", "camera", back, a.flange_from_cam);
      EXPECT_TRUE(NearThreeSigma(back, a.flange_from_cam));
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
    const HandEyeResult a = Solve(*data), b = Solve(RobotPosesInverted(*data), e2h);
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
    const HandEyeResult a = Solve(*data), b = Solve(BaseChanged(*data, g));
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
  FixedPointOptions& f = *mm_options.fixed_point;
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
    const HandEyeResult a = Solve(*data), b = Solve(RobotPosesInverted(*data), e2h);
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
    if (clean.fixed_point->screening.empty()) continue;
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

// ---------------------------------------------------------------------------------------------
// Grid methods (seed 002, needs_plan): random stations never fit them, so they get the stations of
// the jia2024 scene, sim::Jia2024Plan() (27 pure flange translations, 3 x 6 rotations about the
// flange origin, 4 compensation poses about a first estimate), robot poses as commanded. The
// registry entries recognise the segments from the robot poses (no plan labels), as
// `handeye calibrate --method grid` does.
// The method is closed form (SVD, Kabsch, a circle or two-point centre, closest point of lines, a
// linear or sphere fit), with every threshold a comparison of robot motions; each property below is
// an exact identity of that arithmetic, on noisy data as well as noise-free, so both are held to
// 1e-9 (rounding: measured below 3e-13 m on 0.17 m, 2e-15 rad). Two things they hold
// lib/solvers/src/grid.cpp to: the reference of a rotation group does not depend on the input
// order (with the first sample in input order a permutation would change the answer, and the
// circle variants would fail), and a planned rotation of exactly min_rotation_deg (2 deg,
// jia2024's step) is used whatever the rounding, so a change of base frame cannot move the answer.
// Eye-in-hand vs eye-to-hand does not apply: the grid method is eye-in-hand only (seed 002 moves
// the camera on the flange); asserted: eye-to-hand input is refused with that message, never
// answered.

std::vector<std::string> PlannedMethodNames() {
  std::vector<std::string> names;
  for (const MethodInfo& m : Methods())
    if (m.needs_plan) names.push_back(m.name);
  return names;
}

std::vector<PoseSample> GridSamples(const std::vector<sim::Jia2024Sample>& in) {
  std::vector<PoseSample> out;
  for (const auto& s : in) out.push_back({s.id, s.base_from_flange, s.cam_from_target});
  return out;
}

class GridMethodProperties : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    // Noise-free: no pixel noise, no robot error. Noisy: 0.1 px on every corner (the paper's
    // subpixel level; solvers/grid GridNoisy: 0.015 deg, 0.24 mm median error), robot exact so that
    // the recorded poses are the plan's (what the recognition needs). Same seed: same stations.
    sim::Jia2024Options o;
    o.repeatability_m = o.repeatability_deg = 0.0;
    o.absolute_offset_m = o.absolute_gradient = o.absolute_rotation_deg = 0.0;
    o.pixel_sigma_px = 0.0;
    std::mt19937_64 rng(test::TestSeed());
    clean_ = GridSamples(sim::SynthesizeJia2024(o, rng).grid);
    o.pixel_sigma_px = 0.1;
    std::mt19937_64 rng_noisy(test::TestSeed());
    noisy_ = GridSamples(sim::SynthesizeJia2024(o, rng_noisy).grid);
  }
  HandEyeResult Solve(const std::vector<PoseSample>& s, const SolverOptions& o = {}) const {
    HandEyeResult r = FindMethod(GetParam())->solve(s, o);
    EXPECT_TRUE(r.usable()) << r.message;
    return r;
  }
  std::vector<PoseSample> clean_, noisy_;
};

TEST_P(GridMethodProperties, SampleOrder) {
  std::mt19937_64 rng(test::TestSeed() + 1);
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    std::vector<PoseSample> shuffled = *data;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    ASSERT_NE(shuffled.front().id, data->front().id) << "the shuffle kept the start pose first";
    const HandEyeResult a = Solve(*data), b = Solve(shuffled);
    EXPECT_TRUE(test::IsNearPose(a.flange_from_cam, b.flange_from_cam, 1e-9, 1e-9));
  }
}

TEST_P(GridMethodProperties, BaseFrameChange) {
  const Pose g = BaseChange();
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    const HandEyeResult a = Solve(*data), b = Solve(BaseChanged(*data, g));
    EXPECT_TRUE(test::IsNearPose(b.flange_from_cam, a.flange_from_cam, 1e-9, 1e-9));
    EXPECT_TRUE(test::IsNearPose(b.base_from_target, g * a.base_from_target, 1e-9, 1e-9));
  }
}

TEST_P(GridMethodProperties, MillimetresInsteadOfMetres) {
  // The registry entries have no length option to scale (their GridOptions are fixed; the length
  // thresholds, 0.1 mm and 1 mm in metres, still separate the same motions in mm: grid steps are
  // 20 mm, recorded poses exact).
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    const HandEyeResult a = Solve(*data), b = Solve(InMillimetres(*data));
    EXPECT_TRUE(test::IsNearPose(ScaleTranslation(b.flange_from_cam, 1e-3), a.flange_from_cam, 1e-9, 1e-9));
  }
}

TEST_P(GridMethodProperties, EyeToHandIsRefusedNotAnswered) {
  SolverOptions e2h;
  e2h.setup = Setup::kEyeToHand;
  const HandEyeResult r = FindMethod(GetParam())->solve(RobotPosesInverted(clean_), e2h);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput) << r.message;
  EXPECT_FALSE(r.usable());
  EXPECT_NE(r.message.find("eye-in-hand only"), std::string::npos) << r.message;
}

INSTANTIATE_TEST_SUITE_P(Registry, GridMethodProperties, ::testing::ValuesIn(PlannedMethodNames()),
                         TestName);

// ---------------------------------------------------------------------------------------------
// Corner methods (MethodInput::kCorners: reprojection): the corners of the default scene of the
// pose methods above (20 stations, 9x6 board), the PnP poses only initialise.
// The reprojection cost is exactly invariant under each transformation below (pixels do not change
// with the order, the base frame or the length unit; inverting the robot poses and declaring
// eye-to-hand gives the same model), so the minimiser is the same: what is left is where
// Levenberg-Marquardt stops (relative step 1e-12). Noise-free: 1e-9. Noisy (0.3 px per coordinate):
// 1e-3 of the answer's own 1-sigma (the covariance the method reports, checked against the injected
// noise in solvers/reprojection); measured: at most 3.5e-12 rad and 5e-13 m against sigma 3.8e-4 rad
// and 6.4e-5 m. A method that weighted rotation against translation by the unit (as Andreff,
// Daniilidis and ViSP do) would move by about one sigma and fail.

class CornerMethodProperties : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(test::TestSeed());
    sim::Scene scene = sim::SynthesizeScene({}, rng);
    clean_ = sim::SceneCorners(scene);
    sim::NoiseOptions noise;
    noise.pixel_sigma_px = 0.3;
    sim::AddNoise(noise, rng, &scene);
    noisy_ = sim::SceneCorners(scene);
    const HandEyeResult r = Solve(noisy_);
    ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
    sigma_rot_rad_ = r.uncertainty.rotation_sigma_deg * kDegToRad;
    sigma_trans_m_ = r.uncertainty.translation_sigma_m;
    ASSERT_GT(sigma_rot_rad_, 0.0);
    ASSERT_GT(sigma_trans_m_, 0.0);
  }
  HandEyeResult Solve(const CornerDataset& d, const SolverOptions& o = {}) const {
    HandEyeResult r = FindMethod(GetParam())->solve_corners(d, o);
    EXPECT_TRUE(r.usable()) << r.message;
    return r;
  }
  // Noise-free 1e-9; noisy 1e-3 sigma (above).
  ::testing::AssertionResult Near(const CornerDataset* data, const Pose& a, const Pose& b) const {
    if (data == &clean_) return test::IsNearPose(a, b, 1e-9, 1e-9);
    return test::IsNearPose(a, b, 1e-3 * sigma_rot_rad_, 1e-3 * sigma_trans_m_);
  }
  CornerDataset clean_, noisy_;
  double sigma_rot_rad_ = 0.0, sigma_trans_m_ = 0.0;
};

TEST_P(CornerMethodProperties, SampleOrder) {
  std::mt19937_64 rng(test::TestSeed() + 1);
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    CornerDataset shuffled = *data;
    std::shuffle(shuffled.samples.begin(), shuffled.samples.end(), rng);
    const HandEyeResult a = Solve(*data), b = Solve(shuffled);
    EXPECT_TRUE(Near(data, a.flange_from_cam, b.flange_from_cam));
    EXPECT_TRUE(Near(data, a.base_from_target, b.base_from_target));
  }
}

TEST_P(CornerMethodProperties, BaseFrameChange) {
  const Pose g = BaseChange();
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    CornerDataset moved = *data;
    moved.samples = BaseChanged(moved.samples, g);
    const HandEyeResult a = Solve(*data), b = Solve(moved);
    EXPECT_TRUE(Near(data, b.flange_from_cam, a.flange_from_cam));
    EXPECT_TRUE(Near(data, b.base_from_target, g * a.base_from_target));
  }
}

TEST_P(CornerMethodProperties, MillimetresInsteadOfMetres) {
  // Every length x1000: robot and PnP translations and the board model; pixels, intrinsics and the
  // options (pixels, iterations) have no length.
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    CornerDataset mm = *data;
    for (Eigen::Vector3d& q : mm.points_in_target) q *= 1000.0;
    for (CornerSample& s : mm.samples) {
      s.base_from_flange = ScaleTranslation(s.base_from_flange, 1000.0);
      s.cam_from_target = ScaleTranslation(s.cam_from_target, 1000.0);
    }
    const HandEyeResult a = Solve(*data), b = Solve(mm);
    EXPECT_TRUE(Near(data, ScaleTranslation(b.flange_from_cam, 1e-3), a.flange_from_cam));
    EXPECT_TRUE(Near(data, ScaleTranslation(b.base_from_target, 1e-3), a.base_from_target));
  }
}

TEST_P(CornerMethodProperties, EyeInHandEyeToHandDuality) {
  SolverOptions e2h;
  e2h.setup = Setup::kEyeToHand;
  for (const auto* data : {&clean_, &noisy_}) {
    SCOPED_TRACE(data == &clean_ ? "noise-free" : "noisy");
    CornerDataset inverted = *data;
    inverted.samples = RobotPosesInverted(inverted.samples);
    const HandEyeResult a = Solve(*data), b = Solve(inverted, e2h);
    EXPECT_EQ(b.setup, Setup::kEyeToHand);
    EXPECT_TRUE(Near(data, b.base_from_cam, a.flange_from_cam));
    EXPECT_TRUE(Near(data, b.flange_from_target, a.base_from_target));
  }
}

// The corner method is robust with its robust loss (SolverOptions::reprojection.loss; Cauchy at
// 1 px). The gross outlier: one image whose corners are matched in reverse order (a board detected
// the other way round, the classic chessboard mistake): its pixels are off by up to the board's
// size in the image.
TEST_P(CornerMethodProperties, OneGrossOutlierMovesTheRobustAnswerLessThanTheNoise) {
  SolverOptions robust;
  robust.reprojection->loss = RobustLoss::kCauchy;
  const std::size_t k = noisy_.samples.size() / 2;
  CornerDataset spoiled = noisy_, without = noisy_;
  std::reverse(spoiled.samples[k].corners_px.begin(), spoiled.samples[k].corners_px.end());
  without.samples.erase(without.samples.begin() + static_cast<std::ptrdiff_t>(k));
  const HandEyeResult clean = Solve(noisy_, robust), r = Solve(spoiled, robust),
                      dropped = Solve(without, robust);
  // The property: within one sigma of the answer on the data without the outlier (measured 0.45
  // sigma_r, 0.92 sigma_t: the change that leaving one of the 20 images out makes, 0.1-0.5 sigma on
  // other seeds; the outlier itself adds nothing, next check).
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, clean.flange_from_cam, sigma_rot_rad_, sigma_trans_m_));
  // Why: Cauchy weighs a residual of e px by 1 / (1 + e^2), below 1/400 at the >= 20 px of the
  // reversed image, so the answer is that without the image, to 0.1 sigma (measured 0.002 sigma_r,
  // 0.02 sigma_t on five seeds).
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, dropped.flange_from_cam, 0.1 * sigma_rot_rad_,
                               0.1 * sigma_trans_m_));
  // And the outlier is gross: without the robust loss it moves the answer by more than 10 sigma.
  const HandEyeResult plain = Solve(spoiled), plain_clean = Solve(noisy_);
  EXPECT_GT(TranslationDistanceM(plain.flange_from_cam, plain_clean.flange_from_cam), 10.0 * sigma_trans_m_);
}

INSTANTIATE_TEST_SUITE_P(Registry, CornerMethodProperties,
                         ::testing::ValuesIn(NamesOf(MethodInput::kCorners)), TestName);

// Every registered method is in exactly one of the four suites above, chosen by its input (target
// poses, fixed points, corners) and needs_plan, so a new method is covered when it is registered.
// The properties that do not apply, by name, with the reason:
//   - eye-in-hand vs eye-to-hand, grid methods: eye-in-hand only (seed 002); the suite asserts that
//     eye-to-hand is refused (GridMethodProperties.EyeToHandIsRefusedNotAnswered);
//   - one gross outlier: only robust methods (an outlier screening or a robust loss): closed-loop,
//     yang2025 (screening) and reprojection (Cauchy loss); the pose and grid methods are least
//     squares without one, and the test finds the screening methods by running them.
TEST(Properties, EveryRegisteredMethodIsCovered) {
  std::map<std::string, int> suites;
  for (const auto& n : NamesOf(MethodInput::kTargetPoses)) ++suites[n];
  for (const auto& n : PlannedMethodNames()) ++suites[n];
  for (const auto& n : NamesOf(MethodInput::kFixedPoints)) ++suites[n];
  for (const auto& n : NamesOf(MethodInput::kCorners)) ++suites[n];
  std::vector<std::string> eye_in_hand_only;
  for (const MethodInfo& m : Methods()) {
    EXPECT_EQ(suites[m.name], 1) << m.name << " is in " << suites[m.name] << " property suites";
    if (m.needs_plan) {
      EXPECT_EQ(m.input, MethodInput::kTargetPoses) << m.name;
      eye_in_hand_only.push_back(m.name);
    }
  }
  EXPECT_EQ(suites.size(), Methods().size());
  EXPECT_EQ(eye_in_hand_only, (std::vector<std::string>{"grid", "grid-directions-circle", "grid-directions-two-point",
                                                        "grid-registration-circle", "grid-registration-two-point",
                                                        "grid-sphere", "grid-linear"}));
}

}  // namespace
}  // namespace handeye
