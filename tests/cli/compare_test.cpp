// handeye compare: the report folder, not-run reasons, the Monte Carlo form, bad input, and a
// report over the real datasets in ../shared/datasets.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "cli_helpers.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::ReadJson;
using test::RunCli;

const nlohmann::json& MethodIn(const nlohmann::json& dataset, const std::string& name) {
  for (const nlohmann::json& m : dataset.at("methods"))
    if (m.at("method") == name) return m;
  throw std::runtime_error("no method " + name);
}

TEST(Compare, BundledAndPointDatasetsMakeOneReportAndSayWhereItIs) {
  const std::string root = test::ScratchDir("cli_compare_two");
  const std::string points = root + "/points";
  ASSERT_EQ(RunCli({"simulate", "--scenario", "yang2025", "--out", points, "--seed", "3", "--points", "single"}).code, 0);
  // A point dataset without target poses: the AX = XB methods and Method A cannot run on it.
  for (const auto& e : fs::directory_iterator(points))
    if (e.path().filename().string().rfind("pose_cPo_", 0) == 0) fs::remove(e.path());
  const std::string out = root + "/report";
  const test::CliRun r = RunCli({"compare", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"), "--dataset", points,
                                 "--methods", "opencv-park,yang2025,method-a", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string index = fs::absolute(out + "/index.html").lexically_normal().string();
  EXPECT_NE(r.out.find("report: " + index), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_regular_file(index));
  EXPECT_EQ(r.err, "");  // not a terminal: no progress

  const nlohmann::json s = ReadJson(out + "/summary.json");
  ASSERT_EQ(s.at("datasets").size(), 2u);
  const nlohmann::json& bundled = s.at("datasets").at(0);
  const nlohmann::json& pts = s.at("datasets").at(1);
  EXPECT_EQ(ReadJson(out + "/sim-eye-in-hand/opencv-park/result.json"), MethodIn(bundled, "opencv-park"));
  EXPECT_TRUE(MethodIn(bundled, "method-a").at("usable").get<bool>());
  const nlohmann::json& park = MethodIn(pts, "opencv-park");
  EXPECT_EQ(park.at("status"), "not-run");
  EXPECT_NE(park.at("message").get<std::string>().find("needs target poses"), std::string::npos) << park;
  EXPECT_NE(MethodIn(pts, "method-a").at("message").get<std::string>().find("besides the points"), std::string::npos);
  // Seed 000 Table 2 on the scenario's 20 test images.
  const nlohmann::json& yang = MethodIn(pts, "yang2025");
  ASSERT_TRUE(yang.at("usable").get<bool>()) << yang.at("message");
  EXPECT_EQ(yang.at("point_accuracy").at("samples").size(), 20u);
  EXPECT_NE(pts.at("test_samples").get<std::string>().find("/test"), std::string::npos);
  EXPECT_NE(test::ReadText(out + "/index.html").find("needs target poses"), std::string::npos);
}

TEST(Compare, MonteCarloFormWritesStatisticsPerMethodAndNoiseLevel) {
  const std::string out = test::ScratchDir("cli_compare_mc") + "/report";
  const test::CliRun r = RunCli({"compare", "--scenario", "yang2025", "--trials", "2", "--noise", "0.5,1",
                                 "--methods", "opencv-park,method-b", "--outliers", "0", "--out", out, "--progress"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[4/4]"), std::string::npos) << r.err;  // --progress forces it
  const nlohmann::json mc = ReadJson(out + "/summary.json").at("monte_carlo");
  EXPECT_EQ(mc.at("trials"), 2);
  ASSERT_EQ(mc.at("cells").size(), 4u);
  EXPECT_EQ(mc.at("levels").size(), 2u);
  EXPECT_GT(mc.at("levels").at(1).at("crb_translation_mm").get<double>(), mc.at("levels").at(0).at("crb_translation_mm").get<double>());
  EXPECT_TRUE(fs::is_regular_file(out + "/plots/mc-translation.svg"));
  EXPECT_TRUE(fs::is_regular_file(out + "/montecarlo.csv"));
}

class CompareRejects : public test::RejectedRunTest {
 protected:
  void SetUp() override { MakeFolders("cli_compare_"); }
  void TearDown() override { unsetenv("HANDEYE_GNUPLOT"); }
};

TEST_F(CompareRejects, BadFlagsAndDatasetsExitTwoAndWriteNothing) {
  const std::string bundled = test::BundledDatasetDir("sim-eye-in-hand");
  ExpectRejected({"compare", "--out", out_}, {"give at least one --dataset"});
  ExpectRejected({"compare", "--dataset", bundled, "--methods", "opencv-park,nope", "--out", out_}, {"unknown method 'nope'"});
  ExpectRejected({"compare", "--dataset", root_ + "/missing", "--out", out_}, {root_ + "/missing"});
  ExpectRejected({"compare", "--scenario", "yang2025", "--noise", "1,x", "--out", out_}, {"--noise", "'x' is not a number"});
  ExpectRejected({"compare", "--scenario", "yang2025", "--noise", "0", "--out", out_}, {"positive"});
  ExpectRejected({"compare", "--scenario", "yang2025", "--trials", "0", "--out", out_}, {"trials must be at least 1"});
  ExpectRejected({"compare", "--scenario", "moon", "--out", out_}, {"unknown scenario 'moon'"});
  ExpectRejected({"compare", "--dataset", bundled, "--folds", "1", "--out", out_}, {"--folds"});
}

TEST_F(CompareRejects, MissingGnuplotIsAnInternalErrorThatSaysWhatToInstall) {
  setenv("HANDEYE_GNUPLOT", "/nonexistent/gnuplot", 1);
  const test::CliRun r = RunCli({"compare", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"), "--out", out_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("gnuplot-nox"), std::string::npos) << r.err;
  EXPECT_EQ(test::ListFiles(out_), std::vector<std::string>{"earlier.txt"});
}

// The real recordings: ViSP's Franka (target poses from images; its chessboard-data.txt gives the
// board) and Jin et al.'s D415 point dataset (fixed points only, no ground truth).
TEST(CompareRealDatasets, FrankaAndJin3dReportGroundTruthFreeMetrics) {
  HANDEYE_REQUIRE_SHARED_DATASET(franka, "visp-franka-d435-2025");
  HANDEYE_REQUIRE_SHARED_DATASET(jin3d, "jin3d-eyeinhand-d415");
  const std::string out = test::ScratchDir("cli_compare_real") + "/report";
  const test::CliRun r = RunCli({"compare", "--dataset", franka, "--dataset", jin3d, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = ReadJson(out + "/summary.json");
  const nlohmann::json& f = s.at("datasets").at(0);
  const nlohmann::json& j = s.at("datasets").at(1);
  EXPECT_FALSE(f.at("truth").get<bool>());
  for (const char* m : {"opencv-park", "visp", "closed-loop"}) {
    SCOPED_TRACE(m);
    const nlohmann::json& run = MethodIn(f, m);
    ASSERT_TRUE(run.at("usable").get<bool>()) << run.at("message");
    EXPECT_FALSE(run.contains("error_vs_truth"));
    EXPECT_TRUE(run.at("cross_validation").at("ok").get<bool>()) << run.at("cross_validation");
    // PROVENANCE.md: the board corners of this recording scatter by about a millimetre in the base.
    EXPECT_LT(run.at("point_spread").at("mean_distance_m").get<double>(), 0.005);
  }
  // Park and ViSP's own solver agree to 0.2 deg / 1 mm on this recording (both within that of
  // ViSP's reference, tests/cli/real_datasets_test.cpp).
  bool found = false;
  for (const nlohmann::json& a : f.at("agreement"))
    if (a.at("a") == "opencv-park" && a.at("b") == "visp") {
      found = true;
      EXPECT_LT(a.at("rotation_deg").get<double>(), 0.4);
      EXPECT_LT(a.at("translation_m").get<double>(), 0.002);
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(MethodIn(j, "opencv-park").at("status"), "not-run");
  const nlohmann::json& cl = MethodIn(j, "closed-loop");
  ASSERT_TRUE(cl.at("usable").get<bool>()) << cl.at("message");
  EXPECT_TRUE(cl.at("cross_validation").at("ok").get<bool>());
  EXPECT_TRUE(fs::is_regular_file(out + "/plots/jin3d-eyeinhand-d415-fig8.svg"));
  EXPECT_TRUE(fs::is_regular_file(out + "/plots/visp-franka-d435-2025-overview.svg"));
}

}  // namespace
}  // namespace handeye
