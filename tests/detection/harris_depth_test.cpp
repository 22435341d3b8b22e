// Seed 000's Harris path and the depth reads (harris.h, depth.h) on images rendered by lib/sim with
// exact ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/detection/depth.h"
#include "handeye/detection/harris.h"
#include "handeye/sim/render.h"
#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"
#include "handeye/test/cameras.h"

namespace handeye::detection {
namespace {

// The seed 000 camera at half resolution (640x360, fx = 325 px).
CameraIntrinsics HalfD405() { return sim::D405ColourCamera().Scaled(0.5); }

struct CornerErrors {
  double harris_max = 0, classic_max = 0;
  int views = 0;
};

void Measure(const CameraIntrinsics& cam, const BoardSpec& board, const Pose& cam_from_target,
             std::mt19937_64& rng, CornerErrors* e) {
  const cv::Mat image = sim::RenderBoardImage(cam, board, cam_from_target, sim::ImageRenderOptions{}, rng);
  const CornerDetection h = DetectChessboardHarris(image, board);
  const CornerDetection c = DetectChessboard(image, board);
  ASSERT_TRUE(h.found) << h.reason;
  ASSERT_TRUE(c.found) << c.reason;
  EXPECT_EQ(h.detector, "harris+classic");
  const std::vector<Eigen::Vector3d> pts = board.CornersInTarget();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector2d truth = cam.Project(cam_from_target * pts[k]);
    e->harris_max = std::max(e->harris_max, (h.corners_px[k] - truth).norm());
    e->classic_max = std::max(e->classic_max, (c.corners_px[k] - truth).norm());
  }
  ++e->views;
}

TEST(HarrisPath, NoiseFreeRenderGivesTheTrueCornersToFiveHundredthsOfAPixel) {
  // The Harris path's accuracy: < 0.05 px on a noise-free render. Views of the seed 000 scenario
  // (11x8 board, 0.30-0.50 m, side views tilted 20-40 deg, any roll within 60 deg).
  std::mt19937_64 rng(11);
  sim::Yang2025Options o;
  o.train_samples = 10;
  o.test_samples = 0;
  o.camera = HalfD405();
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
  CornerErrors e;
  for (const FixedPointSample& s : scene.train_true) {
    SCOPED_TRACE("view " + s.id);
    Measure(o.camera, o.board, *s.cam_from_target, rng, &e);
  }
  EXPECT_EQ(e.views, 10);
  EXPECT_LT(e.harris_max, 0.05);
  // OpenCV's cornerSubPix on the same images, for the record (measured 0.12 px): the saddle
  // refinement is the more accurate one.
  EXPECT_LT(e.harris_max, e.classic_max);
}

TEST(HarrisPath, DistortedLensAndAnyRollStayBelowFiveHundredthsOfAPixel) {
  // The plain scene (9x6 board, 640x480, any roll, tilts to 35 deg) through a barrel lens.
  std::mt19937_64 rng(12);
  sim::SceneOptions o;
  o.samples = 6;
  o.camera.distortion[0] = -0.12;
  const sim::Scene scene = sim::SynthesizeScene(o, rng);
  CornerErrors e;
  for (const sim::SimSample& s : scene.samples) {
    SCOPED_TRACE("view " + s.id);
    Measure(o.camera, o.board, s.cam_from_target_true, rng, &e);
  }
  EXPECT_EQ(e.views, 6);
  EXPECT_LT(e.harris_max, 0.05);
}

TEST(HarrisPath, BoardTurnedUpsideDownKeepsItsCornerIds) {
  // Asymmetric board (11x8): turned by 180 deg in the image, corner 0 is still found at the true
  // corner 0 (the colour of the square next to it decides), not at the opposite corner.
  const CameraIntrinsics cam = HalfD405();
  const BoardSpec board = sim::Yang2025Board();
  std::mt19937_64 rng(13);
  for (double spin_deg : {0.0, 180.0, 90.0, -90.0}) {
    SCOPED_TRACE(spin_deg);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(spin_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                              Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Pose pose = MakePose(r, Eigen::Vector3d(0, 0, 0.45) - r * board.Centre());
    const cv::Mat image = sim::RenderBoardImage(cam, board, pose, sim::ImageRenderOptions{}, rng);
    const CornerDetection h = DetectChessboardHarris(image, board);
    ASSERT_TRUE(h.found) << h.reason;
    EXPECT_LT((h.corners_px[0] - cam.Project(pose * Eigen::Vector3d::Zero())).norm(), 0.05);
  }
}

TEST(HarrisPath, NoBoardIsReported) {
  const cv::Mat grey(360, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  DetectorOptions classic;  // the SB fallback's exhaustive search takes seconds on an empty image
  classic.detector = Detector::kClassic;
  const CornerDetection h = DetectChessboardHarris(grey, sim::Yang2025Board(), classic);
  EXPECT_FALSE(h.found);
  EXPECT_NE(h.reason.find("no 11x8 chessboard"), std::string::npos) << h.reason;
}

// A tilted plane and a camera: the depth read at a subpixel point is the plane's z there.
TEST(DepthRead, NoiseFreePlaneGivesItsDepthAtTheSubpixelCorner) {
  // The inverse-depth plane fit is exact for a plane; what is left is the 16-bit rounding of each
  // pixel (uniform, +-0.5 unit = +-0.05 mm at 0.0001 m/unit), which a fit over 49 pixels averages
  // to well below one unit. Tolerance: one unit.
  const CameraIntrinsics cam = HalfD405();
  const Pose pose = MakePose(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(),
                             Eigen::Vector3d(-0.05, 0.02, 0.45));
  sim::DepthRenderOptions o;
  o.noise_fraction_at_half_m = 0;
  o.hole_fraction = 0;
  o.scale_m_per_unit = 1e-4;
  std::mt19937_64 rng(14);
  const cv::Mat depth = sim::RenderDepthImage(cam, pose, o, rng);
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(320.3, 180.7), Eigen::Vector2d(100.5, 300.25), Eigen::Vector2d(500.9, 50.1)}) {
    const DepthReading r = ReadDepthAt(depth, o.scale_m_per_unit, px);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(r.valid_pixels, 49);
    EXPECT_NEAR(r.z_m, sim::TrueDepthM(cam, pose, px.x(), px.y()), 1e-4);
  }
}

TEST(DepthRead, HolesDiscontinuitiesAndBadImagesAreReasons) {
  cv::Mat depth(100, 100, CV_16UC1, cv::Scalar(5000));  // 0.5 m at 0.0001 m/unit
  cv::Mat(depth, cv::Rect(40, 40, 20, 20)).setTo(0);
  DepthReading r = ReadDepthAt(depth, 1e-4, Eigen::Vector2d(50, 50));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("zero depth"), std::string::npos) << r.reason;
  cv::Mat step(100, 100, CV_16UC1, cv::Scalar(5000));
  cv::Mat(step, cv::Rect(50, 0, 50, 100)).setTo(8000);  // 0.5 m | 0.8 m
  r = ReadDepthAt(step, 1e-4, Eigen::Vector2d(50, 50));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("discontinuity"), std::string::npos) << r.reason;
  // A few holes are fine: the fit uses the valid pixels.
  cv::Mat sparse(100, 100, CV_16UC1, cv::Scalar(5000));
  for (int k = 0; k < 10; ++k) sparse.at<std::uint16_t>(47 + k % 7, 47 + (3 * k) % 7) = 0;
  r = ReadDepthAt(sparse, 1e-4, Eigen::Vector2d(50.2, 49.8));
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(r.z_m, 0.5, 1e-9);
  EXPECT_LT(r.valid_pixels, 49);
  cv::Mat eight(100, 100, CV_8UC1, cv::Scalar(50));
  EXPECT_NE(ReadDepthAt(eight, 1e-4, Eigen::Vector2d(50, 50)).reason.find("16-bit"), std::string::npos);
  EXPECT_NE(ReadDepthAt(depth, 1e-4, Eigen::Vector2d(1, 50)).reason.find("leaves the image"), std::string::npos);
  const AveragedDepth a = AverageDepthAt({depth, depth}, 1e-4, Eigen::Vector2d(50, 50), 1);
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.reason.find("0 of 2 frames"), std::string::npos) << a.reason;
}

TEST(DepthRead, DeprojectionInvertsTheDistortedProjection) {
  CameraIntrinsics cam = HalfD405();
  cam.distortion = {-0.1, 0.02, 0.001, -0.0005, 0.0};
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, -0.05, 0.4), Eigen::Vector3d(-0.2, 0.1, 0.6)}) {
    const Eigen::Vector3d q = DeprojectPixel(cam, cam.Project(p), p.z());
    EXPECT_LT((q - p).norm(), 1e-9) << q.transpose();
  }
}

TEST(DepthRead, AveragingNFramesShrinksTheErrorAsOneOverSqrtN) {
  // Frames are independent draws of the noise field, so the mean of N per-frame readings has
  // std sigma_1 / sqrt(N). K = 150 trials per N: the sample std has a relative standard error of
  // 1 / sqrt(2 K) = 5.8 %, a ratio of two such stds about 8 %; the bounds [0.75, 1.33] are over
  // 3 of those. Small images (48x48 around the principal point) keep this fast.
  const CameraIntrinsics cam = test::PinholeCamera(48, 48, 325.0, 325.0, 23.5, 23.5);
  const Pose pose = MakePose(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                             Eigen::Vector3d(0, 0, 0.5));
  sim::DepthRenderOptions o;
  o.scale_m_per_unit = 1e-4;
  const Eigen::Vector2d corner(23.3, 24.1);
  const double z_true = sim::TrueDepthM(cam, pose, corner.x(), corner.y());
  const Eigen::Vector3d p_true = DeprojectPixel(cam, corner, z_true);
  std::mt19937_64 rng(15);
  constexpr int kTrials = 150;
  double sigma1 = 0;
  for (int n : {1, 4, 16}) {
    SCOPED_TRACE(n);
    double ss = 0;
    for (int t = 0; t < kTrials; ++t) {
      std::vector<cv::Mat> frames;
      for (int k = 0; k < n; ++k) frames.push_back(sim::RenderDepthImage(cam, pose, o, rng));
      const AveragedDepth a = AverageDepthAt(frames, o.scale_m_per_unit, corner, n);
      ASSERT_TRUE(a.ok) << a.reason;
      ss += (DeprojectPixel(cam, corner, a.z_m) - p_true).squaredNorm();
    }
    const double sigma = std::sqrt(ss / kTrials);
    if (n == 1) {
      sigma1 = sigma;
      // One frame: the plane fit over a correlated window cannot beat the pixel sigma by much and
      // never exceeds it (sigma_z at z = 0.5 m: 2.5 mm; times |(x, y, 1)| ~ 1 for P_C).
      EXPECT_LT(sigma, 1.1 * sim::DepthSigmaM(o, z_true));
      EXPECT_GT(sigma, 0.3 * sim::DepthSigmaM(o, z_true));
      continue;
    }
    const double ratio = sigma * std::sqrt(static_cast<double>(n)) / sigma1;
    EXPECT_GT(ratio, 0.75);
    EXPECT_LT(ratio, 1.33);
  }
}

}  // namespace
}  // namespace handeye::detection
