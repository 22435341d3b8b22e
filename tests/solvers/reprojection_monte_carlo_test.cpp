// Monte Carlo on the seed 000 set-up (sim::SynthesizeYang2025: 20 views from five directions,
// D405 colour camera, 11x8-corner board, 0.3 px corner noise; no depth outliers, which do not
// touch the pixels), 200 seeded trials: the reprojection method against the full-board
// reprojection Cramer-Rao bound (the default, robot pose noise estimated, and the variant with the
// robot poses taken as exact), against OpenCV's Park-Martin on the same trials (on the
// first-order PnP poses of the same pixels), and its reported 1-sigma against the empirical
// spread. docs/METHOD_REPROJECTION.md quotes the printed table with this command:
//   build/tests/solvers/test_solvers_reprojection_monte_carlo
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>

#include "handeye/evaluation/crb.h"
#include "handeye/sim/corners.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/baselines.h"
#include "handeye/solvers/reprojection.h"
#include "handeye/test/budget.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr int kFullTrials = 200;
// 20 under the sanitizers (test/budget.h): the instrumented run of 200 takes 27 minutes.
const int kTrials = test::Trials(kFullTrials, 20);

struct Accumulator {
  double rot_sq = 0.0, trans_sq = 0.0;
  int n = 0;
  void Add(double rot_deg_sq, double trans_m_sq) {
    rot_sq += rot_deg_sq;
    trans_sq += trans_m_sq;
    ++n;
  }
  double RotRmsDeg() const { return std::sqrt(rot_sq / n); }
  double TransRmsM() const { return std::sqrt(trans_sq / n); }
};

// Squared rotation error (deg^2, geodesic) and translation error (m^2) of a camera mount.
void AddError(const Pose& estimate, const Pose& truth, Accumulator* acc) {
  const double rot = RotationDistanceRad(estimate, truth) * kRadToDeg;
  const double trans = TranslationDistanceM(estimate, truth);
  acc->Add(rot * rot, trans * trans);
}

// The 6-vector error of a camera mount, (log of the rotation error, translation error), in the
// parameters of its reported covariance.
Eigen::Matrix<double, 6, 1> MountError(const Pose& estimate, const Pose& truth) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = LogSO3(truth.linear().transpose() * estimate.linear());
  e.tail<3>() = estimate.translation() - truth.translation();
  return e;
}

// The fast smoke case of the Monte Carlo below: one scene of the same set-up, every solver and the
// bound once, with bounds that hold for a single trial. The pixel-only variant's reported
// covariance is the Cramer-Rao bound evaluated at its estimate, with the noise estimated from the
// residuals (relative standard error 1 / sqrt(2 dof), 1.2 % for these 3500 dof): its 1-sigma
// within 10 % of the bound. Each error against its own reported covariance: the squared
// Mahalanobis norm of a Gaussian 6-vector is chi-square with 6 dof, below 22.46 with probability
// 0.999.
TEST(ReprojectionMonteCarlo, OneSceneIsWithinItsReportedCovarianceAndItsCovarianceIsTheBound) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options scene_options;
  scene_options.outlier_count = 0;
  scene_options.test_samples = 0;
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(scene_options, rng);
  const CornerDataset data = sim::Yang2025Corners(scene);
  const evaluation::ReprojectionCrb crb = evaluation::ReprojectionCramerRao(
      data, scene.flange_from_cam, scene.base_from_target, scene_options.pixel_sigma_px,
      Setup::kEyeInHand);
  ASSERT_TRUE(crb.ok) << crb.message;
  ASSERT_GT(crb.rotation_rms_deg, 0.0);
  ASSERT_GT(crb.translation_rms_m, 0.0);
  SolverOptions exact;
  exact.reprojection->robot_noise = false;
  for (const SolverOptions& options : {SolverOptions{}, exact}) {
    SCOPED_TRACE(options.reprojection->robot_noise ? "robot noise estimated" : "robot poses exact");
    const HandEyeResult r = SolveReprojection(data, options);
    ASSERT_TRUE(r.usable()) << r.message;
    ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
    const Eigen::Matrix<double, 6, 1> e = MountError(r.flange_from_cam, scene.flange_from_cam);
    EXPECT_LT(e.dot(r.uncertainty.covariance.ldlt().solve(e)), 22.46);
    if (!options.reprojection->robot_noise) {
      EXPECT_NEAR(r.uncertainty.rotation_sigma_deg / crb.rotation_rms_deg, 1.0, 0.1);
      EXPECT_NEAR(r.uncertainty.translation_sigma_m / crb.translation_rms_m, 1.0, 0.1);
    }
  }
  std::vector<PoseSample> poses;
  for (const CornerSample& s : data.samples) poses.push_back({s.id, s.base_from_flange, s.cam_from_target});
  const HandEyeResult p = SolveOpenCv(poses, OpenCvMethod::kPark);
  ASSERT_TRUE(p.usable()) << p.message;
}

TEST(ReprojectionMonteCarlo, ReachesTheFullBoardBoundAndReportsItsSpread) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options scene_options;
  scene_options.outlier_count = 0;
  scene_options.test_samples = 0;
  Accumulator ml, park, bound, reported, ml_exact, reported_exact;
  for (int trial = 0; trial < kTrials; ++trial) {
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025(scene_options, rng);
    const CornerDataset data = sim::Yang2025Corners(scene);
    const evaluation::ReprojectionCrb crb = evaluation::ReprojectionCramerRao(
        data, scene.flange_from_cam, scene.base_from_target, scene_options.pixel_sigma_px,
        Setup::kEyeInHand);
    ASSERT_TRUE(crb.ok) << crb.message;
    bound.Add(crb.rotation_rms_deg * crb.rotation_rms_deg,
              crb.translation_rms_m * crb.translation_rms_m);

    const HandEyeResult r = SolveReprojection(data, {});
    ASSERT_TRUE(r.usable()) << "trial " << trial << ": " << r.message;
    ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
    AddError(r.flange_from_cam, scene.flange_from_cam, &ml);
    reported.Add(r.uncertainty.rotation_sigma_deg * r.uncertainty.rotation_sigma_deg,
                 r.uncertainty.translation_sigma_m * r.uncertainty.translation_sigma_m);

    // The same with the robot poses taken as exact (no robot pose noise in the model), which is
    // the exact likelihood of this simulation.
    SolverOptions exact;
    exact.reprojection->robot_noise = false;
    const HandEyeResult re = SolveReprojection(data, exact);
    ASSERT_TRUE(re.usable()) << "trial " << trial << ": " << re.message;
    ASSERT_TRUE(re.uncertainty.available) << re.uncertainty.message;
    AddError(re.flange_from_cam, scene.flange_from_cam, &ml_exact);
    reported_exact.Add(re.uncertainty.rotation_sigma_deg * re.uncertainty.rotation_sigma_deg,
                       re.uncertainty.translation_sigma_m * re.uncertainty.translation_sigma_m);
    if (trial == 0) std::cout << "trial 0: " << r.uncertainty.message << "\n";

    std::vector<PoseSample> poses;
    for (const CornerSample& s : data.samples)
      poses.push_back({s.id, s.base_from_flange, s.cam_from_target});
    const HandEyeResult p = SolveOpenCv(poses, OpenCvMethod::kPark);
    ASSERT_TRUE(p.usable()) << "trial " << trial << ": " << p.message;
    AddError(p.flange_from_cam, scene.flange_from_cam, &park);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << std::fixed << std::setprecision(4) << "trials " << kTrials << ", " << seconds
            << " s\n"
            << "                     rot RMS deg   trans RMS mm\n"
            << "CRB (full board)     " << bound.RotRmsDeg() << "        " << 1e3 * bound.TransRmsM() << "\n"
            << "reprojection         " << ml.RotRmsDeg() << "        " << 1e3 * ml.TransRmsM() << "\n"
            << "reported 1-sigma     " << reported.RotRmsDeg() << "        " << 1e3 * reported.TransRmsM() << "\n"
            << "exact-robot variant  " << ml_exact.RotRmsDeg() << "        " << 1e3 * ml_exact.TransRmsM() << "\n"
            << "its reported 1-sigma " << reported_exact.RotRmsDeg() << "        " << 1e3 * reported_exact.TransRmsM() << "\n"
            << "park / CRB           " << park.RotRmsDeg() / bound.RotRmsDeg() << "x       " << park.TransRmsM() / bound.TransRmsM() << "x\n"
            << "park / reprojection  " << park.RotRmsDeg() / ml.RotRmsDeg() << "x       " << park.TransRmsM() / ml.TransRmsM() << "x\n"
            << "opencv-park          " << park.RotRmsDeg() << "        " << 1e3 * park.TransRmsM() << "\n";
  RecordProperty("ml_rot_rms_deg", std::to_string(ml.RotRmsDeg()));
  RecordProperty("ml_trans_rms_mm", std::to_string(1e3 * ml.TransRmsM()));
  RecordProperty("crb_rot_rms_deg", std::to_string(bound.RotRmsDeg()));
  RecordProperty("crb_trans_rms_mm", std::to_string(1e3 * bound.TransRmsM()));
  RecordProperty("park_rot_rms_deg", std::to_string(park.RotRmsDeg()));
  RecordProperty("park_trans_rms_mm", std::to_string(1e3 * park.TransRmsM()));

  // Under the sanitizers, 20 trials: every bound below grows by 3 times the growth of the RMS's
  // relative standard error, 3 * (1/sqrt(120) - 1/sqrt(1200)) = 0.19 (test/budget.h); zero here.
  const double slack = test::ExtraSlack(kTrials, kFullTrials, 3);
  // The criteria. The RMS of 200 trials of a 3-dof Gaussian error has a relative standard
  // error of about 1/sqrt(2 * 3 * 200) = 3 %, so an efficient estimator sits at 1.00 +- 0.06 of
  // the bound (2 sigma); 1.2 allows for the non-linearity at 0.3 px and still fails an estimator
  // that wastes information (OpenCV's Park is 3-7x above).
  EXPECT_LE(ml.RotRmsDeg(), (1.2 + slack) * bound.RotRmsDeg());
  EXPECT_LE(ml.TransRmsM(), (1.2 + slack) * bound.TransRmsM());
  // Against OpenCV's Park on the same trials: 3x lower in translation (5.6x in
  // the recorded run). Rotation: 2.8x, and no estimator can do better here, since ours is already
  // at 1.03x the bound and Park is 2.9x the bound (docs/METHOD_REPROJECTION.md says so); the
  // test holds the measured margin (2.5x) so a regression of either method fails it.
  // (With fewer trials, the ratio of two RMS has sqrt(2) times their relative standard error.)
  EXPECT_GE(park.RotRmsDeg(), 2.5 * (1.0 - std::sqrt(2.0) * slack) * ml.RotRmsDeg());
  EXPECT_GE(park.TransRmsM(), 3.0 * (1.0 - std::sqrt(2.0) * slack) * ml.TransRmsM());
  // The reported 1-sigma (sqrt of the trace of the covariance, the expected RMS error) within 25 %
  // of the empirical RMS: the estimate of sigma from 1748 dof varies by 2 %, the empirical RMS by
  // 3 % (above), so 25 % is a test of the covariance formula, not of luck.
  EXPECT_NEAR(reported.RotRmsDeg() / ml.RotRmsDeg(), 1.0, 0.25 + slack);
  EXPECT_NEAR(reported.TransRmsM() / ml.TransRmsM(), 1.0, 0.25 + slack);
  // The exact-robot variant (the plain pixel likelihood) meets the same criteria.
  EXPECT_LE(ml_exact.RotRmsDeg(), (1.2 + slack) * bound.RotRmsDeg());
  EXPECT_LE(ml_exact.TransRmsM(), (1.2 + slack) * bound.TransRmsM());
  EXPECT_NEAR(reported_exact.RotRmsDeg() / ml_exact.RotRmsDeg(), 1.0, 0.25 + slack);
  EXPECT_NEAR(reported_exact.TransRmsM() / ml_exact.TransRmsM(), 1.0, 0.25 + slack);
}

}  // namespace
}  // namespace handeye
