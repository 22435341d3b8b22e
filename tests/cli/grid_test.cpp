// Seed 002 commands: handeye plan --method grid, handeye simulate --scenario jia2024 + calibrate
// --method grid, handeye repeatability, and the grid method on the real rwhe-kuka1 stops.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "cli_helpers.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(GridCli, PlanWritesPosesAndCsvAndFlagsPosesOutOfView) {
  const std::string root = test::ScratchDir("grid_plan");
  const Pose start = MakePose(ExpSO3(Eigen::Vector3d(3.1, 0.0, 0.0)), Eigen::Vector3d(0.5, 0.1, 0.35));
  io::WriteVispPoseYaml(root + "/start.yaml", start);
  const test::CliRun r = RunCli({"plan", "--method", "grid", "--start", root + "/start.yaml", "--step",
                                 "20mm", "--beta-deg", "8", "--out", root + "/plan"});
  ASSERT_EQ(r.code, 0) << r.err;
  // 27 grid poses + 6 rotations; one pose file each and a header + one CSV row each.
  EXPECT_EQ(CountLines(test::ReadText(root + "/plan/plan.csv")), 1 + 33);
  EXPECT_TRUE(test::IsNearPose(io::ReadVispPoseYaml(root + "/plan/pose_fPe_1.yaml"), start, 1e-12, 1e-12));
  EXPECT_TRUE(fs::exists(root + "/plan/pose_fPe_33.yaml"));
  EXPECT_NE(r.out.find("no view check"), std::string::npos) << r.out;

  // With the view check and a compensation estimate: 5 more poses, the 40-deg rotations flagged.
  const Pose mount = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, -0.05, 0.02));
  io::WriteVispPoseYaml(root + "/eMc.yaml", mount);
  const Pose cam_from_target = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.1, -0.07, 0.35));
  io::WriteVispPoseYaml(root + "/cPo.yaml", cam_from_target);
  test::WriteText(root + "/camera.yaml",
                  "%YAML:1.0\nimage_width: 1280\nimage_height: 1024\ncamera_matrix: !!opencv-matrix\n"
                  "  rows: 3\n  cols: 3\n  dt: d\n  data: [2000, 0, 640, 0, 2000, 512, 0, 0, 1]\n"
                  "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n"
                  "  data: [0, 0, 0, 0, 0]\n");
  const test::CliRun v = RunCli({"plan", "--start", root + "/start.yaml", "--beta-deg", "40", "--estimate",
                                 root + "/eMc.yaml", "--start-target", root + "/cPo.yaml", "--intrinsics",
                                 root + "/camera.yaml", "--board", "9x7", "--square", "12mm", "--out",
                                 root + "/plan2"});
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(CountLines(test::ReadText(root + "/plan2/plan.csv")), 1 + 38);
  EXPECT_NE(v.out.find("would leave the board out of view"), std::string::npos) << v.out;
  EXPECT_EQ(v.out.find(" 0 pose(s)"), std::string::npos) << v.out;
  EXPECT_NE(test::ReadText(root + "/plan2/plan.csv").find("compensation"), std::string::npos);
}

TEST(GridCli, PlanBadInput) {
  const std::string root = test::ScratchDir("grid_plan_bad");
  io::WriteVispPoseYaml(root + "/start.yaml", Pose::Identity());
  const test::CliRun m = RunCli({"plan", "--method", "tsai", "--start", root + "/start.yaml", "--out", root + "/o"});
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("--method tsai: without --next or --tolerance, plan writes the motion set of the grid method"), std::string::npos) << m.err;
  const test::CliRun s = RunCli({"plan", "--start", root + "/missing.yaml", "--out", root + "/o"});
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("missing.yaml"), std::string::npos) << s.err;
  const test::CliRun b = RunCli({"plan", "--start", root + "/start.yaml", "--beta-deg", "120", "--out", root + "/o"});
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("beta_deg"), std::string::npos) << b.err;
  const test::CliRun h = RunCli({"plan", "--start", root + "/start.yaml", "--board", "9x7", "--out", root + "/o"});
  EXPECT_EQ(h.code, 2);
  EXPECT_NE(h.err.find("--start-target"), std::string::npos) << h.err;
  EXPECT_FALSE(fs::exists(root + "/o"));
}

// Noise-free would be exact; at the default 0.1 px the grid method lands within the bounds of
// tests/solvers/grid_test.cpp (p95 at 0.1 px: 0.1 deg, 0.9 mm) and with the robot errors it is
// 0.08 deg / 0.46 mm on average over 200 runs (docs/METHOD_JIA2024.md): 1 deg / 5 mm.
TEST(GridCli, SimulateJia2024ThenCalibrateWithGrid) {
  const std::string root = test::ScratchDir("grid_sim");
  const test::CliRun s = RunCli({"simulate", "--scenario", "jia2024", "--seed", "3", "--out", root + "/d"});
  ASSERT_EQ(s.code, 0) << s.err;
  ASSERT_TRUE(fs::exists(root + "/d/plan.csv"));
  ASSERT_TRUE(fs::exists(root + "/d/spread/pose_cPo_b1.yaml"));
  const test::CliRun c = RunCli({"calibrate", "--dataset", root + "/d", "--method", "grid,grid-linear", "--out", root + "/o"});
  ASSERT_EQ(c.code, 0) << c.err;
  const io::Truth truth = io::ReadTruthYaml(root + "/d/truth.yaml");
  for (const char* m : {"grid", "grid-linear"}) {
    const Pose x = test::PoseFromJson(test::ReadJson(root + "/o/" + m + "/result.json").at("flange_from_cam"));
    EXPECT_TRUE(test::IsNearPose(x, truth.flange_from_cam, 1.0 * 3.14159265358979 / 180, 0.005)) << m;
  }
}

TEST(GridCli, RepeatabilityWritesTablesAndRejectsBadMethods) {
  const std::string root = test::ScratchDir("grid_rep");
  const test::CliRun r = RunCli({"repeatability", "--scenario", "jia2024", "--runs", "5", "--methods",
                                 "grid,opencv-tsai", "--out", root + "/r"});
  ASSERT_EQ(r.code, 0) << r.err;
  // truth + grid (plan) + Tsai (plan, spread) = 4 rows per run.
  EXPECT_EQ(CountLines(test::ReadText(root + "/r/runs.csv")), 1 + 5 * 4);
  EXPECT_EQ(CountLines(test::ReadText(root + "/r/summary.csv")), 1 + 4);
  // Every touched point (50 per run, jia2024 default) of every successful row.
  EXPECT_EQ(CountLines(test::ReadText(root + "/r/touch.csv")), 1 + 5 * 4 * 50);
  EXPECT_NE(test::ReadText(root + "/r/summary.md").find("| std (5 runs) |"), std::string::npos);
  const test::CliRun bad = RunCli({"repeatability", "--runs", "5", "--methods", "grid,nope", "--out", root + "/b"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("unknown method 'nope'"), std::string::npos) << bad.err;
  const test::CliRun fp = RunCli({"repeatability", "--runs", "5", "--methods", "yang2025", "--out", root + "/b"});
  EXPECT_EQ(fp.code, 2);
  EXPECT_FALSE(fs::exists(root + "/b"));
}

// rwhe-kuka1 (PROVENANCE.md): stops 1-9, 11, 25, 26 are pure translations at identity
// orientation, 11-14 and 15/16 rotations about fixed flange origins, so the grid method fits its
// motions; there is no ground truth, so grid is compared with Park on all stops. Measured
// (handeye calibrate ... --method grid,grid-registration-circle,opencv-park): grid
// t = (262.4, 31.8, -98.4) mm, Park t = (258.1, 33.0, -103.1) mm, 6.4 mm apart; rotation vectors
// within 0.3 deg. The circle variant is rejected: no rotation group has 3 stops about one axis.
TEST(GridCli, RwheKuka1GridAgainstPark) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "rwhe-kuka1");
  const std::string root = test::ScratchDir("grid_rwhe");
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--board", "28x17", "--calibrate-intrinsics",
                                 "--method", "grid,grid-registration-circle,opencv-park", "--out", root + "/o"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json grid = test::ReadJson(root + "/o/grid/result.json");
  const nlohmann::json park = test::ReadJson(root + "/o/opencv-park/result.json");
  const Pose g = test::PoseFromJson(grid.at("flange_from_cam"));
  const Pose p = test::PoseFromJson(park.at("flange_from_cam"));
  // Park's own spread on these stops is 1.6 mm mean / 2.8 mm max; the grid method uses 16 of the
  // 27 stops. Bounds: twice the measured difference.
  EXPECT_TRUE(test::IsNearPose(g, p, 0.6 * 3.14159265358979 / 180, 0.013));
  EXPECT_LT(grid.at("target_spread").at("mean_translation_m").get<double>(), 0.004);
  EXPECT_NE(r.out.find("circle fit needs 3 or more samples rotating about one axis"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace handeye
