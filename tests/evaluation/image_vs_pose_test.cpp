// Render -> detect -> calibrate against the pose-level simulation at the same effective noise, on
// the same poses (issue 5): the errors in X must agree within 20 %.
//
// Design. One scene (poses and truth) per scenario. Image level: K renders of every view with
// fresh sensor noise (and fresh depth frames), detected by seed 000's Harris path, depth read
// around each corner; the effective noise is measured on the detections themselves (corner error
// per axis against the true projection; depth error against the true z). Pose level: the same
// true measurements perturbed by Gaussian noise of exactly those effective sigmas (the model of
// lib/sim: pixels iid per axis, z + sigma_z(z) n with sigma_z growing as z^2), then the same
// solver. The statistic is the RMS over trials of the rotation and translation errors of X.
//
// Tolerance. With K image trials the RMS of a 3-D error vector has 3K degrees of freedom, a
// relative standard error of 1 / sqrt(6 K); K = 10 gives 12.9 %; the pose level uses 10 K trials
// (4.1 %). Their ratio has a standard error of 13.5 %, so the 20 % bound is only 1.5 of
// those: a weak test, kept small for the CI budget (each image trial renders and detects 8 views).
// The seeds are fixed, so the result is deterministic; the measured ratios (0.8-0.95 at K = 24,
// image level slightly better) are in docs/IMAGES_AND_DEPTH.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <tuple>
#include <random>

#include "handeye/detection/depth.h"
#include "handeye/detection/harris.h"
#include "handeye/detection/target_pose.h"
#include "handeye/sim/random.h"
#include "handeye/sim/render.h"
#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/registry.h"
#include "image_vs_pose_stats.h"

namespace handeye {
namespace {

constexpr int kImageTrials = 10;
constexpr int kPoseTrials = 10 * kImageTrials;
constexpr double kRadToDeg = 180.0 / M_PI;

struct ErrorStats {
  double ss_rot = 0, ss_trans = 0;
  int n = 0;
  void Add(const Pose& x, const Pose& truth) {
    ss_rot += std::pow(RotationDistanceRad(x, truth) * kRadToDeg, 2);
    ss_trans += std::pow(TranslationDistanceM(x, truth), 2);
    ++n;
  }
  double rot_deg() const { return std::sqrt(ss_rot / n); }
  double trans_m() const { return std::sqrt(ss_trans / n); }
};

CameraIntrinsics HalfD405() { return sim::D405ColourCamera().Scaled(0.5); }

void ExpectAgree(const ErrorStats& image, const ErrorStats& pose) {
  const double rot_ratio = image.rot_deg() / pose.rot_deg();
  const double trans_ratio = image.trans_m() / pose.trans_m();
  ::testing::Test::RecordProperty("rotation_ratio", std::to_string(rot_ratio));
  ::testing::Test::RecordProperty("translation_ratio", std::to_string(trans_ratio));
  EXPECT_NEAR(rot_ratio, 1.0, 0.2) << "image " << image.rot_deg() << " deg, pose level " << pose.rot_deg();
  EXPECT_NEAR(trans_ratio, 1.0, 0.2) << "image " << 1e3 * image.trans_m() << " mm, pose level "
                                     << 1e3 * pose.trans_m();
}

TEST(ImageVsPoseLevel, Seed000DepthScenarioMethodB) {
  // Seed 000's scenario at 640x360, 8 stations, every corner a fixed point, one depth frame per
  // trial (averaging is tested on its own). Method B (SVD + LM, no screening) so that both levels
  // solve the same least-squares problem.
  sim::Yang2025Options o;
  o.train_samples = 8;
  o.test_samples = 0;
  o.camera = HalfD405();
  o.point_ids = sim::AllCornerIds(o.board);
  std::mt19937_64 rng(21);
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
  const MethodInfo* method = FindMethod("method-b");
  ASSERT_NE(method, nullptr);
  sim::DepthRenderOptions depth;
  depth.scale_m_per_unit = 1e-4;
  depth.noise_fraction_at_half_m = o.depth_noise_fraction;
  sim::ImageRenderOptions image;
  image.noise_sigma_dn = 3.0;
  const std::vector<Eigen::Vector3d> corners = o.board.CornersInTarget();

  ErrorStats img;
  double ss_px = 0, ss_zrel = 0;
  int n_px = 0, n_z = 0;
  for (int t = 0; t < kImageTrials; ++t) {
    std::vector<FixedPointSample> samples;
    for (const FixedPointSample& s : scene.train_true) {
      const Pose& c = *s.cam_from_target;
      const cv::Mat im = sim::RenderBoardImage(o.camera, o.board, c, image, rng);
      const cv::Mat d = sim::RenderDepthImage(o.camera, c, depth, rng);
      const detection::CornerDetection det = detection::DetectChessboardHarris(im, o.board);
      ASSERT_TRUE(det.found) << det.reason;
      FixedPointSample f;
      f.id = s.id;
      f.base_from_flange = s.base_from_flange;
      for (std::size_t k = 0; k < corners.size(); ++k) {
        const Eigen::Vector3d p_true = c * corners[k];
        const Eigen::Vector2d e = det.corners_px[k] - o.camera.Project(p_true);
        ss_px += e.squaredNorm();
        n_px += 2;
        const detection::DepthReading r = detection::ReadDepthAt(d, depth.scale_m_per_unit, det.corners_px[k]);
        if (!r.ok) continue;  // a hole at a corner drops that point, as `handeye detect` does
        const double z_true = sim::TrueDepthM(o.camera, c, det.corners_px[k].x(), det.corners_px[k].y());
        ss_zrel += std::pow((r.z_m - z_true) / sim::DepthSigmaM(depth, z_true), 2);
        ++n_z;
        f.points.push_back({static_cast<int>(k), detection::DeprojectPixel(o.camera, det.corners_px[k], r.z_m)});
      }
      samples.push_back(std::move(f));
    }
    const HandEyeResult r = method->solve_points(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    img.Add(r.flange_from_cam, scene.flange_from_cam);
  }
  const double sigma_px = std::sqrt(ss_px / n_px);
  const double depth_factor = std::sqrt(ss_zrel / n_z);  // effective sigma_z / model sigma_z
  ::testing::Test::RecordProperty("effective_pixel_sigma_px", std::to_string(sigma_px));
  ::testing::Test::RecordProperty("effective_depth_factor", std::to_string(depth_factor));
  // The window fit shrinks the per-pixel depth noise somewhat (correlated field); it cannot grow it.
  EXPECT_LT(depth_factor, 1.05);
  EXPECT_GT(depth_factor, 0.3);

  ErrorStats pose;
  for (int t = 0; t < kPoseTrials; ++t) {
    std::vector<FixedPointSample> samples;
    for (const FixedPointSample& s : scene.train_true) {
      FixedPointSample f;
      f.id = s.id;
      f.base_from_flange = s.base_from_flange;
      for (std::size_t k = 0; k < corners.size(); ++k) {
        const Eigen::Vector3d p_true = *s.cam_from_target * corners[k];
        const Eigen::Vector2d px = o.camera.Project(p_true) + sigma_px * Eigen::Vector2d(sim::StandardNormal(rng), sim::StandardNormal(rng));
        const double z = p_true.z() + depth_factor * sim::DepthSigmaM(depth, p_true.z()) * sim::StandardNormal(rng);
        f.points.push_back({static_cast<int>(k), detection::DeprojectPixel(o.camera, px, z)});
      }
      samples.push_back(std::move(f));
    }
    const HandEyeResult r = method->solve_points(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    pose.Add(r.flange_from_cam, scene.flange_from_cam);
  }
  ExpectAgree(img, pose);
}

TEST(ImageVsPoseLevel, PlainEyeInHandScenePark) {
  // The plain scene (9x6 board) at 320x240 (f = 300 px, squares of 13-25 px: a quarter of the
  // pixels of the default camera, so twice the trials fit the budget), 8 stations, sensor noise
  // 8 DN, constant lighting (random lighting makes the noise differ between views, which a single
  // pooled sigma would not model); PnP on the detected corners, Park-Martin. Pose level: the true
  // corners plus iid noise of the measured sigma, the same PnP, the same solver. 2K image trials;
  // the ratio's standard error (image_vs_pose_stats.h) is recorded.
  //
  // Why the ratio sits above 1 here (1.16 / 1.15 with these seeds): a fixed per-view
  // renderer/detector bias would do it, so the noise-free detection of every view is subtracted
  // from the same trials' detections ("debiased": paired, the same noise) and solved again. The
  // bias is 0.005 px RMS (0.0135 px in the worst view) against 0.021 px of noise; the error of X
  // it causes raises the expected RMS by 1.6 % (rotation) and 2.8 % (translation) (asserted
  // below 10 %): it is not the cause. With HANDEYE_IMAGE_VS_POSE_TRIALS=60
  // (docs/IMAGES_AND_DEPTH.md section 3) the ratios are 1.04 / 1.02 with a standard error of
  // 8.7 %: the 1.16 of 20 trials (standard error 15 %) is the sampling error of the image level.
  sim::SceneOptions o;
  o.samples = 8;
  o.camera = sim::DefaultCamera();
  o.camera.width_px = 320;
  o.camera.height_px = 240;
  o.camera.fx_px = o.camera.fy_px = 300;
  o.camera.cx_px = 159.5;
  o.camera.cy_px = 119.5;
  std::mt19937_64 rng(22);
  const sim::Scene scene = sim::SynthesizeScene(o, rng);
  const MethodInfo* method = FindMethod("opencv-park");
  ASSERT_NE(method, nullptr);
  sim::ImageRenderOptions image;
  image.noise_sigma_dn = 8.0;
  const int trials = std::getenv("HANDEYE_IMAGE_VS_POSE_TRIALS") ? std::atoi(std::getenv("HANDEYE_IMAGE_VS_POSE_TRIALS"))
                                                                 : 2 * kImageTrials;
  ASSERT_GE(trials, 2);

  // The part of the corner error that is the same in every trial: the noise-free detection.
  std::vector<std::vector<Eigen::Vector2d>> bias;
  double ss_bias = 0;
  int n_bias = 0;
  for (const sim::SimSample& s : scene.samples) {
    const detection::CornerDetection det =
        detection::DetectChessboardHarris(sim::RenderBoardImage(o.camera, o.board, s.cam_from_target_true, {}, rng), o.board);
    ASSERT_TRUE(det.found) << det.reason;
    bias.emplace_back();
    for (std::size_t k = 0; k < det.corners_px.size(); ++k) {
      bias.back().push_back(det.corners_px[k] - s.corners_px_true[k]);
      ss_bias += bias.back().back().squaredNorm();
      n_bias += 2;
    }
  }

  test::XErrors img, debiased;
  double ss_px = 0;
  int n_px = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<PoseSample> samples, samples_debiased;
    for (std::size_t v = 0; v < scene.samples.size(); ++v) {
      const sim::SimSample& s = scene.samples[v];
      const cv::Mat im = sim::RenderBoardImage(o.camera, o.board, s.cam_from_target_true, image, rng);
      const detection::CornerDetection det = detection::DetectChessboardHarris(im, o.board);
      ASSERT_TRUE(det.found) << det.reason;
      std::vector<Eigen::Vector2d> corrected = det.corners_px;
      for (std::size_t k = 0; k < det.corners_px.size(); ++k) {
        ss_px += (det.corners_px[k] - s.corners_px_true[k]).squaredNorm();
        n_px += 2;
        corrected[k] -= bias[v][k];
      }
      const detection::TargetPoseEstimate est = detection::EstimateTargetPose(det.corners_px, o.board, o.camera);
      const detection::TargetPoseEstimate est_d = detection::EstimateTargetPose(corrected, o.board, o.camera);
      ASSERT_TRUE(est.ok && est_d.ok) << est.reason << est_d.reason;
      samples.push_back({s.id, s.base_from_flange, est.cam_from_target});
      samples_debiased.push_back({s.id, s.base_from_flange, est_d.cam_from_target});
    }
    const HandEyeResult r = method->solve(samples, SolverOptions{});
    const HandEyeResult rd = method->solve(samples_debiased, SolverOptions{});
    ASSERT_TRUE(r.usable() && rd.usable()) << r.message << rd.message;
    img.Add(r.flange_from_cam, scene.flange_from_cam);
    debiased.Add(rd.flange_from_cam, scene.flange_from_cam);
  }
  const double sigma_px = std::sqrt(ss_px / n_px);
  ::testing::Test::RecordProperty("effective_pixel_sigma_px", std::to_string(sigma_px));
  ::testing::Test::RecordProperty("noise_free_corner_rms_px", std::to_string(std::sqrt(ss_bias / n_bias)));
  // What the bias can do to the statistic: its own error of X (the noise-free views, solved)
  // adds as a fixed vector to the random error, so it raises the expected RMS^2 by |b_X|^2, a
  // factor sqrt(1 + |b_X|^2 / RMS_debiased^2) on the RMS. It must stay below half the 20 % bound
  // for the bias not to be what separates the levels. The paired debiased ratio is recorded too
  // (its own scatter, from the cross term 2 b_X . mean error, is a few per cent at 20 trials).
  std::vector<PoseSample> clean_samples;
  for (std::size_t v = 0; v < scene.samples.size(); ++v) {
    std::vector<Eigen::Vector2d> c = scene.samples[v].corners_px_true;
    for (std::size_t k = 0; k < c.size(); ++k) c[k] += bias[v][k];
    clean_samples.push_back({scene.samples[v].id, scene.samples[v].base_from_flange,
                             detection::EstimateTargetPose(c, o.board, o.camera).cam_from_target});
  }
  test::XErrors bias_x;
  bias_x.Add(method->solve(clean_samples, SolverOptions{}).flange_from_cam, scene.flange_from_cam);
  for (const auto& [name, a, b, c] : {std::make_tuple("rotation", &img.rot_deg, &debiased.rot_deg, &bias_x.rot_deg),
                                      std::make_tuple("translation", &img.trans_mm, &debiased.trans_mm, &bias_x.trans_mm)}) {
    const double inflation = std::sqrt(1.0 + std::pow(test::Rms(*c) / test::Rms(*b), 2));
    ::testing::Test::RecordProperty(std::string(name) + "_debiased_over_image", std::to_string(test::Rms(*b) / test::Rms(*a)));
    ::testing::Test::RecordProperty(std::string(name) + "_bias_inflation", std::to_string(inflation));
    EXPECT_LT(inflation, 1.1) << name << ": the noise-free error of X is " << test::Rms(*c);
  }

  test::XErrors pose;
  for (int t = 0; t < 10 * trials; ++t) {
    sim::Scene noisy = scene;
    sim::NoiseOptions noise;
    noise.pixel_sigma_px = sigma_px;
    sim::AddNoise(noise, rng, &noisy);
    std::vector<PoseSample> samples;
    for (const sim::SimSample& s : noisy.samples) {
      const detection::TargetPoseEstimate est = detection::EstimateTargetPose(s.corners_px, o.board, o.camera);
      ASSERT_TRUE(est.ok) << est.reason;
      samples.push_back({s.id, s.base_from_flange, est.cam_from_target});
    }
    const HandEyeResult r = method->solve(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    pose.Add(r.flange_from_cam, scene.flange_from_cam);
  }
  ::testing::Test::RecordProperty("rotation_ratio_standard_error", std::to_string(test::RatioStandardError(img.rot_deg, pose.rot_deg)));
  ::testing::Test::RecordProperty("translation_ratio_standard_error", std::to_string(test::RatioStandardError(img.trans_mm, pose.trans_mm)));
  for (const auto& [name, a, b] : {std::make_tuple("rotation", &img.rot_deg, &pose.rot_deg),
                                   std::make_tuple("translation", &img.trans_mm, &pose.trans_mm)}) {
    const double ratio = test::Rms(*a) / test::Rms(*b);
    ::testing::Test::RecordProperty(std::string(name) + "_ratio", std::to_string(ratio));
    EXPECT_NEAR(ratio, 1.0, 0.2) << name << ": image " << test::Rms(*a) << ", pose level " << test::Rms(*b);
  }
}

}  // namespace
}  // namespace handeye
