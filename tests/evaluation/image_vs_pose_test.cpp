// Render -> detect -> calibrate against the pose-level simulation at the same effective noise, on
// the same poses: the RMS errors of X must agree within 20 %. Seed 000's depth scenario
// (method-b from the depth read at Harris corners, 1 and 5 depth frames) and the plain eye-in-hand
// scene (Park-Martin from PnP poses); seed 002 is image_vs_pose_jia2024_test.cpp.
//
// Design. One scene (poses and truth) per scenario. Image level: K trials; in each, every view is
// observed with fresh sensor noise (and fresh depth frames), detected by seed 000's Harris path,
// depth read around each corner. The views are rendered once (image_vs_pose_views.h: the split
// renderer, over the board's crop of the camera); every trial still quantises, detects and reads
// its own noisy pixels. The effective noise is measured on the detections themselves, per view
// (corner error per axis against the true projection; depth error against the true z; the corner
// noise differs between views by up to 40 %, image_vs_pose_stats.h ViewNoise). Pose level: the
// same true measurements perturbed by Gaussian noise of exactly those effective sigmas (the model
// of lib/sim: iid per corner and axis, z + f sigma_z(z) n), then the same solver, M trials.
//
// Statistics (image_vs_pose_stats.h): the ratio image / pose level of the RMS errors has a
// relative standard error sqrt(1/(2 K d) + 1/(2 M d)), d the effective degrees of freedom of the
// error of X per trial, measured on the pose-level trials (1.6-2.0 for seed 000's method-b and
// 1.1-1.3 for the plain scene's Park: one direction dominates, so an isotropic d = 3 would
// understate the standard error). The tests assert that this is below 0.2 / 2.5 = 8 %, so the 20 % bound is 2.5
// standard errors: a true ratio of 1 passes for 99 % of seeds, a true ratio of 1.2 fails for
// half of them. Every random draw is a statement of its own, so gcc and clang build the same
// scenes (docs/IMAGES_AND_DEPTH.md, "Draw order").
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include "handeye/detection/depth.h"
#include "handeye/detection/harris.h"
#include "handeye/detection/target_pose.h"
#include "handeye/sim/random.h"
#include "handeye/sim/render.h"
#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/registry.h"
#include "image_vs_pose_stats.h"
#include "image_vs_pose_views.h"

namespace handeye {
namespace {

using test::XErrors;

// Records and asserts: the standard error of the ratio below 8 %, the ratio within 20 % of 1.
void ExpectAgree(const std::string& label, const XErrors& img, const XErrors& pose) {
  for (const auto& [name, a, b] : {std::make_tuple("rotation", &img.rot_deg, &pose.rot_deg),
                                   std::make_tuple("translation", &img.trans_mm, &pose.trans_mm)}) {
    const std::string key = label + std::string(name);
    const double ratio = test::Rms(*a) / test::Rms(*b);
    const double dof = test::EffectiveDof(*b);
    const double se = test::RatioStandardError(*a, *b);
    ::testing::Test::RecordProperty(key + "_image", std::to_string(test::Rms(*a)));
    ::testing::Test::RecordProperty(key + "_pose", std::to_string(test::Rms(*b)));
    ::testing::Test::RecordProperty(key + "_ratio", std::to_string(ratio));
    ::testing::Test::RecordProperty(key + "_dof", std::to_string(dof));
    ::testing::Test::RecordProperty(key + "_ratio_standard_error", std::to_string(se));
    if (!test::kSanitized) {
      EXPECT_LT(se, 0.2 / 2.5) << key << ": too few trials for the 20 % bound to mean anything (d = " << dof << ")";
    }
    EXPECT_NEAR(ratio, 1.0, test::AgreementBound(se)) << key << ": image level " << test::Rms(*a) << ", pose level " << test::Rms(*b)
                                 << " (deg or mm)";
  }
}

TEST(ImageVsPoseLevel, Seed000DepthScenarioMethodB) {
  // Seed 000's scenario at 640x360 (the D405 at half size; a quarter or less makes the Harris
  // refinement fail on the 8-13 px squares of the far views), 8 stations, every corner a fixed
  // point, sensor noise 3 DN, grey images (the detector works on grey). Each trial takes 5 depth
  // frames per view: the 1-frame case uses the first, the 5-frame case (seed 000 averages 5
  // readings) their average (AverageDepthAt, as `handeye detect`). Method B (SVD + LM, no
  // screening) so that both levels solve the same least-squares problem. The error of X comes
  // almost only from the depth (0.7 sigma_z = 1.75 mm at 0.5 m against 0.009 px of corner noise).
  // K = 70, M = 5 K: at d = 1.6 the standard error is 7.3 %.
  // A fifth of the trials under the sanitizers (test/budget.h, AgreementBound).
  const int kImageTrials = test::Trials(70, 14), kPoseTrials = 5 * kImageTrials;
  constexpr int kFrames = 5;
  sim::Yang2025Options o;
  o.train_samples = 8;
  o.test_samples = 0;
  o.camera = sim::D405ColourCamera().Scaled(0.5);
  o.point_ids = sim::AllCornerIds(o.board);
  std::mt19937_64 rng(21);
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
  const MethodInfo* method = FindMethod("method-b");
  ASSERT_NE(method, nullptr);
  sim::DepthRenderOptions depth;
  depth.scale_m_per_unit = 1e-4;
  depth.noise_fraction_at_half_m = o.depth_noise_fraction;
  sim::ImageRenderOptions image;
  image.colour = false;
  const double noise_dn = 3.0;
  const std::vector<Eigen::Vector3d> corners = o.board.CornersInTarget();
  std::vector<test::RenderedView> views;
  for (const FixedPointSample& s : scene.train_true)
    views.push_back(test::RenderView(o.camera, o.board, *s.cam_from_target, image, &depth));

  struct Case {
    int frames;
    XErrors img, pose;
    test::ViewNoise depth_factor;  // effective sigma_z / model sigma_z, per view
  };
  Case cases[2] = {{1, {}, {}, test::ViewNoise(views.size())}, {kFrames, {}, {}, test::ViewNoise(views.size())}};
  test::ViewNoise pixel(views.size());
  for (int t = 0; t < kImageTrials; ++t) {
    std::vector<FixedPointSample> samples[2];
    for (std::size_t v = 0; v < views.size(); ++v) {
      const FixedPointSample& s = scene.train_true[v];
      const Pose& c = views[v].cam_from_target;
      const detection::CornerDetection det = test::DetectWithFreshNoise(views[v], o.board, noise_dn, rng);
      ASSERT_TRUE(det.found) << s.id << ": " << det.reason;
      std::vector<cv::Mat> frames;
      for (int f = 0; f < kFrames; ++f) frames.push_back(sim::RenderDepthFrame(views[v].true_depth, depth, rng));
      for (auto& set : samples) set.push_back({s.id, s.base_from_flange, {}, std::nullopt});
      for (std::size_t k = 0; k < corners.size(); ++k) {
        const Eigen::Vector2d& px = det.corners_px[k];
        pixel.Add(v, (px - o.camera.Project(c * corners[k])).squaredNorm(), 2);
        const double z_true = sim::TrueDepthM(o.camera, c, px.x(), px.y());
        const Eigen::Vector2d in_crop = test::InDepthCrop(views[v], px);
        const detection::DepthReading one = detection::ReadDepthAt(frames.front(), depth.scale_m_per_unit, in_crop);
        const detection::AveragedDepth all = detection::AverageDepthAt(frames, depth.scale_m_per_unit, in_crop);
        const std::pair<bool, double> reads[2] = {{one.ok, one.z_m}, {all.ok, all.z_m}};
        for (int i = 0; i < 2; ++i) {
          if (!reads[i].first) continue;  // a hole at a corner drops that point, as `handeye detect` does
          cases[i].depth_factor.Add(v, std::pow((reads[i].second - z_true) / sim::DepthSigmaM(depth, z_true), 2), 1);
          samples[i].back().points.push_back({static_cast<int>(k), detection::DeprojectPixel(o.camera, px, reads[i].second)});
        }
      }
    }
    for (int i = 0; i < 2; ++i) {
      const HandEyeResult r = method->solve_points(samples[i], SolverOptions{});
      ASSERT_TRUE(r.usable()) << r.message;
      cases[i].img.Add(r.flange_from_cam, scene.flange_from_cam);
    }
  }
  ::testing::Test::RecordProperty("effective_pixel_sigma_px", std::to_string(pixel.Pooled()));
  ::testing::Test::RecordProperty("effective_pixel_sigma_px_views", std::to_string(pixel.Min()) + "-" + std::to_string(pixel.Max()));
  double factor[2];
  for (int i = 0; i < 2; ++i) {
    factor[i] = cases[i].depth_factor.Pooled();
    const std::string key = "effective_depth_factor_" + std::to_string(cases[i].frames) + "_frames";
    ::testing::Test::RecordProperty(key, std::to_string(factor[i]));
    ::testing::Test::RecordProperty(key + "_views", std::to_string(cases[i].depth_factor.Min()) + "-" +
                                                        std::to_string(cases[i].depth_factor.Max()));
  }
  // One frame: the window fit shrinks the per-pixel depth noise somewhat (correlated field); it
  // cannot grow it.
  EXPECT_LT(factor[0], 1.05);
  EXPECT_GT(factor[0], 0.3);
  // Averaging: independent frames, so the 5-frame error is the 1-frame error over sqrt(5) (the
  // noise model). Each factor is an RMS of K x 704 = 49 000 readings (relative standard error
  // 1 / sqrt(2 n) = 0.3 %, neighbouring corners 20 px apart are independent at a 2 px noise
  // correlation), so the ratio is known to 0.5 %; the systematic parts (16-bit rounding 0.03 mm and
  // corner error x slope 0.01 mm, against 0.78 mm) are below 0.1 %. Bound: 3 %.
  const double averaging = factor[1] * std::sqrt(static_cast<double>(kFrames)) / factor[0];
  ::testing::Test::RecordProperty("depth_averaging_ratio", std::to_string(averaging));
  EXPECT_NEAR(averaging, 1.0, 0.03);

  for (int i = 0; i < 2; ++i) {
    for (int t = 0; t < kPoseTrials; ++t) {
      std::vector<FixedPointSample> samples;
      for (std::size_t v = 0; v < views.size(); ++v) {
        const FixedPointSample& s = scene.train_true[v];
        samples.push_back({s.id, s.base_from_flange, {}, std::nullopt});
        for (std::size_t k = 0; k < corners.size(); ++k) {
          const Eigen::Vector3d p_true = *s.cam_from_target * corners[k];
          const double nu = sim::StandardNormal(rng), nv = sim::StandardNormal(rng);  // sequenced draws
          const Eigen::Vector2d px = o.camera.Project(p_true) + pixel.Sigma(v) * Eigen::Vector2d(nu, nv);
          const double z = p_true.z() + cases[i].depth_factor.Sigma(v) * sim::DepthSigmaM(depth, p_true.z()) * sim::StandardNormal(rng);
          samples.back().points.push_back({static_cast<int>(k), detection::DeprojectPixel(o.camera, px, z)});
        }
      }
      const HandEyeResult r = method->solve_points(samples, SolverOptions{});
      ASSERT_TRUE(r.usable()) << r.message;
      cases[i].pose.Add(r.flange_from_cam, scene.flange_from_cam);
    }
    SCOPED_TRACE(std::to_string(cases[i].frames) + " depth frames");
    ExpectAgree("frames_" + std::to_string(cases[i].frames) + "_", cases[i].img, cases[i].pose);
  }
}

TEST(ImageVsPoseLevel, PlainEyeInHandScenePark) {
  // The plain scene (9x6 board) at 320x240 (f = 300 px, squares of 13-25 px), 8 stations, grey
  // images with sensor noise 8 DN, constant lighting (random lighting makes the noise differ
  // between views, which a single pooled sigma would not model); PnP on the detected corners,
  // Park-Martin. Pose level: the true corners plus iid noise of the measured sigma, the same PnP,
  // the same solver. K = 90, M = 10 K: at d = 1.15 the standard error is 7.3 %.
  //
  // A fixed per-view renderer/detector bias would separate the levels, so the noise-free
  // detection of every view is subtracted from the same trials' detections ("debiased": paired,
  // the same noise) and solved again, and the error of X that the bias causes on its own (the
  // noise-free views, solved) must raise the expected RMS by less than 10 %.
  const int kImageTrials = test::Trials(90, 18), kPoseTrials = 10 * kImageTrials;  // test/budget.h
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
  image.colour = false;
  const double noise_dn = 8.0;
  std::vector<test::RenderedView> views;
  for (const sim::SimSample& s : scene.samples)
    views.push_back(test::RenderView(o.camera, o.board, s.cam_from_target_true, image, nullptr));

  // The part of the corner error that is the same in every trial: the noise-free detection.
  std::vector<std::vector<Eigen::Vector2d>> bias;
  double ss_bias = 0;
  int n_bias = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const detection::CornerDetection det = test::DetectWithFreshNoise(views[v], o.board, 0.0, rng);
    ASSERT_TRUE(det.found) << det.reason;
    bias.emplace_back();
    for (std::size_t k = 0; k < det.corners_px.size(); ++k) {
      bias.back().push_back(det.corners_px[k] - scene.samples[v].corners_px_true[k]);
      ss_bias += bias.back().back().squaredNorm();
      n_bias += 2;
    }
  }

  XErrors img, debiased;
  test::ViewNoise pixel(views.size());
  for (int t = 0; t < kImageTrials; ++t) {
    std::vector<PoseSample> samples, samples_debiased;
    for (std::size_t v = 0; v < views.size(); ++v) {
      const sim::SimSample& s = scene.samples[v];
      const detection::CornerDetection det = test::DetectWithFreshNoise(views[v], o.board, noise_dn, rng);
      ASSERT_TRUE(det.found) << det.reason;
      std::vector<Eigen::Vector2d> corrected = det.corners_px;
      for (std::size_t k = 0; k < det.corners_px.size(); ++k) {
        pixel.Add(v, (det.corners_px[k] - s.corners_px_true[k]).squaredNorm(), 2);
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
  ::testing::Test::RecordProperty("effective_pixel_sigma_px", std::to_string(pixel.Pooled()));
  ::testing::Test::RecordProperty("effective_pixel_sigma_px_views", std::to_string(pixel.Min()) + "-" + std::to_string(pixel.Max()));
  ::testing::Test::RecordProperty("noise_free_corner_rms_px", std::to_string(std::sqrt(ss_bias / n_bias)));
  // The bias's own error of X adds as a fixed vector to the random error, so it raises the
  // expected RMS^2 by |b_X|^2, a factor sqrt(1 + |b_X|^2 / RMS_debiased^2) on the RMS. It must
  // stay below half the 20 % bound for the bias not to be what separates the levels. The paired
  // debiased ratio is recorded too.
  std::vector<PoseSample> clean_samples;
  for (std::size_t v = 0; v < scene.samples.size(); ++v) {
    std::vector<Eigen::Vector2d> c = scene.samples[v].corners_px_true;
    for (std::size_t k = 0; k < c.size(); ++k) c[k] += bias[v][k];
    clean_samples.push_back({scene.samples[v].id, scene.samples[v].base_from_flange,
                             detection::EstimateTargetPose(c, o.board, o.camera).cam_from_target});
  }
  XErrors bias_x;
  bias_x.Add(method->solve(clean_samples, SolverOptions{}).flange_from_cam, scene.flange_from_cam);
  for (const auto& [name, a, b, c] : {std::make_tuple("rotation", &img.rot_deg, &debiased.rot_deg, &bias_x.rot_deg),
                                      std::make_tuple("translation", &img.trans_mm, &debiased.trans_mm, &bias_x.trans_mm)}) {
    const double inflation = std::sqrt(1.0 + std::pow(test::Rms(*c) / test::Rms(*b), 2));
    ::testing::Test::RecordProperty(std::string(name) + "_debiased_over_image", std::to_string(test::Rms(*b) / test::Rms(*a)));
    ::testing::Test::RecordProperty(std::string(name) + "_bias_inflation", std::to_string(inflation));
    EXPECT_LT(inflation, 1.1) << name << ": the noise-free error of X is " << test::Rms(*c);
  }

  // Pose level: the plain scene's pixel-noise model (sim::AddNoise: iid Gaussian per corner and
  // axis) at each view's effective sigma, the same PnP.
  XErrors pose;
  for (int t = 0; t < kPoseTrials; ++t) {
    std::vector<PoseSample> samples;
    for (std::size_t v = 0; v < views.size(); ++v) {
      const sim::SimSample& s = scene.samples[v];
      std::vector<Eigen::Vector2d> noisy = s.corners_px_true;
      for (Eigen::Vector2d& c : noisy) {
        const double nu = sim::StandardNormal(rng), nv = sim::StandardNormal(rng);  // sequenced draws
        c += pixel.Sigma(v) * Eigen::Vector2d(nu, nv);
      }
      const detection::TargetPoseEstimate est = detection::EstimateTargetPose(noisy, o.board, o.camera);
      ASSERT_TRUE(est.ok) << est.reason;
      samples.push_back({s.id, s.base_from_flange, est.cam_from_target});
    }
    const HandEyeResult r = method->solve(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    pose.Add(r.flange_from_cam, scene.flange_from_cam);
  }
  ExpectAgree("", img, pose);
}

}  // namespace
}  // namespace handeye
