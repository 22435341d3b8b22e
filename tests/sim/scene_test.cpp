#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "handeye/sim/scene.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;

SceneOptions OptionsFor(Setup setup) {
  SceneOptions o;
  o.setup = setup;
  return o;
}

const Setup kSetups[] = {Setup::kEyeInHand, Setup::kEyeToHand};

// Max abs entry of the difference of two poses' matrices.
double MatrixDiff(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

// Relative rotation axes of the robot motions flange_i_from_flange_j over all pairs whose angle
// exceeds min_angle_rad (below that the axis is not defined to the precision we test).
std::vector<Eigen::Vector3d> RelativeAxes(const Scene& scene, double min_angle_rad) {
  std::vector<Eigen::Vector3d> axes;
  for (std::size_t i = 0; i < scene.samples.size(); ++i) {
    for (std::size_t j = i + 1; j < scene.samples.size(); ++j) {
      const Eigen::Matrix3d r = scene.samples[i].base_from_flange_true.linear().transpose() *
                                scene.samples[j].base_from_flange_true.linear();
      const Eigen::Vector3d w = LogSO3(r);
      if (w.norm() > min_angle_rad) axes.push_back(w.normalized());
    }
  }
  return axes;
}

template <typename F>
void ExpectRuntimeErrorMentioning(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected std::runtime_error mentioning \"" << needle << "\"";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message was: " << e.what();
  }
}

TEST(SceneDefaults, MatchTheDocumentedValues) {
  const SceneOptions o;
  EXPECT_EQ(o.setup, Setup::kEyeInHand);
  EXPECT_EQ(o.samples, 20);
  EXPECT_EQ(o.camera.width_px, 640);
  EXPECT_EQ(o.camera.height_px, 480);
  EXPECT_EQ(o.camera.fx_px, 600.0);
  EXPECT_EQ(o.camera.fy_px, 600.0);
  EXPECT_EQ(o.camera.cx_px, 320.0);
  EXPECT_EQ(o.camera.cy_px, 240.0);
  EXPECT_FALSE(o.camera.HasDistortion());
  EXPECT_EQ(o.board.cols, 9);
  EXPECT_EQ(o.board.rows, 6);
  EXPECT_EQ(o.board.square_m, 0.025);
  EXPECT_TRUE(o.flange_from_cam.translation().isApprox(Eigen::Vector3d(0.03, -0.05, 0.04)));
  // Printed face up: the target z axis points down.
  EXPECT_NEAR(o.base_from_target.linear().col(2).z(), -1.0, 1e-12);
  // Fixed camera looks down.
  EXPECT_LT(o.base_from_cam.linear().col(2).z(), -0.9);
}

TEST(SynthesizeScene, ClosedChainHoldsForEverySampleInBothSetups) {
  for (handeye::Setup setup : kSetups) {
    SCOPED_TRACE(ToString(setup));
    std::mt19937_64 rng(test::TestSeed());
    const Scene scene = SynthesizeScene(OptionsFor(setup), rng);
    ASSERT_EQ(scene.samples.size(), 20u);
    for (const SimSample& s : scene.samples) {
      SCOPED_TRACE("sample " + s.id);
      if (setup == Setup::kEyeInHand) {
        const Pose chain = s.base_from_flange_true * scene.flange_from_cam * s.cam_from_target_true;
        ASSERT_LT(MatrixDiff(chain, scene.base_from_target), 1e-12);
        ASSERT_TRUE(test::IsNearPose(chain, scene.base_from_target, 1e-12, 1e-12));
      } else {
        const Pose lhs = scene.base_from_cam * s.cam_from_target_true;
        const Pose rhs = s.base_from_flange_true * scene.flange_from_target;
        ASSERT_LT(MatrixDiff(lhs, rhs), 1e-12);
        ASSERT_TRUE(test::IsNearPose(lhs, rhs, 1e-12, 1e-12));
      }
      ASSERT_TRUE(IsRotation(s.base_from_flange_true.linear(), 1e-12));
      ASSERT_TRUE(IsRotation(s.cam_from_target_true.linear(), 1e-12));
    }
  }
}

TEST(SynthesizeScene, TruthPairMatchesTheSetupAndOtherPairIsIdentity) {
  std::mt19937_64 rng(test::TestSeed());
  const Scene eih = SynthesizeScene(OptionsFor(Setup::kEyeInHand), rng);
  EXPECT_TRUE(test::IsNearPose(HandEyeTruth(eih), DefaultFlangeFromCam(), 0, 0));
  EXPECT_TRUE(eih.base_from_cam.isApprox(Pose::Identity()));
  const Scene eth = SynthesizeScene(OptionsFor(Setup::kEyeToHand), rng);
  EXPECT_TRUE(test::IsNearPose(HandEyeTruth(eth), DefaultBaseFromCam(), 0, 0));
  EXPECT_TRUE(eth.flange_from_cam.isApprox(Pose::Identity()));
}

TEST(SynthesizeScene, IdsAreOneBasedAndMeasuredEqualsTrueBeforeNoise) {
  std::mt19937_64 rng(test::TestSeed());
  const Scene scene = SynthesizeScene(SceneOptions{}, rng);
  for (std::size_t i = 0; i < scene.samples.size(); ++i) {
    const SimSample& s = scene.samples[i];
    EXPECT_EQ(s.id, std::to_string(i + 1));
    EXPECT_EQ(s.base_from_flange.matrix(), s.base_from_flange_true.matrix());
    EXPECT_EQ(s.cam_from_target.matrix(), s.cam_from_target_true.matrix());
    EXPECT_EQ(s.corners_px, s.corners_px_true);
    EXPECT_FALSE(s.outlier);
  }
}

// Checks every view constraint from first principles (not through MeasureView).
void ExpectViewsInsideLimits(const Scene& scene) {
  const SceneOptions& o = scene.options;
  const auto corners = o.board.CornersInTarget();
  for (const SimSample& s : scene.samples) {
    SCOPED_TRACE("sample " + s.id);
    const Pose& c = s.cam_from_target_true;
    const Eigen::Vector3d centre = c * o.board.Centre();
    const double distance = centre.norm();
    EXPECT_GE(distance, o.min_distance_m - 1e-12);
    EXPECT_LE(distance, o.max_distance_m + 1e-12);
    const double tilt_deg =
        std::acos(std::clamp(centre.normalized().dot(c.linear().col(2)), -1.0, 1.0)) * kRadToDeg;
    EXPECT_LE(tilt_deg, o.max_tilt_deg + 1e-9);
    ASSERT_EQ(s.corners_px_true.size(), corners.size());
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const Eigen::Vector3d p = c * corners[k];
      ASSERT_GT(p.z(), 0.0);
      const Eigen::Vector2d uv(o.camera.fx_px * p.x() / p.z() + o.camera.cx_px,
                               o.camera.fy_px * p.y() / p.z() + o.camera.cy_px);
      ASSERT_LT((uv - s.corners_px_true[k]).norm(), 1e-9);
      ASSERT_GE(uv.x(), o.border_px);
      ASSERT_LE(uv.x(), o.camera.width_px - 1 - o.border_px);
      ASSERT_GE(uv.y(), o.border_px);
      ASSERT_LE(uv.y(), o.camera.height_px - 1 - o.border_px);
    }
  }
}

TEST(SynthesizeScene, CornersInsideBorderAndDistanceTiltWithinLimits) {
  for (handeye::Setup setup : kSetups) {
    SCOPED_TRACE(ToString(setup));
    std::mt19937_64 rng(test::TestSeed());
    SceneOptions o = OptionsFor(setup);
    o.samples = 200;
    ExpectViewsInsideLimits(SynthesizeScene(o, rng));
    // Tighter limits are honoured too.
    o.min_distance_m = 0.45;
    o.max_distance_m = 0.5;
    o.max_tilt_deg = 10;
    o.border_px = 40;
    ExpectViewsInsideLimits(SynthesizeScene(o, rng));
  }
}

TEST(SynthesizeScene, RollStaysWithinLimit) {
  std::mt19937_64 rng(test::TestSeed());
  SceneOptions o;
  o.samples = 200;
  o.max_roll_deg = 20;
  const Scene scene = SynthesizeScene(o, rng);
  double max_abs_roll = 0;
  for (const SimSample& s : scene.samples) {
    // Board x axis in the camera frame, projected on the image plane; roll 0 = along image x.
    const Eigen::Vector3d bx = s.cam_from_target_true.linear().col(0);
    const double roll_deg = -std::atan2(bx.y(), bx.x()) * kRadToDeg;
    EXPECT_LE(std::abs(roll_deg), 20.0 + 1e-9) << "sample " << s.id;
    max_abs_roll = std::max(max_abs_roll, std::abs(roll_deg));
  }
  EXPECT_GT(max_abs_roll, 15.0);  // the range is used, not just its centre
}

TEST(SynthesizeScene, SameSeedGivesIdenticalScenesDifferentSeedsDiffer) {
  for (handeye::Setup setup : kSetups) {
    SCOPED_TRACE(ToString(setup));
    const std::uint64_t seed = test::TestSeed();
    std::mt19937_64 rng_a(seed), rng_b(seed), rng_c(seed + 1);
    const Scene a = SynthesizeScene(OptionsFor(setup), rng_a);
    const Scene b = SynthesizeScene(OptionsFor(setup), rng_b);
    const Scene c = SynthesizeScene(OptionsFor(setup), rng_c);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    int differing = 0;
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      EXPECT_EQ(a.samples[i].base_from_flange_true.matrix(), b.samples[i].base_from_flange_true.matrix());
      EXPECT_EQ(a.samples[i].cam_from_target_true.matrix(), b.samples[i].cam_from_target_true.matrix());
      EXPECT_EQ(a.samples[i].corners_px_true, b.samples[i].corners_px_true);
      if (MatrixDiff(a.samples[i].cam_from_target_true, c.samples[i].cam_from_target_true) > 1e-3)
        ++differing;
    }
    EXPECT_EQ(differing, static_cast<int>(a.samples.size()));
  }
}

TEST(SynthesizeScene, RelativeRotationAxesSpanThreeDimensions) {
  for (handeye::Setup setup : kSetups) {
    SCOPED_TRACE(ToString(setup));
    std::mt19937_64 rng(test::TestSeed());
    const Scene scene = SynthesizeScene(OptionsFor(setup), rng);
    const std::vector<Eigen::Vector3d> axes = RelativeAxes(scene, 1e-3);
    ASSERT_GT(axes.size(), 150u);  // nearly all 190 pairs rotate
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& a : axes) scatter += a * a.transpose();
    scatter /= static_cast<double>(axes.size());
    const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
    // Isotropic axes give 1/3 each; a single axis gives (0, 0, 1). Roll (up to 180 deg) dominates
    // tilt (up to 35 deg), so the axes lean towards the optical axis: seeds 0-4 of the default scene
    // give a smallest eigenvalue of 0.063-0.112 (both setups). 0.03 is "clearly above 0" with margin.
    EXPECT_GT(eig.minCoeff(), 0.03) << "eigenvalues " << eig.transpose();
  }
}

TEST(SynthesizeSingleAxisScene, AllRelativeAxesParallelToTheAxis) {
  std::mt19937_64 rng(test::TestSeed());
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(),
                                  Eigen::Vector3d(0.3, -1.2, 0.7)};
  for (handeye::Setup setup : kSetups) {
    for (const Eigen::Vector3d& axis : axes) {
      SCOPED_TRACE(std::string(ToString(setup)) + " axis " + std::to_string(axis.x()) + "," +
                   std::to_string(axis.y()) + "," + std::to_string(axis.z()));
      const Scene scene = SynthesizeSingleAxisScene(OptionsFor(setup), axis, rng);
      ASSERT_EQ(scene.samples.size(), 20u);
      ExpectViewsInsideLimits(scene);
      // Angles above 1e-3 rad keep the axis of a rounded rotation accurate to about 1e-13.
      const std::vector<Eigen::Vector3d> rel = RelativeAxes(scene, 1e-3);
      ASSERT_GT(rel.size(), 150u);
      for (const Eigen::Vector3d& a : rel) ASSERT_LT(a.cross(axis.normalized()).norm(), 1e-12);
      for (const SimSample& s : scene.samples) {
        if (setup == Setup::kEyeInHand) {
          ASSERT_LT(MatrixDiff(s.base_from_flange_true * scene.flange_from_cam * s.cam_from_target_true,
                               scene.base_from_target),
                    1e-12);
        } else {
          ASSERT_LT(MatrixDiff(scene.base_from_cam * s.cam_from_target_true,
                               s.base_from_flange_true * scene.flange_from_target),
                    1e-12);
        }
      }
    }
  }
}

TEST(SynthesizeSingleAxisScene, ZeroAxisThrows) {
  std::mt19937_64 rng(test::TestSeed());
  ExpectRuntimeErrorMentioning(
      [&] { SynthesizeSingleAxisScene(SceneOptions{}, Eigen::Vector3d::Zero(), rng); }, "axis");
}

TEST(SynthesizePureTranslationScene, AllRotationsEqualAndTranslationsSpread) {
  for (handeye::Setup setup : kSetups) {
    SCOPED_TRACE(ToString(setup));
    std::mt19937_64 rng(test::TestSeed());
    const Scene scene = SynthesizePureTranslationScene(OptionsFor(setup), rng);
    ASSERT_EQ(scene.samples.size(), 20u);
    ExpectViewsInsideLimits(scene);
    const Pose& first = scene.samples.front().base_from_flange_true;
    double max_translation = 0;
    for (const SimSample& s : scene.samples) {
      ASSERT_LT((s.base_from_flange_true.linear() - first.linear()).cwiseAbs().maxCoeff(), 1e-12);
      ASSERT_LT(RotationDistanceRad(s.base_from_flange_true, first), 1e-12);
      max_translation = std::max(max_translation, TranslationDistanceM(s.base_from_flange_true, first));
    }
    EXPECT_GT(max_translation, 0.05);  // real translations, not one pose repeated
  }
}

TEST(SynthesizeScene, ImpossibleConstraintsThrowWithAMessage) {
  std::mt19937_64 rng(test::TestSeed());
  SceneOptions o;
  o.max_distance_m = 0.01;  // below min_distance_m
  ExpectRuntimeErrorMentioning([&] { SynthesizeScene(o, rng); }, "max_distance_m");

  o.min_distance_m = 0.005;  // consistent range, but the 0.2 m board cannot fit at 1 cm
  ExpectRuntimeErrorMentioning([&] { SynthesizeScene(o, rng); }, "cannot place the camera");

  SceneOptions border;
  border.border_px = 300;  // wider than half the image
  border.max_attempts_per_sample = 500;
  ExpectRuntimeErrorMentioning([&] { SynthesizeScene(border, rng); }, "outside the image border");
  ExpectRuntimeErrorMentioning([&] { SynthesizePureTranslationScene(border, rng); },
                               "cannot place the camera");
  ExpectRuntimeErrorMentioning(
      [&] { SynthesizeSingleAxisScene(border, Eigen::Vector3d::UnitX(), rng); },
      "cannot place the camera");

  SceneOptions bad;
  bad.samples = 0;
  ExpectRuntimeErrorMentioning([&] { SynthesizeScene(bad, rng); }, "samples");
  bad = SceneOptions{};
  bad.max_tilt_deg = 95;
  ExpectRuntimeErrorMentioning([&] { SynthesizeScene(bad, rng); }, "max_tilt_deg");
  bad = SceneOptions{};
  bad.flange_from_cam.linear() *= 2.0;
  ExpectRuntimeErrorMentioning([&] { SynthesizeScene(bad, rng); }, "flange_from_cam");
}

}  // namespace
}  // namespace handeye::sim
