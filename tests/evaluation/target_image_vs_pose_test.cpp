// Render -> detect -> calibrate against the pose-level simulation, for the targets other than the
// chessboard (the chessboard's is image_vs_pose_test.cpp, whose design this follows): the same
// eye-in-hand scene, each view rendered once (its crop of the camera) and observed K times with
// fresh sensor noise, detected by DetectTargetPoints, PnP on the points found, Park-Martin; the
// pose level draws iid Gaussian pixel noise of each view's measured sigma on the true
// projections of the same points, the same PnP and solver, M trials. The RMS errors of X must
// agree within 20 % (image_vs_pose_stats.h: the standard error of the ratio is asserted below 8 %,
// so the bound is 2.5 standard errors), and the detector's bias (the mean error of each point over
// the K trials) must raise the expected RMS by less than 10 %. ChArUco views are partial by design (part of the board outside the image):
// both levels use exactly the corners each view saw.
//
// AprilTag corners are intersections of fitted edges, and their noise differs from corner to
// corner (with the edge's length and contrast), so on the grid the pose level draws each corner's
// noise with its own measured 2x2 covariance (Scenario::per_point_noise). The four corners of a
// tag also have correlated errors (adjacent corners' coordinates correlate negatively: a tilt of
// an edge moves its two ends apart; corners of different tags are uncorrelated), which makes X
// more accurate than independent corners of the same noise predict: image level 0.60 (rotation)
// and 0.63 (translation) of the pose level on the grid (docs/IMAGES_AND_DEPTH.md). So for the
// AprilTag grid the bound is one-sided (Scenario::upper_only): X from the images must not be less
// accurate than the independent corners' prediction, and the bias bound holds as for every
// target. The single tag meets the two-sided bound with each view's sigma.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <tuple>

#include "handeye/detection/target_points.h"
#include "handeye/detection/target_pose.h"
#include "handeye/detection/targets.h"
#include "handeye/sim/random.h"
#include "handeye/sim/render.h"
#include "handeye/sim/scene.h"
#include "handeye/solvers/registry.h"
#include "image_vs_pose_stats.h"
#include "image_vs_pose_views.h"

namespace handeye {
namespace {

using test::XErrors;

struct TargetView {
  Pose cam_from_target;
  cv::Rect roi;
  cv::Mat radiance;
};

// The target's crop of the camera: its pattern grown by `margin_m` on every side (sampled edges).
cv::Rect TargetRoi(const CameraIntrinsics& camera, const TargetSpec& t, const Pose& pose, double margin_m) {
  Eigen::Vector2d lo, hi;
  t.PatternExtent(&lo, &hi);
  lo -= Eigen::Vector2d::Constant(margin_m);
  hi += Eigen::Vector2d::Constant(margin_m);
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  for (int k = 0; k <= 64; ++k) {
    const double a = k / 64.0;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(lo.x() + a * (hi.x() - lo.x()), lo.y(), 0),
                                     Eigen::Vector3d(lo.x() + a * (hi.x() - lo.x()), hi.y(), 0),
                                     Eigen::Vector3d(lo.x(), lo.y() + a * (hi.y() - lo.y()), 0),
                                     Eigen::Vector3d(hi.x(), lo.y() + a * (hi.y() - lo.y()), 0)}) {
      const Eigen::Vector3d q = pose * p;
      if (q.z() <= 0) continue;
      const Eigen::Vector2d uv = camera.Project(q);
      u0 = std::min(u0, uv.x());
      u1 = std::max(u1, uv.x());
      v0 = std::min(v0, uv.y());
      v1 = std::max(v1, uv.y());
    }
  }
  const int x0 = std::clamp(static_cast<int>(std::floor(u0)) - 2, 0, camera.width_px - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(v0)) - 2, 0, camera.height_px - 1);
  const int x1 = std::clamp(static_cast<int>(std::ceil(u1)) + 3, x0 + 1, camera.width_px);
  const int y1 = std::clamp(static_cast<int>(std::ceil(v1)) + 3, y0 + 1, camera.height_px);
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

// Detection with fresh noise, in full-image pixels. A target that a half turn maps onto itself may
// come back turned; the order is then taken from the truth (the pipeline takes it from the robot
// motion: DecideHalfTurns, tested in cli/targets), as the chessboard's jia2024 test does.
detection::CornerDetection Detect(const TargetView& v, const TargetSpec& t, const CameraIntrinsics& camera, double noise_dn,
                                  std::mt19937_64& rng) {
  detection::CornerDetection d = detection::DetectTargetPoints(sim::QuantiseWithSensorNoise(v.radiance, noise_dn, rng), t);
  for (Eigen::Vector2d& c : d.corners_px) c += Eigen::Vector2d(v.roi.x, v.roi.y);
  if (d.found && t.HalfTurnSymmetric()) {
    double as_is = 0, turned = 0;
    const std::size_t n = d.corners_px.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d p = camera.Project(v.cam_from_target * t.Point(static_cast<int>(k)));
      as_is += (d.corners_px[k] - p).norm();
      turned += (d.corners_px[n - 1 - k] - p).norm();
    }
    if (turned < as_is) std::reverse(d.corners_px.begin(), d.corners_px.end());
  }
  return d;
}

struct Scenario {
  const char* target;
  double noise_dn;
  int image_trials, image_trials_sanitized;
  // The scene keeps this chessboard (in the target's frame) in view; smaller than the target, it
  // lets the rest of a ChArUco board leave the image: partial views. Empty: the whole target.
  std::optional<BoardSpec> in_view;
  int min_partial_views = 0;
  double circle_diameter_m = 0;  // circle grids: 0 = TargetSpec's default (half the spacing)
  bool upper_only = false;              // see the file comment (AprilTags)
  bool per_point_noise = false;         // each point's measured 2x2 covariance, not the view's sigma
};

void RunScenario(const Scenario& sc, std::uint64_t seed) {
  TargetSpec target;
  std::string why;
  ASSERT_TRUE(ParseTargetSpec(sc.target, &target, &why)) << why;
  target.size_m = sc.circle_diameter_m > 0 ? sc.circle_diameter_m : target.size_m;
  ASSERT_TRUE(target.IsValid(&why)) << why;
  const int kImageTrials = test::Trials(sc.image_trials, sc.image_trials_sanitized), kPoseTrials = 10 * kImageTrials;
  sim::SceneOptions o;
  o.samples = 8;
  o.board = sc.in_view ? *sc.in_view : sim::EnvelopeBoard(target);
  std::mt19937_64 rng(seed);
  const sim::Scene scene = sim::SynthesizeScene(o, rng);
  const MethodInfo* method = FindMethod("opencv-park");
  ASSERT_NE(method, nullptr);
  sim::ImageRenderOptions image;
  image.colour = false;
  std::vector<TargetView> views;
  for (const sim::SimSample& s : scene.samples) {
    TargetView v;
    v.cam_from_target = s.cam_from_target_true;
    v.roi = TargetRoi(o.camera, target, v.cam_from_target, 1.5 * target.pitch_m);
    v.radiance = sim::RenderTargetRadiance(test::Crop(o.camera, v.roi), target, v.cam_from_target, image);
    views.push_back(std::move(v));
  }
  // Noise-free detections: the ids each view shows (the bias is measured on the noisy trials below).
  std::vector<std::vector<int>> ids(views.size());
  std::vector<std::vector<Eigen::Vector2d>> truth_px(views.size()), bias(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    const detection::CornerDetection det = Detect(views[v], target, o.camera, 0.0, rng);
    ASSERT_TRUE(det.found) << "view " << v << ": " << det.reason;
    const detection::TargetPoseEstimate est = detection::EstimateTargetPose(det.corners_px, det.point_ids, target, o.camera);
    ASSERT_TRUE(est.ok) << "view " << v << ": " << est.reason;
    const std::vector<Eigen::Vector2d>& px = detection::PointPixels(det, est);  // circles: corrected
    ids[v] = det.point_ids;
    for (std::size_t k = 0; k < px.size(); ++k)
      truth_px[v].push_back(o.camera.Project(views[v].cam_from_target * target.Point(ids[v][k])));
    bias[v].assign(px.size(), Eigen::Vector2d::Zero());
  }
  int partial = 0;
  for (const std::vector<int>& v : ids) partial += static_cast<int>(v.size()) < target.PointCount() ? 1 : 0;
  ::testing::Test::RecordProperty("partial_views", std::to_string(partial));
  EXPECT_GE(partial, sc.min_partial_views);
  XErrors img;
  std::vector<std::vector<std::vector<int>>> trial_ids(static_cast<std::size_t>(kImageTrials));
  // Each trial's error of every point the noise-free detection saw, by view and point.
  std::vector<std::vector<std::vector<Eigen::Vector2d>>> errors(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) errors[v].resize(ids[v].size());
  for (int t = 0; t < kImageTrials; ++t) {
    std::vector<PoseSample> samples;
    for (std::size_t v = 0; v < views.size(); ++v) {
      const detection::CornerDetection det = Detect(views[v], target, o.camera, sc.noise_dn, rng);
      ASSERT_TRUE(det.found) << "view " << v << " (" << ids[v].size() << " points noise-free): " << det.reason;
      ASSERT_GE(det.point_ids.size(), std::min<std::size_t>(6, static_cast<std::size_t>(target.PointCount()))) << "view " << v;
      // A partial view's corners at the image edge come and go with the noise: the pose level
      // replays each trial's corners (trial_ids), so both levels solve the same problems.
      trial_ids[static_cast<std::size_t>(t)].push_back(det.point_ids);
      const detection::TargetPoseEstimate est = detection::EstimateTargetPose(det.corners_px, det.point_ids, target, o.camera);
      ASSERT_TRUE(est.ok) << "view " << v << " (" << det.point_ids.size() << " points): " << est.reason;
      // Each point as the pose used it, against its true projection: the detector's bias and noise.
      const std::vector<Eigen::Vector2d>& px = detection::PointPixels(det, est);
      for (std::size_t k = 0; k < px.size(); ++k) {
        const auto it = std::find(ids[v].begin(), ids[v].end(), det.point_ids[k]);
        if (it == ids[v].end()) continue;
        const std::size_t j = static_cast<std::size_t>(it - ids[v].begin());
        errors[v][j].push_back(px[k] - truth_px[v][j]);
      }
      samples.push_back({scene.samples[v].id, scene.samples[v].base_from_flange, est.cam_from_target});
    }
    const HandEyeResult r = method->solve(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    img.Add(r.flange_from_cam, scene.flange_from_cam);
  }
  // The detector's bias: the mean error of each point over the trials. Not the error of one
  // noise-free detection: an 8-bit image without noise carries its own rounding (0.006 px RMS on
  // the symmetric circle grid, 0.4 of the noise), which the sensor noise dithers away. The noise:
  // the scatter about that mean (m trials of a point leave 2 (m - 1) degrees of freedom). The
  // mean's own noise, sigma / sqrt(m), adds about 1 / m to the squared inflation (1 % at m = 90,
  // 6 % at the sanitizer build's 18): inverse_m, the mean of 1 / m, is subtracted below.
  test::ViewNoise pixel(views.size());
  // per_point_noise: a square root of each point's 2x2 covariance about its mean (by view, point).
  std::vector<std::vector<Eigen::Matrix2d>> point_noise(views.size());
  double ss_bias = 0, inverse_m = 0;
  long n_bias = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    for (std::size_t j = 0; j < ids[v].size(); ++j) {
      const std::vector<Eigen::Vector2d>& e = errors[v][j];
      if (e.size() < 2) continue;
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const Eigen::Vector2d& x : e) mean += x / static_cast<double>(e.size());
      double ss = 0;
      for (const Eigen::Vector2d& x : e) ss += (x - mean).squaredNorm();
      pixel.Add(v, ss, 2 * (static_cast<long>(e.size()) - 1));
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (const Eigen::Vector2d& x : e) cov += (x - mean) * (x - mean).transpose() / static_cast<double>(e.size() - 1);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
      point_noise[v].resize(ids[v].size(), Eigen::Matrix2d::Zero());
      point_noise[v][j] = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
      bias[v][j] = mean;
      ss_bias += mean.squaredNorm();
      inverse_m += 2.0 / static_cast<double>(e.size());
      n_bias += 2;
    }
  }
  inverse_m /= static_cast<double>(std::max(1L, n_bias));
  ::testing::Test::RecordProperty("effective_pixel_sigma_px", std::to_string(pixel.Pooled()));
  ::testing::Test::RecordProperty("effective_pixel_sigma_px_views", std::to_string(pixel.Min()) + "-" + std::to_string(pixel.Max()));
  ::testing::Test::RecordProperty("bias_rms_px", std::to_string(std::sqrt(ss_bias / static_cast<double>(n_bias))));

  // Pose level: iid Gaussian noise of each view's effective sigma on the true projections of the
  // corners image trial t % K saw (the noise-free detection's for the bias alone).
  auto pose_level = [&](bool with_bias, bool with_noise) {
    XErrors e;
    const int trials = with_noise ? kPoseTrials : 1;
    for (int t = 0; t < trials; ++t) {
      std::vector<PoseSample> samples;
      for (std::size_t v = 0; v < views.size(); ++v) {
        const std::vector<int>& seen = with_noise ? trial_ids[static_cast<std::size_t>(t % kImageTrials)][v] : ids[v];
        std::vector<Eigen::Vector2d> px;
        for (std::size_t k = 0; k < seen.size(); ++k) {
          px.push_back(o.camera.Project(views[v].cam_from_target * target.Point(seen[k])));
          if (with_bias) px.back() += bias[v][k];  // `seen` is ids[v] here
          if (!with_noise) continue;
          const double nu = sim::StandardNormal(rng), nv = sim::StandardNormal(rng);  // sequenced draws
          const auto at = std::find(ids[v].begin(), ids[v].end(), seen[k]);
          const std::size_t j = static_cast<std::size_t>(at - ids[v].begin());
          if (sc.per_point_noise && at != ids[v].end() && j < point_noise[v].size() && !point_noise[v][j].isZero()) {
            px.back() += point_noise[v][j] * Eigen::Vector2d(nu, nv);
          } else {
            px.back() += pixel.Sigma(v) * Eigen::Vector2d(nu, nv);
          }
        }
        // The true projections of the centres carry no perspective shift: nothing to correct.
        detection::PoseOptions exact;
        exact.correct_circle_perspective = false;
        const detection::TargetPoseEstimate est = detection::EstimateTargetPose(px, seen, target, o.camera, exact);
        EXPECT_TRUE(est.ok) << est.reason;
        samples.push_back({scene.samples[v].id, scene.samples[v].base_from_flange, est.cam_from_target});
      }
      e.Add(method->solve(samples, SolverOptions{}).flange_from_cam, scene.flange_from_cam);
    }
    return e;
  };
  const XErrors pose = pose_level(false, true);
  const XErrors bias_x = pose_level(true, false);
  for (const auto& [name, a, b, c] : {std::make_tuple("rotation", &img.rot_deg, &pose.rot_deg, &bias_x.rot_deg),
                                      std::make_tuple("translation", &img.trans_mm, &pose.trans_mm, &bias_x.trans_mm)}) {
    const double ratio = test::Rms(*a) / test::Rms(*b);
    const double se = test::RatioStandardError(*a, *b);
    // The bias is the mean of m noisy trials per point, whose own noise (1 / m of the noise's
    // covariance) adds E = pose-level MSE / m to the squared error of X from it: removed.
    const double inflation = std::sqrt(std::max(1.0, 1.0 + std::pow(test::Rms(*c) / test::Rms(*b), 2) - inverse_m));
    ::testing::Test::RecordProperty(std::string(name) + "_image", std::to_string(test::Rms(*a)));
    ::testing::Test::RecordProperty(std::string(name) + "_pose", std::to_string(test::Rms(*b)));
    ::testing::Test::RecordProperty(std::string(name) + "_ratio", std::to_string(ratio));
    ::testing::Test::RecordProperty(std::string(name) + "_ratio_standard_error", std::to_string(se));
    ::testing::Test::RecordProperty(std::string(name) + "_bias_inflation", std::to_string(inflation));
    if (!test::kSanitized) {
      EXPECT_LT(se, 0.2 / 2.5) << name << ": too few trials for the 20 % bound to mean anything";
    }
    if (sc.upper_only) {
      EXPECT_LT(ratio, 1.0 + test::AgreementBound(se)) << name << ": image level " << test::Rms(*a) << ", pose level "
                                                       << test::Rms(*b) << " (deg or mm)";
    } else {
      EXPECT_NEAR(ratio, 1.0, test::AgreementBound(se)) << name << ": image level " << test::Rms(*a) << ", pose level "
                                                        << test::Rms(*b) << " (deg or mm)";
    }
    EXPECT_LT(inflation, 1.1) << name << ": the error of X from the bias alone is " << test::Rms(*c);
  }
}

// Circle grids: a circle's image centroid is not the image of its centre under perspective (0.04-
// 0.09 px for 15 mm circles at 0.4-0.6 m, docs/DETECTION.md); with the diameter given, the pose
// estimate corrects it (target_pose.h correct_circle_perspective), and the inflation bound below
// checks that what is left is small against the noise.
TEST(TargetImageVsPose, AsymmetricCircleGridPark) {
  // 4x11 asymmetric grid, 20 mm unit (centres 28 mm apart diagonally, 14 mm circles), 640x480,
  // f = 600 px: circles of 14-28 px diameter. K = 90, M = 10 K.
  RunScenario({"circles-asym:4x11:0.02", 8.0, 90, 18, std::nullopt, 0, 0.014}, 31);
}

TEST(TargetImageVsPose, SymmetricLightOnDarkCircleGridPark) {
  RunScenario({"circles:7x5:0.03:light-on-dark", 8.0, 90, 18, std::nullopt, 0, 0.015}, 32);
}

// The corners at the saddle of the smoothed junction (charuco.h): their mean error over the
// trials is 0.005 px RMS against 0.031 px of noise (docs/IMAGES_AND_DEPTH.md has the figures).
TEST(TargetImageVsPose, CharucoPartialViewsPark) {
  // A 12x9 ChArUco board of 30 mm squares (0.36 x 0.27 m) of which the scene keeps only the
  // 0.15 x 0.12 m around its first corners in view: most views show part of the board.
  RunScenario({"charuco:DICT_5X5_250:12x9:0.03:0.022", 8.0, 90, 18, BoardSpec{6, 5, 0.03}, 4, 0}, 33);
}

TEST(TargetImageVsPose, AprilTagGridPark) {
  // 4x3 tag36h11 tags of 40 mm, 12 mm apart (0.196 x 0.144 m): 48 corners per view.
  Scenario sc{"apriltag:tag36h11:4x3:0.04:0.012", 8.0, 90, 18, std::nullopt, 0, 0};
  sc.upper_only = true;
  sc.per_point_noise = true;
  RunScenario(sc, 34);
}

TEST(TargetImageVsPose, SingleAprilTagPark) {
  // One 100 mm tag36h11 tag (12.5 mm code cells, 12-19 px at 0.4-0.6 m): its 4 corners per view.
  // The two-sided bound with each view's sigma, which the grid's correlated corners do not meet
  // (file comment), holds for one tag: measured ratios 1.10 / 1.05 (docs/IMAGES_AND_DEPTH.md).
  RunScenario({"apriltag:tag36h11:0.1", 8.0, 90, 18, std::nullopt, 0, 0}, 35);
}

}  // namespace
}  // namespace handeye
