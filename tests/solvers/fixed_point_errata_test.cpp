// Each erratum of seed 000 (DESIGN.md section 2, docs/METHOD_YANG2025.md "Errata") confirmed on
// simulated data, and how the project's variants resolve it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include "handeye/sim/yang2025.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/validate.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

sim::Yang2025Scene NoisyScene(std::mt19937_64& rng, int outliers = 0) {
  sim::Yang2025Options o;
  o.test_samples = 0;
  o.outlier_count = outliers;
  return sim::SynthesizeYang2025(o, rng);
}

std::vector<std::size_t> Order(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

// Eq. (25) for a given X: sum over samples of |T_i X P_C^i - P_m|^2 (single point).
double PaperCost(const std::vector<FixedPointSample>& s, const Pose& x) {
  std::vector<Eigen::Vector3d> p;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const FixedPointSample& f : s) {
    p.push_back(f.base_from_flange * (x * f.points[0].p_in_cam));
    mean += p.back();
  }
  mean /= static_cast<double>(s.size());
  double cost = 0.0;
  for (const Eigen::Vector3d& v : p) cost += (v - mean).squaredNorm();
  return cost;
}

// Erratum 1: eq. (9)-(10) difference consecutive samples, so with noise the linear answer depends
// on the order of the samples; the joint (order-free) form and closed-loop do not.
TEST(Yang2025Errata, ConsecutiveFormDependsOnSampleOrderJointFormDoesNot) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoisyScene(rng);
  std::vector<std::size_t> order = Order(scene.train.size());
  std::vector<std::size_t> shuffled = order;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const LinearFixedPointEstimate a = SolveConsecutiveLinear(scene.train, order, Setup::kEyeInHand);
  const LinearFixedPointEstimate b =
      SolveConsecutiveLinear(scene.train, shuffled, Setup::kEyeInHand);
  ASSERT_EQ(a.status, SolveStatus::kConverged) << a.message;
  ASSERT_EQ(b.status, SolveStatus::kConverged) << b.message;
  const double consecutive_change_m = (a.translation_m - b.translation_m).norm();
  const double consecutive_rot_change = (a.rotation_raw - b.rotation_raw).norm();
  const LinearFixedPointEstimate c = SolveJointLinear(scene.train, order, {});
  const LinearFixedPointEstimate d = SolveJointLinear(scene.train, shuffled, {});
  const double joint_change_m = (c.translation_m - d.translation_m).norm();
  RecordProperty("consecutive_t0_change_mm", std::to_string(consecutive_change_m * 1e3));
  // Noise of a few mm on P_C moves t0 by millimetres when the pairs change; the joint form only by
  // rounding.
  EXPECT_GT(consecutive_change_m, 1e-4);
  EXPECT_GT(consecutive_rot_change, 1e-4);
  EXPECT_LT(joint_change_m, 1e-12);

  // Whole methods: closed-loop gives the same answer in any order (to its LM tolerance).
  std::vector<FixedPointSample> permuted;
  for (std::size_t i : shuffled) permuted.push_back(scene.train[i]);
  const HandEyeResult cl_a = SolveClosedLoop(scene.train);
  const HandEyeResult cl_b = SolveClosedLoop(permuted);
  ASSERT_TRUE(cl_a.usable() && cl_b.usable()) << cl_a.message << " / " << cl_b.message;
  EXPECT_TRUE(test::IsNearPose(cl_a.flange_from_cam, cl_b.flange_from_cam, 1e-10, 1e-10));
}

// Erratum 2a: Gram-Schmidt does not project onto SO(3): a linear estimate whose third column points
// the wrong way comes out left-handed, while the SVD projection is a rotation.
TEST(Yang2025Errata, GramSchmidtCanReturnALeftHandedFrame) {
  const Eigen::Matrix3d r = sim::Yang2025FlangeFromCam().linear();
  Eigen::Matrix3d m = r;
  m.col(2) = -0.2 * r.col(2) + 0.05 * r.col(0);  // a noisy solve can flip the weakest column
  const Eigen::Matrix3d gs = GramSchmidt(m);
  EXPECT_NEAR((gs.transpose() * gs - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(gs.determinant(), -1.0, 1e-12);
  const Eigen::Matrix3d proj = ProjectToSO3(m);
  EXPECT_NEAR(proj.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(IsRotation(proj, 1e-12));
}

// Erratum 2b: t0 is not re-solved after orthogonalisation: with noise, t0 of the linear solve does
// not minimise the paper's own cost (eq. 25) for the orthogonalised R; re-solving it does better.
TEST(Yang2025Errata, TranslationIsNotReSolvedAfterOrthogonalisation) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoisyScene(rng);
  const LinearFixedPointEstimate lin =
      SolveConsecutiveLinear(scene.train, Order(scene.train.size()), Setup::kEyeInHand);
  ASSERT_EQ(lin.status, SolveStatus::kConverged);
  const Eigen::Matrix3d r = GramSchmidt(lin.rotation_raw);
  // Re-solve t (and P_B) for that R: sum_i |R_i (R p_i + t) + t_i - P|^2 is linear least squares.
  const std::size_t n = scene.train.size();
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& f = scene.train[i].base_from_flange;
    a.block<3, 3>(3 * i, 0) = f.linear();
    a.block<3, 3>(3 * i, 3) = -Eigen::Matrix3d::Identity();
    b.segment<3>(3 * i) = -f.linear() * r * scene.train[i].points[0].p_in_cam - f.translation();
  }
  const Eigen::VectorXd tp = a.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
  const double cost_printed = PaperCost(scene.train, MakePose(r, lin.translation_m));
  const double cost_resolved = PaperCost(scene.train, MakePose(r, tp.head<3>()));
  RecordProperty("cost_ratio", std::to_string(cost_printed / cost_resolved));
  EXPECT_GT(cost_printed, 1.01 * cost_resolved);
  EXPECT_GT((lin.translation_m - tp.head<3>()).norm(), 1e-5);
}

// Erratum 3: eq. (22) is the transpose of the Hamilton formula: with the quaternion of X it gives
// the inverse rotation. The LM here uses the Hamilton convention (Eigen's) and converts the initial
// value with it.
TEST(Yang2025Errata, PrintedQuaternionMatrixIsTheInverseRotation) {
  std::mt19937_64 rng(test::TestSeed());
  const Eigen::Quaterniond q(sim::Yang2025FlangeFromCam().linear());
  const Eigen::Vector4d abcd(q.w(), q.x(), q.y(), q.z());
  const Eigen::Matrix3d hamilton = RotationFromQuaternionHamilton(abcd);
  const Eigen::Matrix3d printed = RotationFromQuaternionEq22(abcd);
  EXPECT_LT((hamilton - q.toRotationMatrix()).norm(), 1e-14);
  EXPECT_LT((printed - hamilton.transpose()).norm(), 1e-14);
  EXPECT_LT((printed * q.toRotationMatrix() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_GT(RotationDistanceRad(printed, q.toRotationMatrix()), 1e-3);
  // The convention matters end to end: the solution of yang2025 is X, not X^-1.
  const sim::Yang2025Scene scene = NoisyScene(rng);
  const HandEyeResult r = SolveYang2025(scene.train_true);
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, scene.flange_from_cam, 1e-9, 1e-9));
}

// Erratum 4: the 7-parameter LM as printed has no |q| = 1 constraint, and |q| drifts (|q|^2 acts as
// a scale on P_C that absorbs depth noise); the model normalised inside keeps a rotation.
TEST(Yang2025Errata, QuaternionNormDriftsWithoutNormalisation) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoisyScene(rng);
  const std::vector<std::size_t> all = Order(scene.train.size());
  const Pose start = scene.flange_from_cam;  // the same start for both models
  const QuaternionLmResult printed = RefineQuaternionLm(scene.train, all, start, false, {});
  const QuaternionLmResult ours = RefineQuaternionLm(scene.train, all, start, true, {});
  RecordProperty("printed_q_norm", std::to_string(printed.q_norm_before_reset));
  EXPECT_GT(std::abs(printed.q_norm_before_reset - 1.0), 1e-4);
  EXPECT_FALSE(IsRotation(printed.rotation_model, 1e-6));
  EXPECT_NEAR(ours.q_abcd.norm(), 1.0, 1e-14);
  EXPECT_TRUE(IsRotation(ours.rotation_model, 1e-12));
  EXPECT_TRUE(IsRotation(ours.hand_from_cam.linear(), 1e-12));
  // The printed model "wins" on its cost only by leaving the rotations.
  EXPECT_LT(printed.cost, ours.cost);
}

// Erratum 5: with the population sigma (eq. 19), k equal values among n have |Z| <= sqrt((n-k)/k):
// two equal outliers among 20 score at most exactly 3 and are never removed by |Z| > 3.
TEST(Yang2025Errata, TwoEqualOutliersAmongTwentyScoreExactlyThree) {
  std::vector<Eigen::Vector3d> values(18, Eigen::Vector3d(0.5, 0.0, 0.1));
  values.push_back(Eigen::Vector3d(0.5, 0.0, 0.125));  // +25 mm in z, twice
  values.push_back(Eigen::Vector3d(0.5, 0.0, 0.125));
  const std::vector<Eigen::Vector3d> z = PopulationZScores(values);
  EXPECT_NEAR(z[18].z(), 3.0, 1e-12);
  EXPECT_NEAR(z[19].z(), 3.0, 1e-12);
  EXPECT_NEAR(z[0].z(), -1.0 / 3.0, 1e-12);
}

TEST(Yang2025Errata, TwoEqualOutliersSurviveZScoresButNotClosedLoop) {
  // A bad capture recorded twice (same robot pose, same 10 mm error on P_C): under any X its two
  // P_B are equal, so the paper's rule can never remove them. Noise as in the paper's scenario.
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Scene scene = NoisyScene(rng);
  std::vector<FixedPointSample> s(scene.train.begin(), scene.train.begin() + 19);
  const Eigen::Vector3d error(0.006, -0.005, 0.006);  // ~10 mm
  s[7].points[0].p_in_cam += error;
  FixedPointSample copy = s[7];
  copy.id = "7-again";
  s.push_back(copy);
  ASSERT_EQ(s.size(), 20u);
  const HandEyeResult paper = SolveYang2025(s);
  ASSERT_TRUE(paper.usable()) << paper.message;
  ASSERT_FALSE(paper.fixed_point->screening.empty());
  for (const ScreeningIteration& it : paper.fixed_point->screening)
    for (const ScreeningSample& ss : it.samples)
      if (ss.id == "8" || ss.id == "7-again") {
        EXPECT_LE(ss.statistic, 3.0 + 1e-9) << ss.id;
      }
  for (const RejectedSample& r : paper.rejected) {
    EXPECT_NE(r.id, "8");
    EXPECT_NE(r.id, "7-again");
  }
  const HandEyeResult ours = SolveClosedLoop(s);
  ASSERT_TRUE(ours.usable()) << ours.message;
  std::vector<std::string> removed;
  for (const RejectedSample& r : ours.rejected) removed.push_back(r.id);
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{"7-again", "8"}));
  // And its answer is the better one.
  EXPECT_LT(RotationDistanceRad(ours.flange_from_cam, scene.flange_from_cam),
            RotationDistanceRad(paper.flange_from_cam, scene.flange_from_cam));
  RecordProperty("paper_error_deg",
                 std::to_string(RotationDistanceRad(paper.flange_from_cam, scene.flange_from_cam) *
                                kRadToDeg));
}

// Every screening iteration is recorded (Fig. 6 needs it): P_B, Z-scores, removals and why.
TEST(Yang2025Screening, RecordsEveryIteration) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = NoisyScene(rng, 2);
  const HandEyeResult r = SolveYang2025(scene.train);
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_FALSE(r.fixed_point->screening.empty());
  std::size_t removed = 0;
  for (const ScreeningIteration& it : r.fixed_point->screening) {
    EXPECT_EQ(it.rule, ScreeningRule::kZScore);
    EXPECT_GT(it.z_range_m, 0.0);
    for (const ScreeningSample& ss : it.samples) {
      EXPECT_TRUE(ss.p_in_base.allFinite());
      EXPECT_NEAR(ss.statistic, ss.z_score.cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_EQ(ss.threshold, 3.0);
    }
    for (const RejectedSample& rej : it.removed)
      EXPECT_NE(rej.reason.find("|Z| ="), std::string::npos);
    removed += it.removed.size();
  }
  EXPECT_EQ(removed, r.rejected.size());
  EXPECT_EQ(r.residuals.size() + r.rejected.size(), scene.train.size());

  const HandEyeResult cl = SolveClosedLoop(scene.train);
  ASSERT_TRUE(cl.usable()) << cl.message;
  ASSERT_FALSE(cl.fixed_point->screening.empty());
  for (const ScreeningIteration& it : cl.fixed_point->screening) {
    EXPECT_EQ(it.rule, ScreeningRule::kChiSquare);
    EXPECT_EQ(it.samples.size(), scene.train.size());
    for (const ScreeningSample& ss : it.samples) {
      EXPECT_EQ(ss.dof, 3);
      EXPECT_GT(ss.threshold, 16.0);  // chi2_3 at 1e-3: 16.27
      EXPECT_LT(ss.threshold, 16.5);
    }
  }
  EXPECT_EQ(cl.residuals.size() + cl.rejected.size(), scene.train.size());
}

// STYLE.md section 6: the error follows the noise. 40 outlier-free trials at the default noise and
// at twice it (same views: the noise is drawn for a zero sigma too, so one seed gives the same
// scene scaled). Measured (2026-12-13, this seed): ratio 2.0 in rotation and translation.
TEST(ClosedLoop, ErrorScalesWithNoise) {
  const std::uint64_t seed = test::TestSeed();
  double err[2][2] = {{0, 0}, {0, 0}};
  for (int level = 0; level < 2; ++level) {
    std::mt19937_64 rng(seed);
    for (int t = 0; t < 40; ++t) {
      sim::Yang2025Options o;
      o.test_samples = 0;
      o.outlier_count = 0;
      o.depth_noise_fraction *= (1 + level);
      o.pixel_sigma_px *= (1 + level);
      const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
      SolverOptions so;
      so.fixed_point->depth_sigma_at_1m_m *= (1 + level);
      so.fixed_point->pixel_sigma_px *= (1 + level);
      const HandEyeResult r = SolveClosedLoop(scene.train, so);
      ASSERT_TRUE(r.usable()) << r.message;
      err[level][0] += RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam);
      err[level][1] += TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam);
    }
  }
  EXPECT_GT(err[1][0] / err[0][0], 1.5);
  EXPECT_LT(err[1][0] / err[0][0], 2.5);
  EXPECT_GT(err[1][1] / err[0][1], 1.5);
  EXPECT_LT(err[1][1] / err[0][1], 2.5);
  RecordProperty("rotation_ratio", std::to_string(err[1][0] / err[0][0]));
  RecordProperty("translation_ratio", std::to_string(err[1][1] / err[0][1]));
}

// Reference values: the root of the regularised upper incomplete gamma Q(dof/2, x/2) = p at 30
// digits (mpmath 1.3, gammainc(dof / 2, x / 2, inf, regularized=True) - p, findroot).
TEST(FixedPointMath, ChiSquareQuantileMatchesTables) {
  EXPECT_NEAR(ChiSquareQuantile(3, 1e-3), 16.2662361962381, 1e-10);
  EXPECT_NEAR(ChiSquareQuantile(1, 0.05), 3.84145882069413, 1e-10);
  EXPECT_NEAR(ChiSquareQuantile(10, 0.01), 23.2092511589544, 1e-10);
  EXPECT_NEAR(ChiSquareQuantile(264, 1e-3), 340.740137448158, 1e-9);
}

TEST(FixedPointMath, NoiseModelGrowsWithRangeSquared) {
  FixedPointOptions o;
  const Eigen::Matrix3d near = PointCovarianceInCam(Eigen::Vector3d(0, 0, 0.5), o);
  const Eigen::Matrix3d far = PointCovarianceInCam(Eigen::Vector3d(0, 0, 1.0), o);
  EXPECT_NEAR(std::sqrt(near(2, 2)), 0.0025, 1e-8);  // 0.5 % of 0.5 m
  EXPECT_NEAR(std::sqrt(far(2, 2)), 0.01, 1e-8);
  EXPECT_NEAR(std::sqrt(near(0, 0)), 0.3 * 0.5 / 650.0, 1e-8);
}

}  // namespace
}  // namespace handeye
