// The image-against-depth comparison of the target (target_geometry.h): an exact similarity between
// the two point sets is recovered to rounding; with Gaussian noise on the depth points the
// standard errors are those the noise explains, a consistent recording is reported as consistent
// (false alarms at the rate the 4-sigma threshold allows), and the structured-light disagreement
// (tilt 2.5 deg, offset 7 mm, scale 0.994) is reported in every trial.
#include "handeye/evaluation/target_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "handeye/geometry/target_spec.h"
#include "handeye/test/budget.h"

namespace handeye::evaluation {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Bias {
  double tilt_rad = 0, offset_m = 0, scale = 1;
};

Eigen::Matrix3d TiltOf(const Bias& b) { return Eigen::AngleAxisd(b.tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

// A view of the 7x5 circle grid at 0.4-0.7 m, tilted up to 35 degrees.
Pose RandomView(const TargetSpec& t, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(35 * kDeg * u(rng), 35 * kDeg * u(rng), M_PI * u(rng)));
  return MakePose(r, Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.55 + 0.15 * u(rng)) - r * t.Centre());
}

// The depth points of one view: the image points moved by `bias` (a rotation about the camera's
// x axis through the centroid, as a depth sensor misaligned with the colour camera would tilt
// every view; an offset along the normal; a scale about the centroid), plus iid Gaussian noise of
// sigma_m per coordinate.
SampleDetection View(const TargetSpec& t, const Pose& pose, const Bias& b, double sigma_m, std::mt19937_64& rng) {
  SampleDetection s;
  s.id = "v";
  s.pose.ok = true;
  s.pose.cam_from_target = pose;
  const Eigen::Vector3d n = pose.linear().col(2);
  const Eigen::Matrix3d q = TiltOf(b);
  const Eigen::Vector3d c = pose * t.Centre();
  std::normal_distribution<double> g(0, 1);
  for (int id = 0; id < t.PointCount(); ++id) {
    const Eigen::Vector3d p = pose * t.Point(id);
    const Eigen::Vector3d noise(g(rng), g(rng), g(rng));
    s.points.push_back({id, c + b.scale * q * (p - c) + b.offset_m * n + sigma_m * noise});
  }
  return s;
}

DatasetDetection Recording(const Bias& b, double sigma_m, int views, std::mt19937_64& rng) {
  DatasetDetection d;
  std::string why;
  EXPECT_TRUE(ParseTargetSpec("circles:7x5:0.03", &d.target, &why)) << why;
  for (int v = 0; v < views; ++v) {
    d.samples.push_back(View(d.target, RandomView(d.target, rng), b, sigma_m, rng));
    d.samples.back().id = std::to_string(v + 1);
  }
  return d;
}

TEST(TargetGeometry, ExactSimilarityIsRecoveredToRounding) {
  std::mt19937_64 rng(3);
  const Bias b{2.5 * kDeg, 0.007, 0.994};
  const DatasetDetection d = Recording(b, 0.0, 10, rng);
  std::vector<Eigen::Vector3d> normals;
  for (const SampleDetection& s : d.samples) normals.push_back(s.pose.cam_from_target.linear().col(2));
  const TargetGeometryReport r = CompareTargetGeometry(d);
  ASSERT_EQ(r.views.size(), 10u);
  for (std::size_t i = 0; i < r.views.size(); ++i) {
    const ViewGeometry& v = r.views[i];
    const Eigen::Vector3d& n = normals[i];
    EXPECT_NEAR(v.tilt_rad.norm(), std::acos(std::clamp(n.dot(TiltOf(b) * n), -1.0, 1.0)), 1e-12);
    EXPECT_NEAR(v.offset_m, b.offset_m, 1e-12);
    EXPECT_NEAR(v.scale, b.scale, 1e-12);
    EXPECT_LT(v.residual_rms_m, 1e-12);
  }
  EXPECT_TRUE(r.tilt_differs && r.offset_differs && r.scale_differs) << r.summary;
  EXPECT_NE(r.summary.find("DISAGREE"), std::string::npos) << r.summary;
}

TEST(TargetGeometry, NoiseFreeConsistentViewsAgree) {
  std::mt19937_64 rng(4);
  const TargetGeometryReport r = CompareTargetGeometry(Recording(Bias{}, 0.0, 10, rng));
  EXPECT_LT(r.mean_tilt_rad.norm(), 1e-12);
  EXPECT_LT(std::abs(r.mean_offset_m), 1e-12);
  EXPECT_LT(std::abs(r.mean_scale - 1.0), 1e-12);
  EXPECT_FALSE(r.Disagrees()) << r.summary;
  EXPECT_NE(r.summary.find("agree"), std::string::npos) << r.summary;
}

// 20 views of 35 points, 1 mm of depth noise per coordinate. Per view, the offset is the mean of
// 35 normal components: sigma / sqrt(35); over 20 views the standard error is sigma / sqrt(700)
// = 0.038 mm, which the reported standard errors match on average (within 10 %: the mean of 200
// estimates of a 19-dof standard deviation scatters by about 1.2 %, and c4(20) = 0.987). A false
// alarm needs one of 5 quantities beyond 4 standard errors of a t distribution with 19 dof:
// P = 7.7e-4 each, 0.77 expected in 200 trials; more than 5 has probability below 1e-3.
TEST(TargetGeometry, NoisyConsistentRecordingsAgreeAtTheRateTheThresholdAllows) {
  const int trials = test::Trials(200, 40);
  std::mt19937_64 rng(5);
  const double sigma = 0.001;
  int alarms = 0;
  double se_sum = 0;
  for (int t = 0; t < trials; ++t) {
    const TargetGeometryReport r = CompareTargetGeometry(Recording(Bias{}, sigma, 20, rng));
    ASSERT_TRUE(r.enough);
    alarms += r.Disagrees() ? 1 : 0;
    se_sum += r.offset_se_m;
  }
  EXPECT_LE(alarms, 5);
  EXPECT_NEAR(se_sum / trials, sigma / std::sqrt(700.0), 0.1 * sigma / std::sqrt(700.0));
}

TEST(TargetGeometry, StructuredLightDisagreementIsReportedEveryTime) {
  const int trials = test::Trials(100, 20);
  std::mt19937_64 rng(6);
  const Bias b{2.5 * kDeg, 0.007, 0.994};
  for (int t = 0; t < trials; ++t) {
    const TargetGeometryReport r = CompareTargetGeometry(Recording(b, 0.001, 20, rng));
    ASSERT_TRUE(r.tilt_differs && r.offset_differs && r.scale_differs) << r.summary;
    // Recovered within 4.5 of the standard errors it reports.
    EXPECT_NEAR(r.mean_offset_m, b.offset_m, 4.5 * r.offset_se_m);
    EXPECT_NEAR(r.mean_scale, b.scale, 4.5 * r.scale_se);
  }
}

TEST(TargetGeometry, TooFewViewsOrPointsAreNotJudged) {
  std::mt19937_64 rng(7);
  DatasetDetection d = Recording(Bias{2.5 * kDeg, 0.007, 0.994}, 0.0, 2, rng);
  d.samples[1].points.resize(4);
  const TargetGeometryReport r = CompareTargetGeometry(d);
  EXPECT_EQ(r.views.size(), 1u);
  EXPECT_EQ(r.views_skipped, 1);
  EXPECT_FALSE(r.enough);
  EXPECT_FALSE(r.Disagrees());
  EXPECT_NE(r.summary.find("not compared"), std::string::npos) << r.summary;
}

}  // namespace
}  // namespace handeye::evaluation
