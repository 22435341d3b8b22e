// Seed 002 (Jia et al.) space-grid method: noise-free recovery by every variant, the errata of the
// paper (DESIGN.md section 2, docs/METHOD_JIA2024.md), bad input, and noise bounds.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <functional>
#include <cmath>
#include <random>

#include "handeye/sim/grid_plan.h"
#include "handeye/sim/jia2024.h"
#include "handeye/solvers/grid.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

sim::Jia2024Options NoiseFree() {
  sim::Jia2024Options o;
  o.pixel_sigma_px = 0.0;
  o.repeatability_m = o.repeatability_deg = 0.0;
  o.absolute_offset_m = o.absolute_gradient = o.absolute_rotation_deg = 0.0;
  return o;
}

std::vector<PoseSample> Samples(const std::vector<sim::Jia2024Sample>& in) {
  std::vector<PoseSample> out;
  for (const auto& s : in) out.push_back({s.id, s.base_from_flange, s.cam_from_target});
  return out;
}

struct Variant {
  GridRotationFrom rotation;
  GridPositionFrom position;
  GridCompensation compensation;
};

std::vector<Variant> AllVariants() {
  std::vector<Variant> v;
  for (auto r : {GridRotationFrom::kDirections, GridRotationFrom::kRegistration})
    for (auto p : {GridPositionFrom::kCircle, GridPositionFrom::kTwoPoint})
      for (auto c : {GridCompensation::kNone, GridCompensation::kSphere, GridCompensation::kLinear})
        v.push_back({r, p, c});
  return v;
}

GridOptions Options(const Variant& v) {
  GridOptions g;
  g.rotation = v.rotation;
  g.position = v.position;
  g.compensation = v.compensation;
  return g;
}

std::string Name(const Variant& v) {
  return std::string(ToString(v.rotation)) + "/" + ToString(v.position) + "/" + ToString(v.compensation);
}

// Noise-free: every variant, from the plan labels and from the robot poses alone, to 1e-9.
TEST(GridNoiseFree, EveryVariantRecoversTheMount) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Jia2024Scene scene = sim::SynthesizeJia2024(NoiseFree(), rng);
  const std::vector<PoseSample> samples = Samples(scene.grid);
  ASSERT_EQ(samples.size(), scene.plan.poses.size()) << "a noise-free pose left the view";
  for (const Variant& v : AllVariants()) {
    for (bool use_labels : {true, false}) {
      SCOPED_TRACE(Name(v) + (use_labels ? " labels" : " recognised"));
      GridReport rep;
      const HandEyeResult r = SolveGrid(samples, Options(v), SolverOptions{},
                                        use_labels ? scene.labels : std::vector<GridLabel>{}, &rep);
      ASSERT_TRUE(r.usable()) << r.message;
      EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, scene.flange_from_cam, 1e-9, 1e-9));
      if (v.compensation != GridCompensation::kNone) {
        // The compensation poses were planned about a first estimate 2.7 mm off: the compensated
        // answer is exact, so compensation corrected that error (not a no-op).
        EXPECT_TRUE(rep.compensation.applied) << rep.compensation.note;
        EXPECT_NEAR((rep.compensation.planned_centre_in_flange - scene.flange_from_cam.translation()).norm(),
                    scene.options.first_estimate_error_m.norm(), 1e-9);
        EXPECT_NEAR(rep.compensation.sphere_radius_m, scene.options.first_estimate_error_m.norm(), 1e-9);
      }
    }
  }
}

TEST(GridNoiseFree, RegistryVariantsRecoverTheMountFromRecognisedSegments) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Jia2024Scene scene = sim::SynthesizeJia2024(NoiseFree(), rng);
  const std::vector<PoseSample> samples = Samples(scene.grid);
  int count = 0;
  for (const MethodInfo& m : Methods()) {
    if (m.name.rfind("grid", 0) != 0) continue;
    ++count;
    SCOPED_TRACE(m.name);
    const HandEyeResult r = m.solve(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_EQ(r.method, m.name);
    EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, scene.flange_from_cam, 1e-9, 1e-9));
    for (const SampleResidual& s : r.residuals) EXPECT_LT(s.translation_m, 1e-9) << s.id;
  }
  EXPECT_EQ(count, 7);
}

// Rotations about a point other than the flange origin (here 0.1 m out along flange z, a TCP):
// the correction p' = p + cam_R_flange R^T t from the known robot poses makes them usable.
TEST(GridNoiseFree, RotationsAboutAnotherPointUseTheRobotPoses) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Jia2024Options o = NoiseFree();
  const sim::Jia2024Scene base = sim::SynthesizeJia2024(o, rng);
  std::vector<PoseSample> samples;
  std::vector<GridLabel> labels;
  const Pose start = base.plan.poses[0].base_from_flange;
  auto observe = [&](const std::string& id, const Pose& flange) {
    samples.push_back({id, flange, (flange * base.flange_from_cam).inverse() * base.base_from_target});
  };
  int n = 0;
  for (int k = 0; k < 3; ++k) {  // grid along X, Y, Z
    for (double s : {0.0, 0.02}) {
      if (k > 0 && s == 0.0) continue;
      const std::string id = std::to_string(++n);
      observe(id, start * MakePose(Eigen::Matrix3d::Identity(), s * Eigen::Vector3d::Unit(k)));
      labels.push_back({id, GridRole::kTranslation, 0});
    }
  }
  const Eigen::Vector3d tcp(0.0, 0.0, 0.1);
  for (int axis = 0; axis < 3; ++axis) {
    labels.push_back({"1", GridRole::kRotation, axis});
    for (double deg : {-5.0, 5.0}) {
      const std::string id = std::to_string(++n);
      observe(id, sim::RotateFlangeAbout(start, tcp, ExpSO3(deg * kDeg * Eigen::Vector3d::Unit(axis))));
      labels.push_back({id, GridRole::kRotation, axis});
    }
  }
  for (const Variant& v : {Variant{GridRotationFrom::kRegistration, GridPositionFrom::kTwoPoint, GridCompensation::kNone},
                           Variant{GridRotationFrom::kDirections, GridPositionFrom::kCircle, GridCompensation::kNone}}) {
    SCOPED_TRACE(Name(v));
    const HandEyeResult r = SolveGrid(samples, Options(v), SolverOptions{}, labels);
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, base.flange_from_cam, 1e-9, 1e-9));
  }
}

// ---- errata -------------------------------------------------------------------------------

struct Exact {
  sim::Jia2024Scene scene;
  Eigen::Matrix3d cam_r_flange;
  Eigen::Vector3d origin_in_cam;
  Eigen::Vector3d p0;  // target origin in the camera at the start pose
  std::vector<PoseSample> samples;
};

Exact MakeExact() {
  std::mt19937_64 rng(test::TestSeed());
  Exact e{sim::SynthesizeJia2024(NoiseFree(), rng), {}, {}, {}, {}};
  const Pose cam_from_flange = e.scene.flange_from_cam.inverse();
  e.cam_r_flange = cam_from_flange.linear();
  e.origin_in_cam = cam_from_flange.translation();
  e.samples = Samples(e.scene.grid);
  e.p0 = e.samples[0].cam_from_target.translation();
  return e;
}

// Target origin in the camera after the flange moved by d (its own frame).
Eigen::Vector3d AfterTranslation(const Exact& e, const Eigen::Vector3d& d) {
  const Pose start = e.scene.grid[0].base_from_flange;
  const Pose f = start * MakePose(Eigen::Matrix3d::Identity(), d);
  return ((f * e.scene.flange_from_cam).inverse() * e.scene.base_from_target).translation();
}

TEST(Jia2024Errata, PrintedEq1To4GiveAReflection) {
  const Exact e = MakeExact();
  Eigen::Matrix3d printed, corrected;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d t = AfterTranslation(e, 0.02 * Eigen::Vector3d::Unit(k)) - e.p0;  // eq. (1)
    printed.col(k) = t.normalized();                                                   // eq. (2)-(3)
    corrected.col(k) = -t.normalized();
  }
  EXPECT_NEAR(printed.determinant(), -1.0, 1e-9);                                    // eq. (4)
  EXPECT_NEAR((printed + e.cam_r_flange).norm(), 0.0, 1e-9);  // minus the rotation
  EXPECT_NEAR(corrected.determinant(), 1.0, 1e-9);
  EXPECT_NEAR((corrected - e.cam_r_flange).norm(), 0.0, 1e-9);
}

TEST(Jia2024Errata, RegistrationNeedsTheNegatedGrid) {
  const Exact e = MakeExact();
  Eigen::Matrix3Xd q(3, 27), p(3, 27);
  int k = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int l = -1; l <= 1; ++l, ++k) {
        const Eigen::Vector3d d(0.02 * i, 0.02 * j, 0.02 * l);
        q.col(k) = d;  // the planned grid as printed (eq. 5)
        p.col(k) = AfterTranslation(e, d);
      }
  const Eigen::Matrix3d as_printed = Eigen::umeyama(q, p, false).topLeftCorner<3, 3>();
  const Eigen::Matrix3d negated = Eigen::umeyama(Eigen::Matrix3Xd(-q), p, false).topLeftCorner<3, 3>();
  // A symmetric grid: the best rotation onto the reflected set is off by 180 deg.
  EXPECT_GT(RotationDistanceRad(as_printed, e.cam_r_flange), 90.0 * kDeg);
  EXPECT_LT(RotationDistanceRad(negated, e.cam_r_flange), 1e-9);
}

TEST(Jia2024Errata, Eq9And10DesignMatrixIsRankDeficientWhileThePlaneCircleFitIsExact) {
  const Exact e = MakeExact();
  // Seven points on the circle of a rotation about flange X (the plan's rotation group 0).
  const Eigen::Vector3d axis = e.cam_r_flange.col(0);
  std::vector<Eigen::Vector3d> pts;
  Eigen::MatrixXd a(7, 7);
  for (int k = 0; k < 7; ++k) {
    const double deg = -6.0 + 2.0 * k;
    const Eigen::Vector3d p = e.origin_in_cam + ExpSO3(-deg * kDeg * axis) * (e.p0 - e.origin_in_cam);
    pts.push_back(p);
    a.row(k) << p.x(), p.y(), p.z(), -2 * p.x(), -2 * p.y(), -2 * p.z(), 1.0;  // eq. (9)
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
  svd.setThreshold(1e-10);
  // Columns 4-6 are -2 x columns 1-3: rank <= 4 of 7 for any points, 3 for coplanar ones.
  EXPECT_LE(svd.rank(), 4);
  Eigen::Vector3d centre, normal;
  double radius;
  ASSERT_TRUE(FitCircle3d(pts, &centre, &normal, &radius));
  const Eigen::Vector3d foot = e.origin_in_cam + axis * axis.dot(e.p0 - e.origin_in_cam);
  EXPECT_LT((centre - foot).norm(), 1e-9);
  EXPECT_NEAR(std::abs(normal.dot(axis)), 1.0, 1e-9);
}

TEST(Jia2024Errata, PrintedEq11IsGarbledTheLeastSquaresPointIsExact) {
  const Exact e = MakeExact();
  const Eigen::Vector3d ty = e.cam_r_flange.col(1), tz = e.cam_r_flange.col(2);
  const Eigen::Vector3d c = e.origin_in_cam;
  // Points on the Y and Z axis lines (the circle centres p_Y, p_Z of eq. 10).
  const Eigen::Vector3d py = c + 0.07 * ty, pz = c - 0.11 * tz;
  // The printed solution for l_Z.
  const double printed = ty.x() / (tz.y() * ty.x() - tz.x()) *
                         ((ty.y() * pz.x() - py.x()) / ty.x() + py.y() - pz.y());
  // Solving the x and y rows of eq. (11) properly.
  const double solved = ty.x() / (tz.y() * ty.x() - ty.y() * tz.x()) *
                        (ty.y() * (pz.x() - py.x()) / ty.x() + py.y() - pz.y());
  EXPECT_NEAR(solved, 0.11, 1e-9);  // c = p_Z + l_Z t_Z
  EXPECT_GT(std::abs(printed - 0.11), 1e-3);
  Eigen::Vector3d closest;
  ASSERT_TRUE(ClosestPointOfLines({py, pz}, {ty, tz}, &closest));
  EXPECT_LT((closest - c).norm(), 1e-9);
}

TEST(Jia2024Errata, Eq17IsRightOnlyWithTheCorrectedAxisSign) {
  const Exact e = MakeExact();
  const Eigen::Vector3d ty = e.cam_r_flange.col(1);
  const double beta = 6.0 * kDeg;
  const Eigen::Vector3d p1 = e.p0;
  const Eigen::Vector3d p2 = e.origin_in_cam + ExpSO3(-beta * ty) * (p1 - e.origin_in_cam);
  const Eigen::Vector3d foot = e.origin_in_cam + ty * ty.dot(p1 - e.origin_in_cam);
  EXPECT_LT((TwoPointCentre(p1, p2, ty, beta) - foot).norm(), 1e-9);
  // The axis of eq. (1)-(3) as printed is -t_Y: the centre lands on the wrong side of the chord.
  EXPECT_GT((TwoPointCentre(p1, p2, -ty, beta) - foot).norm(), 0.01);
}

// ---- bad input ----------------------------------------------------------------------------

HandEyeResult Solve(const std::vector<PoseSample>& s, GridOptions g = {}, SolverOptions o = {}) {
  return SolveGrid(s, g, o);
}

std::vector<PoseSample> Pick(const Exact& e, const std::function<bool(const sim::PlannedPose&)>& keep) {
  std::vector<PoseSample> out;
  for (std::size_t i = 0; i < e.scene.plan.poses.size(); ++i)
    if (keep(e.scene.plan.poses[i])) out.push_back(e.samples[i]);
  return out;
}

TEST(GridBadInput, NoRotationSegments) {
  const Exact e = MakeExact();
  const auto r = Solve(Pick(e, [](const sim::PlannedPose& p) { return p.role == GridRole::kTranslation; }));
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
  EXPECT_NE(r.message.find("no rotation segments"), std::string::npos) << r.message;
}

TEST(GridBadInput, TooFewTranslations) {
  const Exact e = MakeExact();
  const auto r = Solve(Pick(e, [](const sim::PlannedPose& p) { return p.role == GridRole::kRotation || p.id == "1"; }));
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
  EXPECT_NE(r.message.find("no pure translations"), std::string::npos) << r.message;
}

TEST(GridBadInput, CollinearTranslations) {
  const Exact e = MakeExact();
  // Grid poses on the flange X axis only (y = z = 0), plus the rotations.
  const auto keep = [](const sim::PlannedPose& p) {
    return p.role != GridRole::kTranslation || p.id == "1" ||
           p.motion.find("y=0 z=0") != std::string::npos;
  };
  const auto r = Solve(Pick(e, keep));
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
  EXPECT_NE(r.message.find("collinear"), std::string::npos) << r.message;
  GridOptions g;
  g.rotation = GridRotationFrom::kDirections;
  const auto d = Solve(Pick(e, keep), g);
  EXPECT_EQ(d.status, SolveStatus::kDegenerate);
  EXPECT_NE(d.message.find("at least two flange axes"), std::string::npos) << d.message;
}

TEST(GridBadInput, RotationsAboutOneAxisOnly) {
  const Exact e = MakeExact();
  const auto r = Solve(Pick(e, [](const sim::PlannedPose& p) {
    return p.role == GridRole::kTranslation || p.motion.rfind("rot X", 0) == 0;
  }));
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
  EXPECT_NE(r.message.find("nearly the same axis"), std::string::npos) << r.message;
}

TEST(GridBadInput, CircleNeedsThreeSamplesPerAxis) {
  const Exact e = MakeExact();
  // One rotation per axis: two-point works, the circle cannot.
  const auto keep = [](const sim::PlannedPose& p) {
    return p.role == GridRole::kTranslation || p.motion.find("+6 deg") != std::string::npos;
  };
  EXPECT_TRUE(Solve(Pick(e, keep)).usable());
  GridOptions g;
  g.position = GridPositionFrom::kCircle;
  const auto r = Solve(Pick(e, keep), g);
  EXPECT_EQ(r.status, SolveStatus::kDegenerate);
  EXPECT_NE(r.message.find("circle fit needs 3 or more samples"), std::string::npos) << r.message;
}

TEST(GridBadInput, CompensationWithoutCompensationPoses) {
  const Exact e = MakeExact();
  GridOptions g;
  g.compensation = GridCompensation::kSphere;
  const auto r = Solve(Pick(e, [](const sim::PlannedPose& p) { return p.role != GridRole::kCompensation; }), g);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("compensation requested but 0"), std::string::npos) << r.message;
}

TEST(GridBadInput, EyeToHandNaNAndLabels) {
  const Exact e = MakeExact();
  SolverOptions o;
  o.setup = Setup::kEyeToHand;
  EXPECT_EQ(Solve(e.samples, {}, o).status, SolveStatus::kInvalidInput);
  std::vector<PoseSample> bad = e.samples;
  bad[3].cam_from_target.translation().x() = std::nan("");
  const auto r = Solve(bad);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("sample " + bad[3].id), std::string::npos) << r.message;
  const auto l = SolveGrid(e.samples, {}, {}, {{"nope", GridRole::kTranslation, 0}});
  EXPECT_EQ(l.status, SolveStatus::kInvalidInput);
  EXPECT_NE(l.message.find("no sample id matches"), std::string::npos) << l.message;
}

}  // namespace
}  // namespace handeye
namespace handeye {
namespace {

struct Errors {
  std::vector<double> rot_deg, trans_mm;
  double Median(std::vector<double> v) const { std::sort(v.begin(), v.end()); return v[v.size() / 2]; }
  double P95(std::vector<double> v) const { std::sort(v.begin(), v.end()); return v[(v.size() * 95) / 100 - 1]; }
  double Mean(const std::vector<double>& v) const { double s = 0; for (double x : v) s += x; return s / v.size(); }
};

// K scenes with pixel noise only (robot exact), seeds base .. base + K - 1.
Errors RunScenes(double px, GridOptions g, int k, std::uint64_t base, double* improved_fraction = nullptr) {
  Errors e;
  int improved = 0;
  for (int seed = 0; seed < k; ++seed) {
    sim::Jia2024Options o = NoiseFree();
    o.pixel_sigma_px = px;
    std::mt19937_64 rng(base + seed);
    const sim::Jia2024Scene scene = sim::SynthesizeJia2024(o, rng);
    GridReport rep;
    const HandEyeResult r = SolveGrid(Samples(scene.grid), g, SolverOptions{}, scene.labels, &rep);
    EXPECT_TRUE(r.usable()) << r.message;
    e.rot_deg.push_back(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) / kDeg);
    e.trans_mm.push_back(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam) * 1e3);
    if (g.compensation != GridCompensation::kNone) {
      const double before = (rep.compensation.translation_before_m - scene.flange_from_cam.translation()).norm();
      improved += e.trans_mm.back() * 1e-3 < before;
    }
  }
  if (improved_fraction) *improved_fraction = static_cast<double>(improved) / k;
  return e;
}

// Every error here is first order in the pixel noise (the PnP noise model is the linearised
// Gauss-Newton step, the method is closed form), so error = k * sigma_px. The constants k come from
// a recorded reference run (seeds 100..129, 30 scenes, sigma 0.1 px, registration/two-point:
// rotation median 0.0149 deg, p95 0.048 deg; translation median 0.243 mm, p95 0.435 mm; circle fit
// translation median 5.4 mm) with a factor 2 margin: per px, rotation median 0.3 deg, p95 1.0 deg;
// translation median 5 mm, p95 9 mm.
TEST(GridNoisy, ErrorIsBoundedByThePixelNoiseAndScalesWithIt) {
  for (auto rot : {GridRotationFrom::kDirections, GridRotationFrom::kRegistration}) {
    SCOPED_TRACE(ToString(rot));
    GridOptions g;
    g.rotation = rot;
    const double px = 0.1;
    const Errors e1 = RunScenes(px, g, 20, test::TestSeed());
    const Errors e2 = RunScenes(2 * px, g, 20, test::TestSeed());
    EXPECT_LT(e1.Median(e1.rot_deg), 0.3 * px);
    EXPECT_LT(e1.P95(e1.rot_deg), 1.0 * px);
    EXPECT_LT(e1.Median(e1.trans_mm), 5.0 * px);
    EXPECT_LT(e1.P95(e1.trans_mm), 9.0 * px);
    // Same seeds, twice the noise: twice the error (STYLE: 1.5-2.5x).
    const double ratio_t = e2.Mean(e2.trans_mm) / e1.Mean(e1.trans_mm);
    const double ratio_r = e2.Mean(e2.rot_deg) / e1.Mean(e1.rot_deg);
    EXPECT_GT(ratio_t, 1.5);
    EXPECT_LT(ratio_t, 2.5);
    EXPECT_GT(ratio_r, 1.5);
    EXPECT_LT(ratio_r, 2.5);
  }
}

// The circle fit on the plan's short arcs (7 points over 12 deg) against the two-point formula on
// the same samples: the fit does not know the angles and its centre is ill-determined along the
// chord normal (reference run: 5.4 mm vs 0.24 mm median at 0.1 px).
TEST(GridNoisy, CircleFitOnShortArcsIsFarWorseThanTwoPoint) {
  GridOptions two, circle;
  circle.position = GridPositionFrom::kCircle;
  const Errors a = RunScenes(0.1, two, 20, test::TestSeed());
  const Errors b = RunScenes(0.1, circle, 20, test::TestSeed());
  EXPECT_GT(b.Median(b.trans_mm), 5.0 * a.Median(a.trans_mm));
}

// Eq. (18)-(19): the compensation rotations (5 deg) move the camera-offset point by only
// |delta| * 0.09, so the five camera positions span ~0.2 mm: the sphere fit is ill-conditioned
// (condition ~1e5 even noise-free) and at 0.1 px it makes the answer worse in most runs
// (reference run: 0 of 20 improved). The test records that it does not reliably help.
TEST(GridNoisy, SphereCompensationIsIllConditionedAndDoesNotReliablyHelp) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Jia2024Scene scene = sim::SynthesizeJia2024(NoiseFree(), rng);
  GridOptions g;
  g.compensation = GridCompensation::kSphere;
  GridReport rep;
  ASSERT_TRUE(SolveGrid(Samples(scene.grid), g, SolverOptions{}, scene.labels, &rep).usable());
  EXPECT_GT(rep.compensation.condition, 1e4);
  double improved = 0;
  const Errors e = RunScenes(0.1, g, 20, test::TestSeed(), &improved);
  const Errors plain = RunScenes(0.1, GridOptions{}, 20, test::TestSeed());
  EXPECT_LT(improved, 0.5);
  EXPECT_GT(e.Median(e.trans_mm), plain.Median(plain.trans_mm));
}

}  // namespace
}  // namespace handeye
