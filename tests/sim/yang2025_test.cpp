// The seed 000 scenario: exact ground truth, the stated noise model (depth sigma growing with the
// range squared, pixel noise through the deprojection), outliers of the stated size in training
// samples only, views from the five stations, determinism, and invalid options.
#include "handeye/sim/yang2025.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "handeye/sim/random.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Synthesises the scenario with every corner as a fixed point and no outliers, and calls
// visit(measured, true) for each training point's position in the camera frame.
template <typename Visit>
Yang2025Scene ForEachTrainingPoint(Yang2025Options o, Visit visit) {
  std::mt19937_64 rng(test::TestSeed());
  o.point_ids = AllCornerIds(o.board);
  o.outlier_count = 0;
  Yang2025Scene scene = SynthesizeYang2025(o, rng);
  for (std::size_t i = 0; i < scene.train.size(); ++i)
    for (std::size_t k = 0; k < scene.train[i].points.size(); ++k)
      visit(scene.train[i].points[k].p_in_cam, scene.train_true[i].points[k].p_in_cam);
  return scene;
}

TEST(Yang2025Scenario, GroundTruthIsExact) {
  std::mt19937_64 rng(test::TestSeed());
  Yang2025Options o;
  o.point_ids = AllCornerIds(o.board);
  const Yang2025Scene scene = SynthesizeYang2025(o, rng);
  ASSERT_EQ(scene.train.size(), 20u);
  ASSERT_EQ(scene.test.size(), 20u);
  ASSERT_EQ(scene.points_in_base.size(), 88u);
  EXPECT_EQ(scene.train[0].id, "1");
  EXPECT_EQ(scene.test[0].id, "t1");
  for (const auto* set : {&scene.train_true, &scene.test_true}) {
    for (const FixedPointSample& s : *set) {
      ASSERT_EQ(s.points.size(), 88u);
      for (std::size_t k = 0; k < s.points.size(); ++k) {
        EXPECT_EQ(s.points[k].point_id, scene.points_in_base[k].first);
        EXPECT_LT((s.base_from_flange * (scene.flange_from_cam * s.points[k].p_in_cam) -
                   scene.points_in_base[k].second)
                      .norm(),
                  1e-12)
            << s.id;
      }
      ASSERT_TRUE(s.cam_from_target.has_value());
      EXPECT_TRUE(test::IsNearPose(s.base_from_flange * scene.flange_from_cam * *s.cam_from_target,
                                   scene.base_from_target, 1e-12, 1e-12));
      for (const Eigen::Vector3d& c : o.board.CornersInTarget()) {
        const Eigen::Vector2d uv = o.camera.Project(*s.cam_from_target * c);
        EXPECT_GE(uv.x(), o.border_px);
        EXPECT_LE(uv.x(), o.camera.width_px - 1 - o.border_px);
        EXPECT_GE(uv.y(), o.border_px);
        EXPECT_LE(uv.y(), o.camera.height_px - 1 - o.border_px);
      }
    }
  }
  // The measured samples share the robot poses of the true ones.
  for (std::size_t i = 0; i < scene.train.size(); ++i)
    EXPECT_TRUE(
        scene.train[i].base_from_flange.isApprox(scene.train_true[i].base_from_flange, 0.0));
}

TEST(Yang2025Scenario, ViewsComeFromOverheadAndTheFourSides) {
  std::mt19937_64 rng(test::TestSeed());
  const Yang2025Scene scene = SynthesizeYang2025({}, rng);
  const Yang2025Options& o = scene.options;
  for (std::size_t i = 0; i < scene.train_true.size(); ++i) {
    const Pose base_from_cam = scene.train_true[i].base_from_flange * scene.flange_from_cam;
    const Eigen::Vector3d axis = base_from_cam.linear().col(2);  // optical axis in base
    const double tilt_deg = std::acos(std::min(1.0, -axis.z())) * kRadToDeg;
    if (i % 5 == 0) {
      EXPECT_LE(tilt_deg, o.overhead_max_tilt_deg + 1e-9) << i;
    } else {
      EXPECT_GE(tilt_deg, o.side_min_tilt_deg - 1e-9) << i;
      EXPECT_LE(tilt_deg, o.side_max_tilt_deg + 1e-9) << i;
      // The camera sits east (1), south (2), west (3) or north (4) of the board: it looks the other
      // way.
      const double azimuth_deg = std::atan2(-axis.y(), -axis.x()) * kRadToDeg;
      const double expected[5] = {0.0, 0.0, -90.0, 180.0, 90.0};
      double diff = std::fmod(azimuth_deg - expected[i % 5] + 540.0, 360.0) - 180.0;
      EXPECT_LE(std::abs(diff), o.azimuth_jitter_deg + 1e-6) << i;
    }
    const double distance =
        (base_from_cam.translation() - scene.base_from_target * o.board.Centre()).norm();
    EXPECT_GT(distance, 0.25);
    EXPECT_LT(distance, 0.56);
  }
}

TEST(Yang2025Scenario, DepthNoiseGrowsWithTheRangeSquared) {
  Yang2025Options o;
  o.pixel_sigma_px = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  ForEachTrainingPoint(o, [&](const Eigen::Vector3d& meas, const Eigen::Vector3d& truth) {
    const double sigma = o.depth_noise_fraction * truth.z() * truth.z() / 0.5;
    const double u = (meas.z() - truth.z()) / sigma;
    sum_sq += u * u;
    ++n;
    // The lateral components follow the depth along the ray (eq. 2 with the true pixel).
    EXPECT_LT((meas - truth * (meas.z() / truth.z())).norm(), 1e-12);
  });
  // 1760 normalised errors: the sample variance is 1 +- 3.4 % (1 sigma).
  EXPECT_NEAR(sum_sq / n, 1.0, 0.12);
  EXPECT_NEAR(o.depth_noise_fraction * 0.5 * 0.5 / 0.5, 0.0025, 1e-15);  // 2.5 mm at 0.5 m
}

TEST(Yang2025Scenario, PixelNoiseEntersThroughTheDeprojection) {
  Yang2025Options o;
  o.depth_noise_fraction = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  const Yang2025Scene scene =
      ForEachTrainingPoint(o, [&](const Eigen::Vector3d& meas, const Eigen::Vector3d& truth) {
        EXPECT_EQ(meas.z(), truth.z());
        const double du = (meas.x() - truth.x()) * o.camera.fx_px / truth.z();
        const double dv = (meas.y() - truth.y()) * o.camera.fy_px / truth.z();
        sum_sq += du * du + dv * dv;
        n += 2;
      });
  EXPECT_NEAR(std::sqrt(sum_sq / n), o.pixel_sigma_px, 0.03);
  // The target pose of a first-order PnP on 88 corners at 0.3 px is good to a few hundredths of a
  // degree and a fraction of a millimetre.
  for (std::size_t i = 0; i < scene.train.size(); ++i)
    EXPECT_TRUE(test::IsNearPose(*scene.train[i].cam_from_target,
                                 *scene.train_true[i].cam_from_target, 0.2 / kRadToDeg, 0.002));
}

TEST(Yang2025Scenario, OutliersHaveTheStatedSizeAndOnlyInTraining) {
  std::mt19937_64 rng(test::TestSeed());
  Yang2025Options o;
  o.point_ids = {0, 10, 87};
  o.depth_noise_fraction = 0.0;
  o.pixel_sigma_px = 0.0;
  o.outlier_count = 3;
  const Yang2025Scene scene = SynthesizeYang2025(o, rng);
  ASSERT_EQ(scene.outlier_ids.size(), 3u);
  const std::set<std::string> outliers(scene.outlier_ids.begin(), scene.outlier_ids.end());
  EXPECT_EQ(outliers.size(), 3u);
  for (std::size_t i = 0; i < scene.train.size(); ++i) {
    const Eigen::Vector3d e0 =
        scene.train[i].points[0].p_in_cam - scene.train_true[i].points[0].p_in_cam;
    for (std::size_t k = 1; k < 3; ++k)  // the same error on every point of the sample
      EXPECT_LT(
          (scene.train[i].points[k].p_in_cam - scene.train_true[i].points[k].p_in_cam - e0).norm(),
          1e-12);
    if (outliers.count(scene.train[i].id)) {
      EXPECT_GE(e0.norm(), o.outlier_min_m - 1e-12);
      EXPECT_LE(e0.norm(), o.outlier_max_m + 1e-12);
    } else {
      EXPECT_LT(e0.norm(), 1e-15) << scene.train[i].id;  // deprojection rounding only
    }
  }
  for (std::size_t i = 0; i < scene.test.size(); ++i)
    EXPECT_LT((scene.test[i].points[0].p_in_cam - scene.test_true[i].points[0].p_in_cam).norm(),
              1e-15);
}

// OutlierScope::kOnePoint: the error of the stated size on exactly one point of each outlier
// sample, every other point (of every sample) good, and outlier_points naming that point. The
// draws before the outliers are the default scope's, so the views and the noise are the same.
TEST(Yang2025Scenario, OnePointOutliersMoveOnePointOfTheSample) {
  Yang2025Options o;
  o.point_ids = AllCornerIds(o.board);
  o.depth_noise_fraction = 0.0;
  o.pixel_sigma_px = 0.0;
  o.outlier_count = 3;
  o.outlier_scope = OutlierScope::kOnePoint;
  std::mt19937_64 rng(test::TestSeed()), rng_sample(test::TestSeed());
  const Yang2025Scene scene = SynthesizeYang2025(o, rng);
  o.outlier_scope = OutlierScope::kSample;
  const Yang2025Scene whole = SynthesizeYang2025(o, rng_sample);
  ASSERT_EQ(scene.train_true.size(), whole.train_true.size());
  for (std::size_t i = 0; i < scene.train_true.size(); ++i)
    EXPECT_EQ(scene.train_true[i].points.back().p_in_cam, whole.train_true[i].points.back().p_in_cam);
  ASSERT_EQ(scene.outlier_ids.size(), 3u);
  ASSERT_EQ(scene.outlier_points.size(), 3u);
  EXPECT_EQ(whole.outlier_points.size(), 3u * o.point_ids.size());
  const std::set<std::pair<std::string, int>> bad(scene.outlier_points.begin(),
                                                  scene.outlier_points.end());
  std::set<std::string> samples_hit;
  for (std::size_t i = 0; i < scene.train.size(); ++i)
    for (std::size_t k = 0; k < scene.train[i].points.size(); ++k) {
      const PointObservation& p = scene.train[i].points[k];
      const double e = (p.p_in_cam - scene.train_true[i].points[k].p_in_cam).norm();
      if (bad.count({scene.train[i].id, p.point_id})) {
        samples_hit.insert(scene.train[i].id);
        EXPECT_GE(e, o.outlier_min_m - 1e-12);
        EXPECT_LE(e, o.outlier_max_m + 1e-12);
      } else {
        EXPECT_LT(e, 1e-15) << scene.train[i].id << " point " << p.point_id;
      }
    }
  EXPECT_EQ(samples_hit, std::set<std::string>(scene.outlier_ids.begin(), scene.outlier_ids.end()));
}

TEST(Yang2025Scenario, SameSeedSameScene) {
  const std::uint64_t seed = test::TestSeed();
  std::mt19937_64 a(seed), b(seed);
  const Yang2025Scene x = SynthesizeYang2025({}, a);
  const Yang2025Scene y = SynthesizeYang2025({}, b);
  ASSERT_EQ(x.train.size(), y.train.size());
  for (std::size_t i = 0; i < x.train.size(); ++i)
    EXPECT_EQ(x.train[i].points[0].p_in_cam, y.train[i].points[0].p_in_cam);
  EXPECT_EQ(x.outlier_ids, y.outlier_ids);
}

TEST(Yang2025Scenario, AimOffsetsAreDrawnInAFixedOrder) {
  // The first two draws of the generator are the aim offset of the first view, y then x. They
  // used to sit in one unsequenced expression, which gcc and clang evaluate in opposite orders:
  // the same seed gave another scene under clang (the x and y offsets swapped in every view).
  // The first view is accepted at the first attempt here (overhead, no roll, no border), so the
  // optical axis of sample 1 must meet the board plane at centre + (x, y) exactly.
  Yang2025Options o;
  o.border_px = 0;
  o.max_roll_deg = 0;
  o.outlier_count = 0;
  const std::uint64_t seed = test::TestSeed();
  std::mt19937_64 draws(seed), rng(seed);
  const double y = UniformReal(draws, -o.max_aim_offset_m, o.max_aim_offset_m);
  const double x = UniformReal(draws, -o.max_aim_offset_m, o.max_aim_offset_m);
  const Yang2025Scene scene = SynthesizeYang2025(o, rng);
  const Pose target_from_cam = scene.train_true.front().cam_from_target->inverse();
  const Eigen::Vector3d c = target_from_cam.translation(), d = target_from_cam.linear().col(2);
  const Eigen::Vector3d hit = c - (c.z() / d.z()) * d;
  EXPECT_NEAR(hit.x() - o.board.Centre().x(), x, 1e-12);
  EXPECT_NEAR(hit.y() - o.board.Centre().y(), y, 1e-12);
  EXPECT_GT(std::abs(x - y), 1e-3);  // the two orders differ: the check can fail
}

TEST(Yang2025Scenario, InvalidOptionsThrowNamingTheOption) {
  std::mt19937_64 rng(test::TestSeed());
  auto expect_throw = [&](Yang2025Options o, const std::string& text) {
    try {
      SynthesizeYang2025(o, rng);
      ADD_FAILURE() << "no throw for " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  Yang2025Options o;
  o.outlier_count = 21;
  expect_throw(o, "outlier_count");
  o = {};
  o.point_ids = {88};
  expect_throw(o, "point id 88");
  o = {};
  o.point_ids = {};
  expect_throw(o, "point_ids");
  o = {};
  o.depth_noise_fraction = -1.0;
  expect_throw(o, "depth_noise_fraction");
  o = {};
  o.camera.distortion[0] = 0.1;
  expect_throw(o, "distortion");
  o = {};
  o.border_px = 361.0;  // more than half the image height: no corner can be inside
  o.max_attempts_per_sample = 50;
  expect_throw(o, "no view");
}

}  // namespace
}  // namespace handeye::sim
