#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "handeye/sim/scene.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

// Statistical tolerance. For N iid draws x ~ N(0, sigma^2) with known mean 0, the sample variance
// s^2 = sum(x^2) / N satisfies N s^2 / sigma^2 ~ chi-square(N): mean N, variance 2N. So s^2/sigma^2
// has standard deviation sqrt(2/N), and s/sigma (to first order, 1 + (s^2/sigma^2 - 1)/2) has
// standard deviation 1/sqrt(2N). We accept |s/sigma - 1| < 5/sqrt(2N) (a 5-standard-deviation band:
// a correct generator fails it with probability about 6e-7 per check). The sample mean is
// N(0, sigma^2/N): we accept |mean| < 5 sigma/sqrt(N).
void ExpectGaussian(const std::vector<double>& x, double sigma, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_GT(x.size(), 1000u);
  const double n = static_cast<double>(x.size());
  double sum = 0, sum_sq = 0;
  for (double v : x) {
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / n;
  const double s = std::sqrt(sum_sq / n);
  EXPECT_LT(std::abs(s / sigma - 1.0), 5.0 / std::sqrt(2.0 * n))
      << "sample std " << s << " vs sigma " << sigma << " over N=" << x.size();
  EXPECT_LT(std::abs(mean), 5.0 * sigma / std::sqrt(n)) << "sample mean " << mean;
}

Scene LargeScene(std::mt19937_64& rng, int samples) {
  SceneOptions o;
  o.samples = samples;
  return SynthesizeScene(o, rng);
}

NoiseOptions AllNoise() {
  NoiseOptions n;
  n.pixel_sigma_px = 0.4;
  n.target_rotation_sigma_deg = 0.2;
  n.target_translation_sigma_m = 0.002;
  n.robot_rotation_sigma_deg = 0.05;
  n.robot_translation_sigma_m = 0.0005;
  return n;
}

TEST(AddNoise, SampleStdMatchesRequestedSigmaPerAxis) {
  std::mt19937_64 rng(test::TestSeed());
  Scene scene = LargeScene(rng, 2000);
  const NoiseOptions noise = AllNoise();
  AddNoise(noise, rng, &scene);

  std::vector<double> robot_rot[3], robot_trans[3], target_rot[3], target_trans[3], pixel[2];
  for (const SimSample& s : scene.samples) {
    // The model is R = R_true * Exp(w), t = t_true + n: Log recovers w exactly for |w| < pi.
    const Eigen::Vector3d wr =
        LogSO3(s.base_from_flange_true.linear().transpose() * s.base_from_flange.linear());
    const Eigen::Vector3d nr = s.base_from_flange.translation() - s.base_from_flange_true.translation();
    const Eigen::Vector3d wt =
        LogSO3(s.cam_from_target_true.linear().transpose() * s.cam_from_target.linear());
    const Eigen::Vector3d nt = s.cam_from_target.translation() - s.cam_from_target_true.translation();
    for (int k = 0; k < 3; ++k) {
      robot_rot[k].push_back(wr[k]);
      robot_trans[k].push_back(nr[k]);
      target_rot[k].push_back(wt[k]);
      target_trans[k].push_back(nt[k]);
    }
    for (std::size_t c = 0; c < s.corners_px.size(); ++c) {
      const Eigen::Vector2d e = s.corners_px[c] - s.corners_px_true[c];
      pixel[0].push_back(e.x());
      pixel[1].push_back(e.y());
    }
  }
  for (int k = 0; k < 3; ++k) {
    const std::string axis = " axis " + std::to_string(k);
    ExpectGaussian(robot_rot[k], noise.robot_rotation_sigma_deg * kDegToRad, "robot rotation" + axis);
    ExpectGaussian(robot_trans[k], noise.robot_translation_sigma_m, "robot translation" + axis);
    ExpectGaussian(target_rot[k], noise.target_rotation_sigma_deg * kDegToRad,
                   "target rotation" + axis);
    ExpectGaussian(target_trans[k], noise.target_translation_sigma_m, "target translation" + axis);
  }
  ExpectGaussian(pixel[0], noise.pixel_sigma_px, "pixel u");
  ExpectGaussian(pixel[1], noise.pixel_sigma_px, "pixel v");
}

TEST(AddNoise, RepeatableFromTheSameStateAndNeverTouchesTruth) {
  std::mt19937_64 rng(test::TestSeed());
  const Scene clean = SynthesizeScene(SceneOptions{}, rng);
  Scene a = clean, b = clean;
  NoiseOptions noise = AllNoise();
  noise.outlier_count = 3;
  std::mt19937_64 rng_a = rng, rng_b = rng;
  AddNoise(noise, rng_a, &a);
  AddNoise(noise, rng_b, &b);
  // Applying again from the same state to an already noisy scene gives the same result too.
  std::mt19937_64 rng_c = rng;
  AddNoise(noise, rng_c, &b);
  int noisy = 0;
  for (std::size_t i = 0; i < clean.samples.size(); ++i) {
    const SimSample& c = clean.samples[i];
    for (const SimSample* s : {&a.samples[i], &b.samples[i]}) {
      EXPECT_EQ(s->base_from_flange_true.matrix(), c.base_from_flange_true.matrix());
      EXPECT_EQ(s->cam_from_target_true.matrix(), c.cam_from_target_true.matrix());
      EXPECT_EQ(s->corners_px_true, c.corners_px_true);
    }
    EXPECT_EQ(a.samples[i].base_from_flange.matrix(), b.samples[i].base_from_flange.matrix());
    EXPECT_EQ(a.samples[i].cam_from_target.matrix(), b.samples[i].cam_from_target.matrix());
    EXPECT_EQ(a.samples[i].corners_px, b.samples[i].corners_px);
    EXPECT_EQ(a.samples[i].outlier, b.samples[i].outlier);
    if (!a.samples[i].base_from_flange.isApprox(c.base_from_flange_true, 1e-9)) ++noisy;
  }
  EXPECT_EQ(noisy, static_cast<int>(clean.samples.size()));
  EXPECT_EQ(a.noise.outlier_count, 3);
}

TEST(AddNoise, NoiseScalesLinearlyWithSigmaForAFixedState) {
  std::mt19937_64 rng(test::TestSeed());
  const Scene clean = SynthesizeScene(SceneOptions{}, rng);
  NoiseOptions one, two;
  one.pixel_sigma_px = 0.5;
  one.robot_translation_sigma_m = 0.001;
  two.pixel_sigma_px = 1.0;
  two.robot_translation_sigma_m = 0.002;
  two.outlier_count = 2;  // outliers are drawn after the noise: they do not shift it
  Scene a = clean, b = clean;
  std::mt19937_64 rng_a = rng, rng_b = rng;
  AddNoise(one, rng_a, &a);
  AddNoise(two, rng_b, &b);
  for (std::size_t i = 0; i < clean.samples.size(); ++i) {
    const SimSample& c = clean.samples[i];
    const Eigen::Vector3d da = a.samples[i].base_from_flange.translation() - c.base_from_flange_true.translation();
    const Eigen::Vector3d db = b.samples[i].base_from_flange.translation() - c.base_from_flange_true.translation();
    ASSERT_LT((db - 2.0 * da).norm(), 1e-12);
    if (b.samples[i].outlier) continue;  // its corners come from the erroneous pose
    for (std::size_t k = 0; k < c.corners_px_true.size(); ++k) {
      const Eigen::Vector2d ea = a.samples[i].corners_px[k] - c.corners_px_true[k];
      const Eigen::Vector2d eb = b.samples[i].corners_px[k] - c.corners_px_true[k];
      ASSERT_LT((eb - 2.0 * ea).norm(), 1e-9);
    }
  }
}

TEST(AddNoise, ExactlyOutlierCountFlaggedWithRequestedMagnitudes) {
  std::mt19937_64 rng(test::TestSeed());
  const Scene clean = SynthesizeScene(SceneOptions{}, rng);
  for (int count : {0, 1, 4, 20}) {
    SCOPED_TRACE("outlier_count=" + std::to_string(count));
    NoiseOptions noise;  // no other noise: the outlier error is the whole difference
    noise.outlier_count = count;
    noise.outlier_rotation_deg = 7.0;
    noise.outlier_translation_m = 0.03;
    Scene scene = clean;
    AddNoise(noise, rng, &scene);
    int flagged = 0;
    for (const SimSample& s : scene.samples) {
      SCOPED_TRACE("sample " + s.id);
      EXPECT_EQ(s.base_from_flange.matrix(), s.base_from_flange_true.matrix());
      if (!s.outlier) {
        EXPECT_EQ(s.cam_from_target.matrix(), s.cam_from_target_true.matrix());
        EXPECT_EQ(s.corners_px, s.corners_px_true);
        continue;
      }
      ++flagged;
      EXPECT_NEAR(RotationDistanceRad(s.cam_from_target, s.cam_from_target_true), 7.0 * kDegToRad,
                  1e-12);
      EXPECT_NEAR(TranslationDistanceM(s.cam_from_target, s.cam_from_target_true), 0.03, 1e-12);
      // Corners are the board seen under the erroneous pose.
      const auto corners = scene.options.board.CornersInTarget();
      double moved = 0;
      for (std::size_t k = 0; k < corners.size(); ++k) {
        const Eigen::Vector2d expected = scene.options.camera.Project(s.cam_from_target * corners[k]);
        ASSERT_LT((s.corners_px[k] - expected).norm(), 1e-9);
        moved = std::max(moved, (s.corners_px[k] - s.corners_px_true[k]).norm());
      }
      EXPECT_GT(moved, 5.0);  // a gross error in pixels too
    }
    EXPECT_EQ(flagged, count);
  }
}

TEST(AddNoise, OutlierDirectionsAreUniform) {
  std::mt19937_64 rng(test::TestSeed());
  Scene scene = LargeScene(rng, 2000);
  NoiseOptions noise;
  noise.outlier_count = 2000;
  AddNoise(noise, rng, &scene);
  // Components of a uniform unit vector have mean 0 and variance 1/3: 5-sigma band on the mean.
  Eigen::Vector3d mean_axis = Eigen::Vector3d::Zero(), mean_dir = Eigen::Vector3d::Zero();
  for (const SimSample& s : scene.samples) {
    mean_axis += LogSO3(s.cam_from_target_true.linear().transpose() * s.cam_from_target.linear())
                     .normalized();
    mean_dir += (s.cam_from_target.translation() - s.cam_from_target_true.translation()).normalized();
  }
  mean_axis /= 2000.0;
  mean_dir /= 2000.0;
  const double tol = 5.0 / std::sqrt(3.0 * 2000.0);
  EXPECT_LT(mean_axis.cwiseAbs().maxCoeff(), tol) << mean_axis.transpose();
  EXPECT_LT(mean_dir.cwiseAbs().maxCoeff(), tol) << mean_dir.transpose();
}

TEST(AddNoise, InvalidOptionsThrowWithAMessage) {
  std::mt19937_64 rng(test::TestSeed());
  Scene scene = SynthesizeScene(SceneOptions{}, rng);
  NoiseOptions bad;
  bad.pixel_sigma_px = -1;
  try {
    AddNoise(bad, rng, &scene);
    ADD_FAILURE() << "negative sigma accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pixel_sigma_px"), std::string::npos) << e.what();
  }
  bad = NoiseOptions{};
  bad.outlier_count = 21;
  try {
    AddNoise(bad, rng, &scene);
    ADD_FAILURE() << "outlier_count above the sample count accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("outlier_count"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handeye::sim
