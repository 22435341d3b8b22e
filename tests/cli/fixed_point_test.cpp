// The fixed-point side of the handeye command end to end: simulate --scenario yang2025 ->
// calibrate (dispatch on the methods' input) -> evaluate, and the four-point tcp command
// (docs/CLI_FIXED_POINT.md).
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <random>

#include "cli_helpers.h"
#include "handeye/io/file_util.h"
#include "handeye/io/points.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

std::vector<const MethodInfo*> PointMethods() {
  std::vector<const MethodInfo*> m;
  for (const MethodInfo& info : Methods())
    if (info.input == MethodInput::kFixedPoints) m.push_back(&info);
  return m;
}

TEST(FixedPointCli, HelpOfTheNewCommands) {
  for (const char* sub : {"tcp", "evaluate"}) {
    const test::CliRun h = RunCli({sub, "--help"});
    EXPECT_EQ(h.code, 0) << sub;
    EXPECT_NE(h.out.find("--"), std::string::npos) << sub << ": " << h.out;
  }
}

// Noise-free scenario through the files: every method (point methods from the point files,
// pose methods from the pose_cPo files) recovers X within 1e-9, and every predicted P_B of the
// test samples is on the true point.
TEST(FixedPointCli, NoiseFreeYang2025ThroughFiles) {
  ASSERT_FALSE(PointMethods().empty());
  const std::string dir = test::ScratchDir("fp_noise_free");
  const test::CliRun sim = RunCli({"simulate", "--scenario", "yang2025", "--out", dir + "/data", "--seed", "4",
                                   "--noise-px", "0", "--depth-noise", "0", "--outliers", "0", "--test-samples", "6"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_TRUE(fs::is_regular_file(dir + "/data/points_20.txt"));
  EXPECT_TRUE(fs::is_regular_file(dir + "/data/test/points_6.txt"));
  const io::Truth truth = io::ReadTruthYaml(dir + "/data/truth.yaml");
  ASSERT_EQ(truth.points_in_base.size(), 88u);  // every inner corner of the 11x8 board
  const test::CliRun cal = RunCli({"calibrate", "--dataset", dir + "/data", "--out", dir + "/out"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  std::size_t corner_methods = 0;  // need images; this scenario writes point and pose files only
  for (const MethodInfo& m : Methods()) {
    if (m.needs_plan) continue;  // not in --method all
    SCOPED_TRACE(m.name);
    const nlohmann::json j = test::ReadJson(dir + "/out/" + m.name + "/result.json");
    if (m.input == MethodInput::kCorners) {
      EXPECT_EQ(j.at("status"), "not-run");
      ++corner_methods;
      continue;
    }
    ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
    EXPECT_EQ(j.at("input"), m.input == MethodInput::kFixedPoints ? "fixed points" : "target poses");
    EXPECT_TRUE(test::IsNearPose(test::PoseFromJson(j.at("flange_from_cam")), truth.flange_from_cam, 1e-9, 1e-9));
    EXPECT_LT(j.at("point_spread").at("max_distance_m").get<double>(), 1e-9);
    // Noise-free data give nothing to warn about (a regression: yang2025 once reported a z range
    // of 1e-12 mm as above its 2 mm criterion).
    if (m.input == MethodInput::kFixedPoints) {
      EXPECT_TRUE(j.at("warnings").empty()) << j.at("warnings");
    }
  }
  const test::CliRun ev = RunCli({"evaluate", "--dataset", dir + "/data", "--result", dir + "/out"});
  ASSERT_EQ(ev.code, 0) << ev.err;
  EXPECT_NE(ev.out.find("mean [mm]"), std::string::npos) << ev.out;
  const nlohmann::json e = test::ReadJson(dir + "/out/evaluation.json");
  ASSERT_EQ(e.at("methods").size(),
            static_cast<std::size_t>(std::count_if(Methods().begin(), Methods().end(),
                                                   [](const MethodInfo& m) { return !m.needs_plan; })));
  std::size_t not_usable = 0;
  for (const auto& m : e.at("methods")) {
    SCOPED_TRACE(m.at("method").get<std::string>());
    if (!m.at("usable").get<bool>()) {  // the corner methods, which did not run
      ++not_usable;
      continue;
    }
    ASSERT_EQ(m.at("point_accuracy").at("samples").size(), 6u);
    EXPECT_LT(m.at("point_accuracy").at("mean_distance_m").get<double>(), 1e-9);
    EXPECT_LT(m.at("error_vs_truth").at("rotation_deg").get<double>(), 1e-7);
    const MethodInfo* info = FindMethod(m.at("method"));
    ASSERT_NE(info, nullptr);
    if (info->input == MethodInput::kFixedPoints) {
      ASSERT_TRUE(m.at("cross_validation").at("ok").get<bool>()) << m.at("cross_validation");
      EXPECT_LT(m.at("cross_validation").at("max_m").get<double>(), 1e-9);
    }
  }
  EXPECT_EQ(not_usable, corner_methods);
}

// The default (noisy) scenario: Table 2's columns are there and of the size the noise gives
// (depth 2.5 mm at 0.5 m: a P_B within a few mm), and the single-corner variant runs too.
TEST(FixedPointCli, NoisyYang2025EvaluateReportsTable2Columns) {
  const std::string dir = test::ScratchDir("fp_noisy");
  ASSERT_EQ(RunCli({"simulate", "--scenario", "yang2025", "--out", dir + "/data", "--seed", "7", "--points", "single"}).code, 0);
  const test::CliRun cal = RunCli({"calibrate", "--dataset", dir + "/data", "--out", dir + "/out", "--method", "yang2025,closed-loop,opencv-park"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  const test::CliRun ev = RunCli({"evaluate", "--dataset", dir + "/data", "--result", dir + "/out", "--out", dir + "/e.json"});
  ASSERT_EQ(ev.code, 0) << ev.err;
  const nlohmann::json e = test::ReadJson(dir + "/e.json");
  ASSERT_EQ(e.at("methods").size(), 3u);
  for (const auto& m : e.at("methods")) {
    SCOPED_TRACE(m.at("method").get<std::string>());
    const auto& a = m.at("point_accuracy");
    EXPECT_EQ(a.at("point_id"), 0);
    EXPECT_EQ(a.at("samples").size(), 20u);
    EXPECT_GT(a.at("mean_distance_m").get<double>(), 0.0);
    EXPECT_LT(a.at("mean_distance_m").get<double>(), 0.02);
    EXPECT_GE(a.at("variance_mm2").get<double>(), 0.0);
    EXPECT_EQ(a.at("p_in_base_range_m").size(), 3u);
  }
  // Every screening iteration is in result.json (seed 000 Fig. 6 is drawn from it): the paper's
  // rule with per-axis Z-scores of every sample, ours with its chi-square statistic and threshold.
  for (const char* method : {"yang2025", "closed-loop"}) {
    SCOPED_TRACE(method);
    const nlohmann::json j = test::ReadJson(dir + "/out/" + method + "/result.json");
    const nlohmann::json& screening = j.at("screening");
    ASSERT_GE(screening.size(), 1u);
    const nlohmann::json& first = screening.at(0);
    EXPECT_EQ(first.at("rule"), std::string(method) == "yang2025" ? "z-score" : "chi-square");
    EXPECT_EQ(first.at("samples").size(), 20u);
    for (const auto& s : first.at("samples")) {
      EXPECT_EQ(s.at("p_in_base_m").size(), 3u);
      EXPECT_GT(s.at("threshold").get<double>(), 0.0);
    }
  }
  EXPECT_TRUE(test::ReadJson(dir + "/out/opencv-park/result.json").at("screening").empty());
}

// Flange poses that touch one point from different orientations: the tcp command recovers the
// tool tip and the point, and evaluate can use its output as the true point.
TEST(FixedPointCli, TcpRecoversTheToolTipAndFeedsEvaluate) {
  const std::string dir = test::ScratchDir("fp_tcp");
  const Eigen::Vector3d tip(-0.018064, -0.017196, 0.068436), point(0.45, -0.05, 0.02);  // seed 000's t_E^T
  std::mt19937_64 rng(test::TestSeed());
  std::normal_distribution<double> n(0.0, 1.0);
  std::string text = "# x y z qx qy qz qw\n";
  for (int i = 0; i < 6; ++i) {
    Eigen::Vector3d axis;
    for (int k = 0; k < 3; ++k) axis[k] = n(rng);  // sequenced draws: the same poses on every compiler
    axis.normalize();
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(0.5, axis)).toRotationMatrix();
    const Eigen::Vector3d t = point - r * tip;
    const Eigen::Quaterniond q(r);
    text += io::FormatDouble(t.x()) + " " + io::FormatDouble(t.y()) + " " + io::FormatDouble(t.z()) + " " +
            io::FormatDouble(q.x()) + " " + io::FormatDouble(q.y()) + " " + io::FormatDouble(q.z()) + " " +
            io::FormatDouble(q.w()) + "\n";
  }
  test::WriteText(dir + "/poses.txt", text);
  const test::CliRun r = RunCli({"tcp", "--poses", dir + "/poses.txt", "--out", dir + "/tcp.yaml"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("spread"), std::string::npos) << r.out;
  const io::TcpFile tcp = io::ReadTcpYaml(dir + "/tcp.yaml");
  EXPECT_LT((tcp.p_in_flange_m - tip).norm(), 1e-9);
  EXPECT_LT((tcp.p_in_base_m - point).norm(), 1e-9);
  EXPECT_NE(test::ReadText(dir + "/tcp.yaml").find("residuals:"), std::string::npos);

  // The scenario's corner 0 is (0.45, -0.05, 0.02) in the base: the same point.
  ASSERT_EQ(RunCli({"simulate", "--scenario", "yang2025", "--out", dir + "/data", "--seed", "2", "--points", "single", "--noise-px", "0",
                    "--depth-noise", "0", "--outliers", "0", "--test-samples", "3"}).code, 0);
  fs::remove(dir + "/data/truth.yaml");
  ASSERT_EQ(RunCli({"calibrate", "--dataset", dir + "/data", "--out", dir + "/out", "--method", "closed-loop"}).code, 0);
  const test::CliRun ev = RunCli({"evaluate", "--dataset", dir + "/data", "--result", dir + "/out", "--tcp", dir + "/tcp.yaml"});
  ASSERT_EQ(ev.code, 0) << ev.err;
  const nlohmann::json e = test::ReadJson(dir + "/out/evaluation.json");
  EXPECT_LT(e.at("methods")[0].at("point_accuracy").at("mean_distance_m").get<double>(), 1e-9);
  EXPECT_FALSE(e.at("methods")[0].contains("error_vs_truth"));
}

// A dataset with point files and no target poses: `--method all` runs the point methods and
// reports the others (and Method A, which needs target poses too) as not run, with the reason.
TEST(FixedPointCli, PointOnlyDatasetRunsOnlyPointMethods) {
  const std::string dir = test::ScratchDir("fp_point_only");
  ASSERT_EQ(RunCli({"simulate", "--scenario", "yang2025", "--out", dir + "/data", "--seed", "5", "--test-samples", "0"}).code, 0);
  for (const auto& e : fs::directory_iterator(dir + "/data"))
    if (e.path().filename().string().rfind("pose_cPo_", 0) == 0) fs::remove(e.path());
  const test::CliRun cal = RunCli({"calibrate", "--dataset", dir + "/data", "--out", dir + "/out"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  for (const MethodInfo& m : Methods()) {
    if (m.needs_plan) continue;  // not in --method all
    SCOPED_TRACE(m.name);
    const nlohmann::json j = test::ReadJson(dir + "/out/" + m.name + "/result.json");
    const bool runs = m.input == MethodInput::kFixedPoints && m.name != "method-a";  // reprojection: no images
    if (runs) {
      EXPECT_TRUE(j.at("usable").get<bool>()) << j.at("message");
    } else {
      EXPECT_EQ(j.at("status"), "not-run");
      EXPECT_NE(j.at("message").get<std::string>().find("target poses"), std::string::npos) << j.at("message");
      EXPECT_NE(cal.out.find("not run: " + m.name + ": needs target poses"), std::string::npos) << cal.out;
    }
  }
  // Only target-pose methods asked for: nothing can run, exit 2 and no output.
  const test::CliRun none = RunCli({"calibrate", "--dataset", dir + "/data", "--out", dir + "/out2", "--method", "opencv-park"});
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("no method can run"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir + "/out2"));
}

// Ground-truth-free evaluation: spread and cross-validation only.
TEST(FixedPointCli, GroundTruthFreeEvaluate) {
  const std::string dir = test::ScratchDir("fp_gt_free");
  ASSERT_EQ(RunCli({"simulate", "--scenario", "yang2025", "--out", dir + "/data", "--seed", "6", "--test-samples", "0"}).code, 0);
  fs::remove(dir + "/data/truth.yaml");
  ASSERT_EQ(RunCli({"calibrate", "--dataset", dir + "/data", "--out", dir + "/out", "--method", "method-b"}).code, 0);
  const test::CliRun ev = RunCli({"evaluate", "--dataset", dir + "/data", "--result", dir + "/out/method-b", "--ground-truth-free"});
  ASSERT_EQ(ev.code, 0) << ev.err;
  const nlohmann::json e = test::ReadJson(dir + "/out/method-b/evaluation.json");
  const auto& m = e.at("methods")[0];
  EXPECT_FALSE(m.contains("point_accuracy"));
  EXPECT_GT(m.at("point_spread").at("mean_distance_m").get<double>(), 0.0);
  EXPECT_TRUE(m.at("cross_validation").at("ok").get<bool>());
  EXPECT_EQ(m.at("cross_validation").at("folds"), 5);
}

}  // namespace
}  // namespace handeye
