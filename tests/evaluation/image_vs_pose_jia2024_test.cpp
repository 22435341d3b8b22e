// Seed 002's scenario (jia2024: grid plan, space-grid method) rendered -> detected -> calibrated,
// against the scenario's own pose-level simulation at the same effective pixel noise:
// the RMS errors of X must agree within 20 %.
//
// Design. One jia2024 scene (plan, start pose, truth) with the robot's errors switched off
// (repeatability and absolute accuracy 0): a robot error is the same in both levels, so it would
// add the same bias to both and pull the ratio towards 1; without it the error of X comes from
// the camera alone, which is what is compared. The camera is the scenario's 1280x1024, f = 2000 px
// scaled by 1/4 (320x256, f = 500 px, squares of 17 px at 0.35 m) to fit the CI budget. At 0.2
// (squares of 14 px) the detector's corner errors are no longer independent across the corners
// of a view: their spatial arrangement alone raised the translation error of X by 20 % (the
// "shuffled" property below: the same errors permuted among the corners of each view give the
// pose level's RMS), a gap of the iid pose-level model, not of the noise. Env
// HANDEYE_IMAGE_VS_POSE_JIA_SCALE overrides the scale (docs/IMAGES_AND_DEPTH.md has both runs).
// Image level: every grid and rotation pose of the plan rendered at its true view with fresh
// sensor noise per trial, seed 000's Harris path (harris.h) for the corners, PnP
// (EstimateTargetPose), `grid` on the detected poses. Effective noise: the RMS per axis of the
// detected corners against the true projections, pooled over every corner, view and trial.
// Pose level: the scenario's model (jia2024.cpp Observe): the true pose perturbed by the
// first-order PnP of iid corner noise of exactly that sigma (pnp_noise.h), then the same solver.
//
// Statistics (image_vs_pose_stats.h): the effective degrees of freedom d per trial are measured
// from the pose-level trials; the ratio image / pose level has a relative standard error sqrt(1/(2 K d) + 1/(2 M d)); the test
// asserts that this is below 0.2 / 2.5, so a true ratio of 1 passes the 20 % bound in 99 % of
// seeds and a true ratio of 1.2 or 0.8 (what the bound must catch) fails in about half: the
// comparison means something. The measured values are gtest properties and in
// docs/IMAGES_AND_DEPTH.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>

#include "handeye/detection/harris.h"
#include "handeye/detection/target_pose.h"
#include "handeye/sim/jia2024.h"
#include "handeye/sim/pnp_noise.h"
#include "handeye/sim/random.h"
#include "handeye/sim/render.h"
#include "handeye/solvers/registry.h"
#include "image_vs_pose_stats.h"
#include "image_vs_pose_views.h"

namespace handeye {
namespace {

// A fifth of the trials under the sanitizers (test/budget.h, AgreementBound).
const int kImageTrials = test::Trials(45, 9);
const int kPoseTrials = 20 * kImageTrials;
using test::XErrors;

// The 9x7 board is symmetric (cols + rows even): a view may come back in the turned order.
// `handeye detect` resolves that from the robot motion (ResolveSymmetricBoard, tested in
// evaluation/image_observations and end to end in cli/detect); this test is about the noise, so
// it takes the order that matches the true projection and counts the turns. Each view is
// rendered once and observed with fresh sensor noise per trial (image_vs_pose_views.h).
detection::CornerDetection Detect(const test::RenderedView& view, double noise_dn, const sim::Jia2024Options& o,
                                  const Pose& truth, int* turned, std::mt19937_64& rng) {
  detection::CornerDetection det = test::DetectWithFreshNoise(view, o.board, noise_dn, rng);
  if (!det.found) return det;
  const Eigen::Vector2d first = o.camera.Project(truth * o.board.CornersInTarget().front());
  if ((det.corners_px.back() - first).norm() < (det.corners_px.front() - first).norm()) {
    std::reverse(det.corners_px.begin(), det.corners_px.end());
    ++*turned;
  }
  return det;
}

TEST(ImageVsPoseLevel, Seed002Jia2024GridFromRenderedImages) {
  sim::Jia2024Options o;
  const char* scale = std::getenv("HANDEYE_IMAGE_VS_POSE_JIA_SCALE");
  o.camera = sim::Jia2024Camera().Scaled(scale != nullptr ? std::atof(scale) : 0.25);
  o.repeatability_m = o.repeatability_deg = 0;
  o.absolute_offset_m = o.absolute_gradient = o.absolute_rotation_deg = 0;
  o.baseline_samples = 3;
  o.touch_points = 1;
  std::mt19937_64 rng(31);
  const sim::Jia2024Scene scene = sim::SynthesizeJia2024(o, rng);
  std::vector<const sim::Jia2024Sample*> views;
  for (std::size_t i = 0; i < scene.grid.size(); ++i)
    if (scene.plan.poses[i].role != GridRole::kCompensation) views.push_back(&scene.grid[i]);
  ASSERT_GE(views.size(), 40u);
  const MethodInfo* method = FindMethod("grid");
  ASSERT_NE(method, nullptr);
  sim::ImageRenderOptions image;
  image.colour = false;  // the detector works on grey; a grey render is a third of the work
  // 8 DN: the renderer/detector bias of the noise-free views (0.005 px RMS) must stay a small part
  // of the corner noise. At 4 DN and scale 0.2 (0.017 px of noise) it alone moved X by 0.12 mm
  // against a 0.25 mm noise RMS, raising the expected image-level RMS by 12 %; its share is
  // asserted below 10 % (bias_inflation, as in PlainEyeInHandScenePark).
  const double noise_dn = 8.0;
  const std::vector<Eigen::Vector3d> corners = o.board.CornersInTarget();
  std::vector<test::RenderedView> rendered;
  for (const sim::Jia2024Sample* s : views)
    rendered.push_back(test::RenderView(o.camera, o.board, s->cam_from_target_true, image, nullptr));

  // Noise-free: the renderer/detector pair alone, for the record (the part of the corner error
  // that is the same in every trial).
  double ss_bias = 0;
  int n_bias = 0, turned = 0;
  std::vector<PoseSample> clean_samples;  // the noise-free detections, through PnP
  {
    for (std::size_t v = 0; v < views.size(); ++v) {
      const sim::Jia2024Sample* s = views[v];
      const detection::CornerDetection det = Detect(rendered[v], 0.0, o, s->cam_from_target_true, &turned, rng);
      ASSERT_TRUE(det.found) << s->id << ": " << det.reason;
      for (std::size_t k = 0; k < corners.size(); ++k) {
        ss_bias += (det.corners_px[k] - o.camera.Project(s->cam_from_target_true * corners[k])).squaredNorm();
        n_bias += 2;
      }
      const detection::TargetPoseEstimate est = detection::EstimateTargetPose(det.corners_px, o.board, o.camera);
      ASSERT_TRUE(est.ok) << est.reason;
      clean_samples.push_back({s->id, s->base_from_flange, est.cam_from_target});
    }
  }
  XErrors bias_x;
  bias_x.Add(method->solve(clean_samples, SolverOptions{}).flange_from_cam, scene.flange_from_cam);

  XErrors img;
  test::ViewNoise pixel(views.size());
  // Each trial's corner errors per view, for the shuffle diagnostic.
  std::vector<std::vector<std::vector<Eigen::Vector2d>>> errors(kImageTrials, std::vector<std::vector<Eigen::Vector2d>>(views.size()));
  for (int t = 0; t < kImageTrials; ++t) {
    std::vector<PoseSample> samples;
    for (std::size_t v = 0; v < views.size(); ++v) {
      const sim::Jia2024Sample* s = views[v];
      const detection::CornerDetection det = Detect(rendered[v], noise_dn, o, s->cam_from_target_true, &turned, rng);
      ASSERT_TRUE(det.found) << s->id << ": " << det.reason;
      for (std::size_t k = 0; k < corners.size(); ++k) {
        errors[t][v].push_back(det.corners_px[k] - o.camera.Project(s->cam_from_target_true * corners[k]));
        pixel.Add(v, errors[t][v].back().squaredNorm(), 2);
      }
      const detection::TargetPoseEstimate est = detection::EstimateTargetPose(det.corners_px, o.board, o.camera);
      ASSERT_TRUE(est.ok) << est.reason;
      samples.push_back({s->id, s->base_from_flange, est.cam_from_target});
    }
    const HandEyeResult r = method->solve(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    img.Add(r.flange_from_cam, scene.flange_from_cam);
  }
  const double sigma_px = pixel.Pooled();
  const double bias_px = std::sqrt(ss_bias / n_bias);
  ::testing::Test::RecordProperty("effective_pixel_sigma_px", std::to_string(sigma_px));
  ::testing::Test::RecordProperty("effective_pixel_sigma_px_views", std::to_string(pixel.Min()) + "-" + std::to_string(pixel.Max()));
  ::testing::Test::RecordProperty("noise_free_corner_rms_px", std::to_string(bias_px));
  ::testing::Test::RecordProperty("views_in_turned_order", std::to_string(turned));

  // Diagnostic (recorded, not asserted): the image level's own corner errors through the
  // first-order PnP, as detected ("linear": must reproduce the image level, PnP is linear at this
  // noise) and permuted at random among the corners of each view ("shuffled": the same values
  // without their spatial arrangement, which an iid pose-level model cannot represent).
  XErrors linear, shuffled;
  for (int t = 0; t < kImageTrials; ++t) {
    std::vector<PoseSample> as_detected, permuted;
    for (std::size_t v = 0; v < views.size(); ++v) {
      std::vector<Eigen::Vector2d> e = errors[t][v];
      as_detected.push_back({views[v]->id, views[v]->base_from_flange, sim::FirstOrderPnp(o.camera, corners, views[v]->cam_from_target_true, e)});
      for (std::size_t k = e.size() - 1; k > 0; --k) std::swap(e[k], e[sim::UniformIndex(rng, k + 1)]);
      permuted.push_back({views[v]->id, views[v]->base_from_flange, sim::FirstOrderPnp(o.camera, corners, views[v]->cam_from_target_true, e)});
    }
    linear.Add(method->solve(as_detected, SolverOptions{}).flange_from_cam, scene.flange_from_cam);
    shuffled.Add(method->solve(permuted, SolverOptions{}).flange_from_cam, scene.flange_from_cam);
  }

  XErrors pose;
  std::vector<Eigen::Vector2d> noise(corners.size());
  for (int t = 0; t < kPoseTrials; ++t) {
    std::vector<PoseSample> samples;
    for (std::size_t v = 0; v < views.size(); ++v) {
      const sim::Jia2024Sample* s = views[v];
      for (auto& n : noise) {
        const double nu = sim::StandardNormal(rng), nv = sim::StandardNormal(rng);  // sequenced draws
        n = pixel.Sigma(v) * Eigen::Vector2d(nu, nv);
      }
      samples.push_back({s->id, s->base_from_flange, sim::FirstOrderPnp(o.camera, corners, s->cam_from_target_true, noise)});
    }
    const HandEyeResult r = method->solve(samples, SolverOptions{});
    ASSERT_TRUE(r.usable()) << r.message;
    pose.Add(r.flange_from_cam, scene.flange_from_cam);
  }

  for (const auto& [name, a, b, c] : {std::make_tuple("rotation", &img.rot_deg, &pose.rot_deg, &bias_x.rot_deg),
                                      std::make_tuple("translation", &img.trans_mm, &pose.trans_mm, &bias_x.trans_mm)}) {
    const bool rot = std::string(name) == "rotation";
    ::testing::Test::RecordProperty(std::string(name) + "_linear_over_image",
                                    std::to_string(test::Rms(rot ? linear.rot_deg : linear.trans_mm) / test::Rms(*a)));
    ::testing::Test::RecordProperty(std::string(name) + "_shuffled_ratio",
                                    std::to_string(test::Rms(rot ? shuffled.rot_deg : shuffled.trans_mm) / test::Rms(*b)));
    // The bias's own error of X (the noise-free views, solved) adds as a fixed vector to the random
    // error: it raises the expected RMS by sqrt(1 + |b_X|^2 / RMS^2); below 1.1, half the bound.
    const double inflation = std::sqrt(1.0 + std::pow(test::Rms(*c) / test::Rms(*b), 2));
    ::testing::Test::RecordProperty(std::string(name) + "_bias_inflation", std::to_string(inflation));
    EXPECT_LT(inflation, 1.1) << name << ": the noise-free views give an error of X of " << test::Rms(*c);
    ::testing::Test::RecordProperty(std::string(name) + "_image", std::to_string(test::Rms(*a)));
    ::testing::Test::RecordProperty(std::string(name) + "_pose", std::to_string(test::Rms(*b)));
    ::testing::Test::RecordProperty(std::string(name) + "_noise_free", std::to_string(test::Rms(*c)));
    const double ratio = test::Rms(*a) / test::Rms(*b);
    const double dof = test::EffectiveDof(*b);
    const double se = test::RatioStandardError(*a, *b);
    ::testing::Test::RecordProperty(std::string(name) + "_ratio", std::to_string(ratio));
    ::testing::Test::RecordProperty(std::string(name) + "_dof", std::to_string(dof));
    ::testing::Test::RecordProperty(std::string(name) + "_ratio_standard_error", std::to_string(se));
    if (!test::kSanitized) {
      EXPECT_LT(se, 0.2 / 2.5) << name << ": too few trials for the 20 % bound to mean anything (d = " << dof << ")";
    }
    EXPECT_NEAR(ratio, 1.0, test::AgreementBound(se)) << name << ": image level " << test::Rms(*a) << ", pose level " << test::Rms(*b)
                                 << " (deg or mm), effective sigma " << sigma_px << " px";
  }
}

}  // namespace
}  // namespace handeye
