// Rendering (lib/sim/render.h): exact area coverage, depth geometry, the depth noise model, holes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/sim/render.h"
#include "handeye/test/cameras.h"

namespace handeye::sim {
namespace {

CameraIntrinsics Camera() { return test::PinholeCamera(320, 240, 300.0, 300.0, 159.5, 119.5); }

// Board face-on at z, its grid centre on the optical axis, rotated by `spin_rad` in the image.
Pose FrontoParallel(const BoardSpec& board, double z, double spin_rad) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(spin_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return MakePose(r, Eigen::Vector3d(0, 0, z) - r * board.Centre());
}

TEST(Render, DarkAreaIsTheExactProjectedArea) {
  // Face-on, a square of s metres is (f s / z)^2 px. Each pixel's value is the area-weighted albedo
  // before 8-bit rounding, so the sum over pixels of (light - I) / (light - dark) is the dark area
  // up to the rounding: at most 0.5 DN for each pixel that is neither pure dark nor pure light.
  // The background is given the paper's albedo so that only the dark squares count.
  const BoardSpec board{7, 5, 0.02};
  const CameraIntrinsics cam = Camera();
  std::mt19937_64 rng(1);
  ImageRenderOptions o;
  o.colour = false;
  o.dark_albedo = 20.0 / 255;  // whole DN, so pure pixels carry no rounding error
  o.light_albedo = 230.0 / 255;
  o.background_albedo = o.light_albedo;
  for (double spin : {0.05, 0.3, 1.1}) {
    SCOPED_TRACE(spin);
    const cv::Mat img = RenderBoardImage(cam, board, FrontoParallel(board, 0.5, spin), o, rng);
    ASSERT_EQ(img.type(), CV_8UC1);
    const double dark = 255 * o.dark_albedo, light = 255 * o.light_albedo;
    double dark_px = 0;
    int mixed = 0;
    for (int v = 0; v < img.rows; ++v) {
      for (int u = 0; u < img.cols; ++u) {
        const double i = img.at<unsigned char>(v, u);
        if (i < light - 0.5 && i > dark + 0.5) ++mixed;
        dark_px += (light - i) / (light - dark);
      }
    }
    // (cols + 1) x (rows + 1) = 8 x 6 squares, 24 of them dark; 12 px per square edge.
    const double side_px = 300.0 * board.square_m / 0.5;
    EXPECT_NEAR(dark_px, 24 * side_px * side_px, 0.5 / (light - dark) * mixed + 1e-6);
    EXPECT_GT(mixed, 100);  // the edges really are anti-aliased
  }
}

TEST(Render, NoiseFreeDepthIsThePlaneDepth) {
  // Tilted board, with and without distortion: every valid pixel equals the true z of the plane
  // through that pixel's centre to half a depth unit (the rounding to 16 bit).
  for (double k1 : {0.0, -0.15}) {
    SCOPED_TRACE(k1);
    CameraIntrinsics cam = Camera();
    cam.distortion[0] = k1;
    const Pose pose = MakePose(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 0.3, 0).normalized()).toRotationMatrix(),
                               Eigen::Vector3d(-0.1, -0.05, 0.55));
    DepthRenderOptions o;
    o.noise_fraction_at_half_m = 0;
    o.hole_fraction = 0;
    o.scale_m_per_unit = 1e-4;
    std::mt19937_64 rng(2);
    const cv::Mat depth = RenderDepthImage(cam, pose, o, rng);
    ASSERT_EQ(depth.type(), CV_16UC1);
    int valid = 0;
    for (int v = 0; v < depth.rows; v += 7) {
      for (int u = 0; u < depth.cols; u += 5) {
        const double z = TrueDepthM(cam, pose, u, v);
        const int d = depth.at<std::uint16_t>(v, u);
        if (z <= o.min_range_m || z >= o.max_range_m) {
          EXPECT_EQ(d, 0);
          continue;
        }
        ++valid;
        ASSERT_NEAR(d * o.scale_m_per_unit, z, 0.5 * o.scale_m_per_unit + 1e-12) << u << "," << v;
      }
    }
    EXPECT_GT(valid, 1000);
    // The board corner 0 projects where its depth is its camera z.
    const Eigen::Vector3d p0 = pose * Eigen::Vector3d::Zero();
    const Eigen::Vector2d px = cam.Project(p0);
    EXPECT_NEAR(TrueDepthM(cam, pose, px.x(), px.y()), p0.z(), 1e-9);
  }
}

TEST(Render, DepthNoiseHasTheModelSigmaAndHoleFraction) {
  // Face-on plane at 0.6 m: sigma_z = 0.005 * 0.6 * (0.6 / 0.5) = 3.6 mm per pixel. The field is
  // smoothed with sigma 2 px, so neighbouring pixels share their noise: about 4 pi sigma^2 = 50
  // pixels per independent value, 320 * 240 / 50 = 1500 independent values, and the sample std
  // then has a relative standard error of 1 / sqrt(2 * 1500) = 1.8 %: 6 % is over 3 standard errors.
  // Holes: 1 % of 76800 pixels, binomial std 28 pixels; 5 std = 140.
  const CameraIntrinsics cam = Camera();
  const Pose pose = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.6));
  DepthRenderOptions o;
  o.scale_m_per_unit = 1e-4;
  std::mt19937_64 rng(3);
  const cv::Mat depth = RenderDepthImage(cam, pose, o, rng);
  double ss = 0;
  int n = 0, holes = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const int d = depth.at<std::uint16_t>(v, u);
      if (d == 0) {
        ++holes;
        continue;
      }
      ss += std::pow(d * o.scale_m_per_unit - 0.6, 2);
      ++n;
    }
  const double sigma = DepthSigmaM(o, 0.6);
  EXPECT_NEAR(sigma, 0.0036, 1e-12);
  EXPECT_NEAR(std::sqrt(ss / n), sigma, 0.06 * sigma);
  EXPECT_NEAR(holes, 0.01 * depth.total(), 140);
}

TEST(Render, LightingBlurAndNoiseChangeTheImageAsAsked) {
  const BoardSpec board{7, 5, 0.02};
  const CameraIntrinsics cam = Camera();
  const Pose pose = FrontoParallel(board, 0.5, 0.2);
  std::mt19937_64 rng(4);
  ImageRenderOptions plain;
  const cv::Mat a = RenderBoardImage(cam, board, pose, plain, rng);
  ASSERT_EQ(a.type(), CV_8UC3);
  ImageRenderOptions bright = plain;
  bright.lighting.gain = 1.1;
  bright.lighting.offset_dn = 5;
  const cv::Mat b = RenderBoardImage(cam, board, pose, bright, rng);
  // The background pixel (0, 0): 0.45 * 255 = 114.75 -> 115; 114.75 * 1.1 + 5 = 131.2 -> 131.
  EXPECT_EQ(a.at<cv::Vec3b>(0, 0)[1], 115);
  EXPECT_EQ(b.at<cv::Vec3b>(0, 0)[1], 131);
  ImageRenderOptions noisy = plain;
  noisy.noise_sigma_dn = 4;
  const cv::Mat c = RenderBoardImage(cam, board, pose, noisy, rng);
  cv::Scalar mean, std;
  cv::Mat ad, cd;
  a.convertTo(ad, CV_64F);
  c.convertTo(cd, CV_64F);
  cv::meanStdDev(cd - ad, mean, std);
  // Noise 4 DN plus the rounding of both images (each uniform, var 1/12): sqrt(16 + 1/6) = 4.02;
  // 230400 samples, relative std error 0.15 %.
  EXPECT_NEAR(std[0], 4.02, 0.05);
  ImageRenderOptions blurred = plain;
  blurred.blur_sigma_px = 1.5;
  const cv::Mat d = RenderBoardImage(cam, board, pose, blurred, rng);
  EXPECT_LT(cv::norm(d, cv::NORM_L1), cv::norm(a, cv::NORM_L1) * 1.01);  // blur keeps the mean
  EXPECT_GT(cv::norm(d, a, cv::NORM_L1), 1000.0);                          // but changes edges
}

TEST(Render, RadianceAndFramesAreTheSameRenderInTwoSteps) {
  // The split forms (render a view once, then draw sensor noise or depth frames per trial) must
  // give the one-call images bit for bit from the same generator state, and leave the generator
  // where the one-call form leaves it. Colour and grey, lighting, blur and distortion on.
  const BoardSpec board{7, 5, 0.02};
  CameraIntrinsics cam = Camera();
  cam.distortion[0] = -0.1;
  const Pose pose = MakePose(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 0.2, 0).normalized()).toRotationMatrix(),
                             Eigen::Vector3d(-0.06, -0.04, 0.45));
  for (bool colour : {true, false}) {
    SCOPED_TRACE(colour);
    ImageRenderOptions o;
    o.colour = colour;
    o.blur_sigma_px = 0.8;
    o.noise_sigma_dn = 3;
    o.lighting.gain = 0.9;
    o.lighting.gradient_per_px = Eigen::Vector2d(2e-4, -1e-4);
    std::mt19937_64 a(6), b(6);
    const cv::Mat once = RenderBoardImage(cam, board, pose, o, a);
    const cv::Mat twice = QuantiseWithSensorNoise(RenderBoardRadiance(cam, board, pose, o), o.noise_sigma_dn, b);
    ASSERT_EQ(once.type(), twice.type());
    EXPECT_EQ(cv::norm(once, twice, cv::NORM_INF), 0.0);
    EXPECT_EQ(a(), b());
  }
  DepthRenderOptions d;
  d.scale_m_per_unit = 1e-4;
  std::mt19937_64 a(7), b(7);
  const cv::Mat z = RenderTrueDepth(cam, pose);
  for (int frame = 0; frame < 2; ++frame) {
    const cv::Mat once = RenderDepthImage(cam, pose, d, a);
    const cv::Mat split = RenderDepthFrame(z, d, b);
    ASSERT_EQ(split.type(), CV_16UC1);
    EXPECT_EQ(cv::norm(once, split, cv::NORM_INF), 0.0) << frame;
  }
  EXPECT_EQ(a(), b());
  EXPECT_NEAR(z.at<double>(100, 150), TrueDepthM(cam, pose, 150, 100), 1e-12);
  EXPECT_THROW(RenderDepthFrame(cv::Mat(), d, b), std::runtime_error);
  EXPECT_THROW(QuantiseWithSensorNoise(cv::Mat::zeros(4, 4, CV_8UC1), 1.0, b), std::runtime_error);
}

TEST(Render, InvalidOptionsAreNamed) {
  std::mt19937_64 rng(5);
  const BoardSpec board{7, 5, 0.02};
  ImageRenderOptions o;
  o.blur_sigma_px = -1;
  try {
    RenderBoardImage(Camera(), board, FrontoParallel(board, 0.5, 0), o, rng);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("blur_sigma_px"), std::string::npos) << e.what();
  }
  DepthRenderOptions d;
  d.scale_m_per_unit = 0;
  EXPECT_THROW(RenderDepthImage(Camera(), FrontoParallel(board, 0.5, 0), d, rng), std::runtime_error);
  d = DepthRenderOptions{};
  d.max_range_m = 100;  // 100 m / 1 mm does not fit 16 bit
  EXPECT_THROW(ValidateDepthOptions(d), std::runtime_error);
}

}  // namespace
}  // namespace handeye::sim
