// The pose planner (planner.h) on simulated recordings, both setups: what it proposes lies in the
// recorded workspace (checked here by a distance-to-hull computation of its own, not the planner's
// half-spaces) with the target in view (the board projected here at the estimate); the 1-sigma it
// predicts after each addition is the model's 1-sigma of the recorded stations plus the planned
// ones computed directly (no Woodbury update); at the recorded stations the model gives the
// method's reported 1-sigma; an unobservable recording becomes observable; the tolerance count is
// where the path crosses the tolerance.
#include "handeye/evaluation/planner.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "handeye/sim/corners.h"
#include "handeye/sim/scene.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/reprojection.h"
#include "handeye/test/seed.h"

namespace handeye::evaluation {
namespace {

struct Recording {
  sim::Scene scene;
  CornerDataset data;
  HandEyeResult result;
  PlanModel model;
  std::vector<PlanStation> stations;
  std::vector<Pose> reachable;
};

Recording MakeRecording(Setup setup, int samples, bool robot_noise, std::mt19937_64& rng) {
  Recording s;
  sim::SceneOptions o;
  o.setup = setup;
  o.samples = samples;
  s.scene = sim::SynthesizeScene(o, rng);
  sim::NoiseOptions n;
  n.pixel_sigma_px = 0.3;
  if (robot_noise) {
    n.robot_rotation_sigma_deg = 0.03;
    n.robot_translation_sigma_m = 0.0003;
  }
  sim::AddNoise(n, rng, &s.scene);
  s.data = sim::SceneCorners(s.scene);
  SolverOptions solver;
  solver.setup = setup;
  solver.reprojection->robot_noise = robot_noise;
  s.result = SolveReprojection(s.data, solver);
  EXPECT_TRUE(s.result.usable()) << s.result.message;
  s.model = ReprojectionPlanModel(s.result, s.data, *solver.reprojection, &s.stations);
  for (const sim::SimSample& x : s.scene.samples) s.reachable.push_back(x.base_from_flange);
  return s;
}

// Distance from p to the convex hull of `points`: min |sum w_k x_k - p| over w >= 0, sum w = 1,
// by Lawson-Hanson non-negative least squares with the sum as a heavily weighted extra row.
// Independent of the planner's half-space construction.
double DistanceToHull(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  const double big = 1e4;
  Eigen::MatrixXd a(4, n);
  for (int k = 0; k < n; ++k) a.col(k) << points[static_cast<std::size_t>(k)], big;
  Eigen::Vector4d b;
  b << p, big;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  std::vector<bool> active(static_cast<std::size_t>(n), false);  // true: in the passive (free) set
  for (int outer = 0; outer < 10 * n; ++outer) {
    const Eigen::VectorXd g = a.transpose() * (b - a * w);
    int best = -1;
    for (int k = 0; k < n; ++k)
      if (!active[static_cast<std::size_t>(k)] && g(k) > 1e-12 && (best < 0 || g(k) > g(best))) best = k;
    if (best < 0) break;
    active[static_cast<std::size_t>(best)] = true;
    for (int inner = 0; inner < 10 * n; ++inner) {
      std::vector<int> free;
      for (int k = 0; k < n; ++k)
        if (active[static_cast<std::size_t>(k)]) free.push_back(k);
      Eigen::MatrixXd af(4, static_cast<Eigen::Index>(free.size()));
      for (std::size_t c = 0; c < free.size(); ++c) af.col(static_cast<Eigen::Index>(c)) = a.col(free[c]);
      const Eigen::VectorXd z = af.completeOrthogonalDecomposition().solve(b);
      if ((z.array() > 0).all()) {
        w.setZero();
        for (std::size_t c = 0; c < free.size(); ++c) w(free[c]) = z(static_cast<Eigen::Index>(c));
        break;
      }
      double alpha = 1.0;
      for (std::size_t c = 0; c < free.size(); ++c)
        if (z(static_cast<Eigen::Index>(c)) <= 0)
          alpha = std::min(alpha, w(free[c]) / (w(free[c]) - z(static_cast<Eigen::Index>(c))));
      for (std::size_t c = 0; c < free.size(); ++c) {
        w(free[c]) += alpha * (z(static_cast<Eigen::Index>(c)) - w(free[c]));
        if (w(free[c]) <= 1e-15) {
          w(free[c]) = 0.0;
          active[static_cast<std::size_t>(free[c])] = false;
        }
      }
    }
  }
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) x += w(k) / w.sum() * points[static_cast<std::size_t>(k)];
  return (x - p).norm();
}

class PlannerSetups : public ::testing::TestWithParam<Setup> {};

TEST_P(PlannerSetups, PosesAreInTheWorkspaceWithTheBoardInView) {
  std::mt19937_64 rng(test::TestSeed());
  const Recording s = MakeRecording(GetParam(), 8, true, rng);
  PlanOptions o;
  o.next = 5;
  const PlanResult plan = PlanNextPoses(s.model, s.stations, s.reachable, o);
  ASSERT_EQ(plan.poses.size(), 5u);
  EXPECT_GT(plan.candidates, 100);
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Matrix3d> rotations;
  for (const Pose& t : s.reachable) positions.push_back(t.translation());
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Pose& t : s.reachable) sum += t.linear();
  const Eigen::Matrix3d mean = ProjectToSO3(sum);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(10), hi = Eigen::Vector3d::Constant(-10);
  for (const Pose& t : s.reachable) {
    const Eigen::Vector3d w = LogSO3(mean.transpose() * t.linear());
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  const bool in_hand = GetParam() == Setup::kEyeInHand;
  for (const PlannedPose& p : plan.poses) {
    EXPECT_LT(DistanceToHull(p.base_from_flange.translation(), positions), 1e-6);
    const Eigen::Vector3d w = LogSO3(mean.transpose() * p.base_from_flange.linear());
    EXPECT_TRUE(((w.array() >= lo.array() - 1e-9) && (w.array() <= hi.array() + 1e-9)).all()) << w.transpose();
    // The board at the estimate: every corner at least 10 px inside the image.
    const Pose cam_from_target = in_hand ? s.model.hand_from_cam.inverse() * p.base_from_flange.inverse() * s.model.world_from_target
                                         : s.model.hand_from_cam.inverse() * p.base_from_flange * s.model.world_from_target;
    for (const Eigen::Vector3d& q : s.model.points_in_target) {
      const Eigen::Vector3d c = cam_from_target * q;
      ASSERT_GT(c.z(), 0.0);
      const Eigen::Vector2d u = s.model.camera.Project(c);
      EXPECT_GE(std::min({u.x(), u.y(), s.model.camera.width_px - 1.0 - u.x(), s.model.camera.height_px - 1.0 - u.y()}), 10.0 - 1e-9);
    }
    EXPECT_GE(p.min_margin_px, 10.0);
  }
}

// The local search around each choice only replaces it by a pose that scores better: the first
// pose (the same pool and the same start for both) leaves a lower A-criterion, the sum of the
// variances relative to the current ones, than the pool's best alone.
TEST_P(PlannerSetups, RefinementLowersTheCriterionOfTheFirstPose) {
  std::mt19937_64 rng(test::TestSeed());
  const Recording s = MakeRecording(GetParam(), 6, true, rng);
  PlanOptions o;
  o.next = 1;
  o.refine = 0;
  const PlanResult pool = PlanNextPoses(s.model, s.stations, s.reachable, o);
  o.refine = 150;
  const PlanResult refined = PlanNextPoses(s.model, s.stations, s.reachable, o);
  ASSERT_EQ(pool.poses.size(), 1u);
  ASSERT_EQ(refined.poses.size(), 1u);
  auto criterion = [&](const PlanSigma& a) {
    return std::pow(a.rotation_deg / pool.now.rotation_deg, 2) + std::pow(a.translation_m / pool.now.translation_m, 2);
  };
  EXPECT_LT(criterion(refined.poses[0].after), criterion(pool.poses[0].after) * (1.0 - 1e-3));
  std::cout << "first pose, A-criterion relative to now: pool " << criterion(pool.poses[0].after) << ", refined "
            << criterion(refined.poses[0].after) << "\n";
}

TEST_P(PlannerSetups, PredictedSigmaIsTheModelAtTheStationsPlusThePlannedOnes) {
  std::mt19937_64 rng(test::TestSeed());
  const Recording s = MakeRecording(GetParam(), 6, true, rng);
  PlanOptions o;
  o.next = 4;
  const PlanResult plan = PlanNextPoses(s.model, s.stations, s.reachable, o);
  ASSERT_EQ(plan.poses.size(), 4u);
  std::vector<PlanStation> stations = s.stations;
  double previous_rot = plan.now.rotation_deg, previous_trans = plan.now.translation_m;
  for (const PlannedPose& p : plan.poses) {
    stations.push_back({p.base_from_flange, {}});
    const PlanSigma direct = PredictedSigma(s.model, stations);
    ASSERT_TRUE(direct.observable);
    EXPECT_NEAR(p.after.rotation_deg / direct.rotation_deg, 1.0, 1e-6);
    EXPECT_NEAR(p.after.translation_m / direct.translation_m, 1.0, 1e-6);
    // Information only grows: neither 1-sigma increases.
    EXPECT_LE(p.after.rotation_deg, previous_rot * (1 + 1e-9));
    EXPECT_LE(p.after.translation_m, previous_trans * (1 + 1e-9));
    previous_rot = p.after.rotation_deg;
    previous_trans = p.after.translation_m;
  }
}

// The model at the recorded stations is the method's own covariance: the same Fisher information
// at the same estimate and noise levels (the method evaluates it at its corrected robot poses, so
// not to the last digit).
TEST_P(PlannerSetups, ModelAtTheRecordedStationsGivesTheMethodsSigma) {
  std::mt19937_64 rng(test::TestSeed());
  for (bool robot : {false, true}) {
    SCOPED_TRACE(robot ? "robot noise modelled" : "exact robot poses");
    const Recording s = MakeRecording(GetParam(), 12, robot, rng);
    const PlanSigma now = PredictedSigma(s.model, s.stations);
    ASSERT_TRUE(now.observable);
    EXPECT_NEAR(now.rotation_deg / s.result.uncertainty.rotation_sigma_deg, 1.0, robot ? 0.05 : 1e-3);
    EXPECT_NEAR(now.translation_m / s.result.uncertainty.translation_sigma_m, 1.0, robot ? 0.05 : 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(BothSetups, PlannerSetups, ::testing::Values(Setup::kEyeInHand, Setup::kEyeToHand),
                         [](const auto& info) { return info.param == Setup::kEyeInHand ? "EyeInHand" : "EyeToHand"; });

TEST(Planner, ToleranceCountIsWhereThePathCrossesIt) {
  std::mt19937_64 rng(test::TestSeed());
  const Recording s = MakeRecording(Setup::kEyeInHand, 6, true, rng);
  PlanOptions o;
  o.next = 2;
  const PlanSigma now = PredictedSigma(s.model, s.stations);
  o.tolerance_rotation_deg = 0.6 * now.rotation_deg;
  o.tolerance_translation_m = 0.6 * now.translation_m;
  const PlanResult plan = PlanNextPoses(s.model, s.stations, s.reachable, o);
  ASSERT_TRUE(plan.poses_to_meet_tolerance);
  const int n = *plan.poses_to_meet_tolerance;
  ASSERT_EQ(static_cast<int>(plan.tolerance_path.size()), n);
  EXPECT_GE(n, 1);
  const PlanSigma& last = plan.tolerance_path.back();
  EXPECT_LE(last.rotation_deg, *o.tolerance_rotation_deg);
  EXPECT_LE(last.translation_m, *o.tolerance_translation_m);
  if (n > 1) {
    const PlanSigma& before = plan.tolerance_path[static_cast<std::size_t>(n - 2)];
    EXPECT_TRUE(before.rotation_deg > *o.tolerance_rotation_deg || before.translation_m > *o.tolerance_translation_m);
  }
  // The first poses of the path are the planned ones.
  for (std::size_t k = 0; k < plan.poses.size() && k < plan.tolerance_path.size(); ++k)
    EXPECT_EQ(plan.poses[k].after.rotation_deg, plan.tolerance_path[k].rotation_deg);
  // Already met: 0 poses.
  o.tolerance_rotation_deg = 2.0 * now.rotation_deg;
  o.tolerance_translation_m = 2.0 * now.translation_m;
  EXPECT_EQ(PlanNextPoses(s.model, s.stations, s.reachable, o).poses_to_meet_tolerance.value_or(-1), 0);
  // Out of reach within the limit: unset.
  o.tolerance_rotation_deg = 1e-6;
  o.max_poses_for_tolerance = 3;
  EXPECT_FALSE(PlanNextPoses(s.model, s.stations, s.reachable, o).poses_to_meet_tolerance);
}

// Three recorded stations rotating about one axis leave the translation along it unobservable
// (Tsai-Lenz); the plan reports that and its first pose makes X observable.
TEST(Planner, UnobservableRecordingIsReportedAndTheFirstPoseFixesIt) {
  std::mt19937_64 rng(test::TestSeed());
  Recording s = MakeRecording(Setup::kEyeInHand, 10, false, rng);
  // Keep the model (estimate from all 10); the recording: 3 stations, same rotation axis.
  const sim::Scene single = sim::SynthesizeSingleAxisScene(s.scene.options, Eigen::Vector3d(0.2, 0.1, 1.0), rng);
  std::vector<PlanStation> stations;
  for (int k = 0; k < 3; ++k) stations.push_back({single.samples[static_cast<std::size_t>(k)].base_from_flange_true, {}});
  // Shifting X by l * axis (flange frame) and W by l * R_i axis (the same world vector for every
  // station) leaves every view unchanged.
  EXPECT_FALSE(PredictedSigma(s.model, stations).observable);
  PlanOptions o;
  o.next = 1;
  const PlanResult plan = PlanNextPoses(s.model, stations, s.reachable, o);
  EXPECT_FALSE(plan.now.observable);
  ASSERT_EQ(plan.poses.size(), 1u);
  EXPECT_TRUE(plan.poses[0].after.observable);
}

TEST(Planner, BoxAndBadOptions) {
  std::mt19937_64 rng(test::TestSeed());
  const Recording s = MakeRecording(Setup::kEyeInHand, 8, false, rng);
  PlanOptions o;
  o.next = 3;
  PositionBox box;
  box.min = box.max = s.reachable.front().translation();
  box.min.array() -= 0.05;
  box.max.array() += 0.05;
  o.box = box;
  const PlanResult plan = PlanNextPoses(s.model, s.stations, s.reachable, o);
  for (const PlannedPose& p : plan.poses) {
    EXPECT_TRUE((p.base_from_flange.translation().array() >= box.min.array() - 1e-9).all());
    EXPECT_TRUE((p.base_from_flange.translation().array() <= box.max.array() + 1e-9).all());
  }
  // A box far from the target: nothing in view; the message says what rejected the draws.
  box.min = Eigen::Vector3d(10, 10, 10);
  box.max = Eigen::Vector3d(10.1, 10.1, 10.1);
  o.box = box;
  o.max_draws = 3000;
  try {
    PlanNextPoses(s.model, s.stations, s.reachable, o);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no candidate pose passed the checks"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of view"), std::string::npos) << e.what();
  }
  o.box.reset();
  o.next = -1;
  EXPECT_THROW(PlanNextPoses(s.model, s.stations, s.reachable, o), std::invalid_argument);
}

// Fixed points (closed-loop on the board corners in the camera frame): the model reproduces the
// method's 1-sigma at the recorded samples (its scale is set so), and the plan proposes poses.
TEST(Planner, FixedPointModelPlans) {
  std::mt19937_64 rng(test::TestSeed());
  const Recording s = MakeRecording(Setup::kEyeInHand, 12, false, rng);
  std::vector<FixedPointSample> samples;
  std::normal_distribution<double> noise(0.0, 5e-4);
  for (const sim::SimSample& x : s.scene.samples) {
    FixedPointSample f;
    f.id = x.id;
    f.base_from_flange = x.base_from_flange;
    const std::vector<Eigen::Vector3d> corners = s.scene.options.board.CornersInTarget();
    for (std::size_t k = 0; k < corners.size(); k += 5)
      f.points.push_back({static_cast<int>(k), x.cam_from_target_true * corners[k] +
                                                   Eigen::Vector3d(noise(rng), noise(rng), noise(rng))});
    samples.push_back(f);
  }
  SolverOptions solver;
  const HandEyeResult r = SolveClosedLoop(samples, solver);
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_TRUE(r.uncertainty.available) << r.uncertainty.message;
  std::vector<PlanStation> stations;
  const PlanModel m = FixedPointPlanModel(r, samples, solver, s.scene.options.camera, &stations);
  const PlanSigma now = PredictedSigma(m, stations);
  ASSERT_TRUE(now.observable);
  EXPECT_NEAR(std::sqrt(now.rotation_deg * now.translation_m /
                        (r.uncertainty.rotation_sigma_deg * r.uncertainty.translation_sigma_m)),
              1.0, 1e-9);
  PlanOptions o;
  o.next = 3;
  o.candidates = 300;
  const PlanResult plan = PlanNextPoses(m, stations, s.reachable, o);
  ASSERT_EQ(plan.poses.size(), 3u);
  EXPECT_LT(plan.poses.back().after.translation_m, now.translation_m);
}

}  // namespace
}  // namespace handeye::evaluation
