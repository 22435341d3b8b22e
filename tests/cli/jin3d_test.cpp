// The fixed-point methods on real depth-camera data: jin3d-eyeinhand-d415 (Jin et al., Intel
// RealSense D415 on a Jaka Zu7, 24 ChArUco corners per sample, ../shared/datasets, read in place).
// There is no ground truth. PROVENANCE.md gives two references for the rotation of X:
//   ours: Kabsch board poses + OpenCV Park, rotation vector (-61.77, 19.73, -35.59) deg;
//   the authors' (Single3D README, same mount, single-marker recording): ZYX Euler yaw/pitch/roll
//   (-39.39, -2.96, -62.73) deg.
// PROVENANCE says they agree within 1 deg, but they are 1.53 deg apart (geodesic angle), so no
// estimate can be within 1 deg of the first without being up to 2.5 deg from the second. The
// fixed-point methods land 0.5 deg from the authors' value and 1.65 deg from ours (recorded run,
// 2026-12-13). The test asserts 1 deg against the authors' value and 2 deg against ours.
// Every method that runs is scored by the
// ground-truth-free metrics of DESIGN.md section 7 (spread of the corners in the base frame,
// 5-fold prediction error), recorded as test properties and printed.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "cli_helpers.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/crossval.h"
#include "handeye/io/dataset.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"

namespace handeye {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

TEST(Jin3d, PointMethodsMatchTheReferenceRotationAndReportTheirSpread) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "jin3d-eyeinhand-d415");
  const std::string out = test::ScratchDir("jin3d") + "/out";
  // No manifest, no flags: the layout, the units (mm) and the Euler convention (zyx) are detected.
  const test::CliRun cal = test::RunCli({"calibrate", "--dataset", data, "--out", out});
  ASSERT_EQ(cal.code, 0) << cal.err;
  EXPECT_NE(cal.out.find("(jin3d, eye-in-hand): 75 samples, 29 with fixed points"), std::string::npos) << cal.out;
  const test::CliRun ev = test::RunCli({"evaluate", "--dataset", data, "--result", out, "--ground-truth-free"});
  ASSERT_EQ(ev.code, 0) << ev.err;
  std::printf("%s", ev.out.c_str());
  const nlohmann::json e = test::ReadJson(out + "/evaluation.json");

  const Eigen::Matrix3d ours = ExpSO3(kDegToRad * Eigen::Vector3d(-61.77, 19.73, -35.59));
  const Eigen::Matrix3d authors = (Eigen::AngleAxisd(-39.39 * kDegToRad, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(-2.96 * kDegToRad, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(-62.73 * kDegToRad, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
  ASSERT_NEAR(RotationDistanceRad(ours, authors) / kDegToRad, 1.53, 0.01);
  std::map<std::string, double> cv_mm;
  int ran = 0;
  for (const MethodInfo& m : Methods()) {
    if (m.needs_plan) continue;  // not in --method all
    SCOPED_TRACE(m.name);
    const nlohmann::json j = test::ReadJson(out + "/" + m.name + "/result.json");
    if (m.input == MethodInput::kTargetPoses || m.input == MethodInput::kCorners || m.name == "method-a") {
      // The folder has no target poses: reported, not an error.
      EXPECT_EQ(j.at("status"), "not-run");
      EXPECT_NE(j.at("message").get<std::string>().find("target poses"), std::string::npos);
      continue;
    }
    ++ran;
    ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
    const Pose x = test::PoseFromJson(j.at("flange_from_cam"));
    const double rot_deg = RotationDistanceRad(x.linear(), ours) / kDegToRad;
    const double rot_authors_deg = RotationDistanceRad(x.linear(), authors) / kDegToRad;
    EXPECT_LT(rot_authors_deg, 1.0) << "rotation off the authors' reference by " << rot_authors_deg << " deg";
    EXPECT_LT(rot_deg, 2.0) << "rotation off the Kabsch + Park reference by " << rot_deg << " deg";
    // All 24 corner ids are used as fixed points.
    EXPECT_EQ(j.at("point_spread").at("points"), 24);
    nlohmann::json metrics;
    for (const auto& em : e.at("methods"))
      if (em.at("method") == m.name) metrics = em;
    ASSERT_FALSE(metrics.is_null());
    ASSERT_TRUE(metrics.at("cross_validation").at("ok").get<bool>()) << metrics.at("cross_validation");
    const double spread_mm = 1000.0 * metrics.at("point_spread").at("mean_distance_m").get<double>();
    const double cv = 1000.0 * metrics.at("cross_validation").at("mean_m").get<double>();
    cv_mm[m.name] = cv;
    ::testing::Test::RecordProperty(m.name + "_rotation_vs_kabsch_park_deg", std::to_string(rot_deg));
    ::testing::Test::RecordProperty(m.name + "_rotation_vs_authors_deg", std::to_string(rot_authors_deg));
    ::testing::Test::RecordProperty(m.name + "_spread_mean_mm", std::to_string(spread_mm));
    ::testing::Test::RecordProperty(m.name + "_cv5_mean_mm", std::to_string(cv));
    std::printf("jin3d %-12s rotation vs Kabsch+Park %.3f deg, vs authors %.3f deg, spread %.3f mm, "
                "5-fold prediction error %.3f mm\n",
                m.name.c_str(), rot_deg, rot_authors_deg, spread_mm, cv);
    // PROVENANCE: a base-frame spread of 2.9 mm mean for Park on Kabsch board poses; a sound
    // fixed-point calibration is of that order.
    EXPECT_LT(spread_mm, 4.0);
    EXPECT_LT(cv, 5.0);
  }
  EXPECT_GE(ran, 1);
  // closed-loop's screening on real data (docs/METHOD_YANG2025.md sections 3, 10 and 11): every
  // sample of this recording carries a per-frame error the per-point noise model does not have.
  // The chi-square test alone removed 17 of the 29 samples; with the robust comparison of the
  // samples against each other, and the noise levels fitted to the residuals, it keeps all but
  // at most the one whose statistic stands out.
  const nlohmann::json cl = test::ReadJson(out + "/closed-loop/result.json");
  EXPECT_GE(cl.at("residuals").size(), 28u) << cl.at("message");  // one per accepted sample
  // Its point test removes single corners under the configured levels (recorded run: 6 of
  // samples 25 and 44), and re-admits every one under the weighting chosen for the data: no
  // observation of a kept sample is lost.
  ASSERT_TRUE(cl.contains("rejected_observations")) << cl.at("message");
  EXPECT_TRUE(cl.at("rejected_observations").empty()) << cl.at("rejected_observations");
  // The configured (D405-like) proportions do not fit this D415 recording: the likelihood-ratio
  // test rejects them (recorded run: 378 against 13.8) and closed-loop fits the levels to the data.
  const nlohmann::json nm = cl.at("noise_model");
  EXPECT_TRUE(nm.at("configured_rejected").get<bool>()) << nm;
  EXPECT_GT(nm.at("likelihood_ratio").get<double>(), nm.at("threshold").get<double>()) << nm;
  ::testing::Test::RecordProperty("closed_loop_noise_model", nm.at("message").get<std::string>());
  ::testing::Test::RecordProperty("closed_loop_minus_yang2025_cv5_mm",
                                  std::to_string(cv_mm["closed-loop"] - cv_mm["yang2025"]));
  // closed-loop's 5-fold prediction error must be no worse than yang2025's. The sample
  // means of the residuals hold an error shared by each frame's 24 corners (recorded statistic
  // 4680 against 130, 84 dof), so closed-loop weights by the lower internal 5-fold error, equal
  // weights (docs/METHOD_YANG2025.md section 11). Recorded run: 2.017 against 2.021 mm, paired
  // per held-out sample -0.013 +- 0.005 mm^2, closed-loop better on 17 of 29. Asserted: the
  // criterion as a number, and the paired difference (held-out image by held-out image, so the
  // error common to both cancels) not positive beyond 1 standard error.
  EXPECT_TRUE(nm.at("shared_error").at("detected").get<bool>()) << nm;
  EXPECT_EQ(nm.at("weighting"), "isotropic") << nm;
  EXPECT_LE(cv_mm["closed-loop"], cv_mm["yang2025"]);
  const io::Dataset dataset = io::LoadDataset(data);
  const evaluation::DatasetInputs in = evaluation::PrepareInputs(dataset, {}, false, true);
  ASSERT_TRUE(in.points.has_value()) << in.no_points;
  SolverOptions options;
  options.setup = dataset.setup;
  options.fixed_point->focal_px = dataset.camera ? dataset.camera->fx_px : options.fixed_point->focal_px;
  const evaluation::CrossValidationResult cv_cl =
      evaluation::CrossValidate(in.points->samples, FindMethod("closed-loop")->solve_points, options);
  const evaluation::CrossValidationResult cv_yang =
      evaluation::CrossValidate(in.points->samples, FindMethod("yang2025")->solve_points, options);
  ASSERT_TRUE(cv_cl.ok && cv_yang.ok) << cv_cl.message << " / " << cv_yang.message;
  // The library run is the command's run.
  EXPECT_NEAR(1e3 * cv_cl.mean_m, cv_mm["closed-loop"], 1e-9);
  EXPECT_NEAR(1e3 * cv_yang.mean_m, cv_mm["yang2025"], 1e-9);
  const evaluation::PairedComparison paired = evaluation::ComparePerSample(cv_cl, cv_yang);
  ASSERT_TRUE(paired.ok) << paired.message;
  std::printf("jin3d closed-loop - yang2025: paired MSE difference %.4f +- %.4f mm^2 over %d held-out "
              "samples (closed-loop better on %d)\n",
              1e6 * paired.mean_difference_m2, 1e6 * paired.standard_error_m2, paired.samples,
              paired.a_better);
  ::testing::Test::RecordProperty("closed_loop_minus_yang2025_paired_mm2",
                                  std::to_string(1e6 * paired.mean_difference_m2) + " +- " +
                                      std::to_string(1e6 * paired.standard_error_m2));
  EXPECT_LT(paired.mean_difference_m2, paired.standard_error_m2);
}

}  // namespace
}  // namespace handeye
