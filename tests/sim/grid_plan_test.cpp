// Seed 002 motion plan (lib/sim/grid_plan.h) and the jia2024 scenario (lib/sim/jia2024.h).
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "handeye/sim/grid_plan.h"
#include "handeye/sim/jia2024.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

GridPlanOptions Start() {
  GridPlanOptions o;
  o.base_from_flange_start = MakePose(ExpSO3(Eigen::Vector3d(0.1, -2.9, 0.2)), Eigen::Vector3d(0.4, 0.1, 0.5));
  o.step_x_m = 0.01;
  o.step_y_m = 0.02;
  o.step_z_m = 0.03;
  return o;
}

TEST(GridPlan, TranslationsAreAlongTheFlangeAxesOnAGrid) {
  const GridPlan plan = MakeGridPlan(Start());
  ASSERT_EQ(plan.poses.size(), 27u + 6u);  // (2n+1)^3 grid + 2 rotations x 3 axes, no estimate
  const Pose& start = plan.poses[0].base_from_flange;
  std::set<std::string> ids;
  for (const PlannedPose& p : plan.poses) {
    ids.insert(p.id);
    const Pose d = start.inverse() * p.base_from_flange;
    if (p.role == GridRole::kTranslation) {
      EXPECT_LT(RotationDistanceRad(d.linear(), Eigen::Matrix3d::Identity()), 1e-12) << p.id;
      // Each offset is an integer multiple of its axis step.
      const Eigen::Vector3d steps(0.01, 0.02, 0.03);
      for (int k = 0; k < 3; ++k) {
        const double m = d.translation()(k) / steps(k);
        EXPECT_NEAR(m, std::round(m), 1e-9) << p.id;
        EXPECT_LE(std::abs(m), 1.0 + 1e-9) << p.id;
      }
    } else {
      ASSERT_EQ(p.role, GridRole::kRotation);
      EXPECT_LT(d.translation().norm(), 1e-12) << p.id;  // about the flange origin
      const Eigen::Vector3d w = LogSO3(d.linear());
      EXPECT_NEAR(w.norm(), 10.0 * kDeg, 1e-12) << p.id;
      EXPECT_NEAR(std::abs(w.normalized()(p.group)), 1.0, 1e-12) << p.id;  // about flange X/Y/Z
    }
  }
  EXPECT_EQ(ids.size(), plan.poses.size());
}

TEST(GridPlan, CompensationTurnsAboutTheEstimatedCamera) {
  GridPlanOptions o = Start();
  const Pose estimate = MakePose(ExpSO3(Eigen::Vector3d(0.0, 0.1, -1.6)), Eigen::Vector3d(0.01, -0.17, 0.007));
  o.estimate = estimate;
  const GridPlan plan = MakeGridPlan(o);
  int comp = 0;
  const Eigen::Vector3d centre = plan.poses[0].base_from_flange * estimate.translation();
  for (const PlannedPose& p : plan.poses) {
    if (p.role != GridRole::kCompensation) continue;
    ++comp;
    EXPECT_LT((p.base_from_flange * estimate.translation() - centre).norm(), 1e-12) << p.id;
  }
  EXPECT_EQ(comp, 5);  // the reference and four rotations
  // Labels: the start pose leads the grid and each rotation group.
  const std::vector<GridLabel> labels = plan.Labels();
  EXPECT_EQ(labels[0].id, "1");
  EXPECT_EQ(labels[1].id, "1");
  EXPECT_EQ(labels[1].role, GridRole::kRotation);
}

TEST(GridPlan, FlagsPosesThatLoseTheBoard) {
  std::mt19937_64 rng(test::TestSeed());
  const Jia2024Options jo;
  const Jia2024Scene scene = SynthesizeJia2024(jo, rng);
  EXPECT_EQ(scene.plan.FlaggedCount(), 0);
  EXPECT_EQ(scene.grid.size(), scene.plan.poses.size());
  // The same start with 30-deg rotations: the camera 0.35 m away swings the board out of view.
  GridPlanOptions o = jo.plan;
  o.base_from_flange_start = scene.plan.poses[0].base_from_flange;
  o.beta_deg = 30.0;
  o.rotation_steps = 1;
  o.view = GridViewCheck{jo.flange_from_cam, jo.base_from_target, jo.camera, jo.board, 10.0};
  const GridPlan wide = MakeGridPlan(o);
  EXPECT_GT(wide.FlaggedCount(), 0);
  for (const PlannedPose& p : wide.poses)
    if (p.role == GridRole::kTranslation) {
      EXPECT_TRUE(p.in_view) << p.id << " " << p.min_margin_px;
    }
}

TEST(GridPlan, InvalidOptionsNameTheOption) {
  GridPlanOptions o = Start();
  o.beta_deg = 0.0;
  try {
    MakeGridPlan(o);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("beta_deg"), std::string::npos) << e.what();
  }
  o = Start();
  o.step_y_m = -1;
  EXPECT_THROW(MakeGridPlan(o), std::runtime_error);
}

TEST(Jia2024Scenario, ChainsCloseAndTheSeedReproduces) {
  std::mt19937_64 a(test::TestSeed()), b(test::TestSeed());
  const Jia2024Scene s1 = SynthesizeJia2024(Jia2024Options{}, a);
  const Jia2024Scene s2 = SynthesizeJia2024(Jia2024Options{}, b);
  ASSERT_EQ(s1.grid.size(), s2.grid.size());
  EXPECT_EQ(s1.touch.size(), 50u);
  for (std::size_t i = 0; i < s1.grid.size(); ++i) {
    EXPECT_TRUE(test::IsNearPose(s1.grid[i].cam_from_target, s2.grid[i].cam_from_target, 0, 0));
    // The true chain closes exactly; the reported robot pose differs by the robot's error.
    const Pose chain = s1.grid[i].base_from_flange_true * s1.flange_from_cam * s1.grid[i].cam_from_target_true;
    EXPECT_TRUE(test::IsNearPose(chain, s1.base_from_target, 1e-12, 1e-12));
    EXPECT_GT(TranslationDistanceM(s1.grid[i].base_from_flange, s1.grid[i].base_from_flange_true), 0.0);
  }
}

}  // namespace
}  // namespace handeye::sim
