// handeye compare: the report folder, not-run reasons, the Monte Carlo form, bad input, and a
// report over the real datasets in ../shared/datasets.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli_helpers.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/budget.h"
#include "handeye/test/csv.h"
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
  ExpectRejected({"compare", "--dataset", root_ + "/missing,board=9x6", "--out", out_}, {root_ + "/missing"});
  ExpectRejected({"compare", "--dataset", bundled + ",bord=9x6", "--out", out_}, {"unknown dataset option 'bord=9x6'", "board="});
  ExpectRejected({"compare", "--dataset", bundled + ",square", "--out", out_}, {"'square' needs a value"});
  ExpectRejected({"compare", "--dataset", bundled + ",skip=nope", "--out", out_}, {"skip: unknown method 'nope'"});
}

TEST_F(CompareRejects, MissingGnuplotIsAnInternalErrorThatSaysWhatToInstall) {
  setenv("HANDEYE_GNUPLOT", "/nonexistent/gnuplot", 1);
  const test::CliRun r = RunCli({"compare", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"), "--out", out_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("gnuplot-nox"), std::string::npos) << r.err;
  EXPECT_EQ(test::Snapshot(out_), earlier_);
}

// The four real recordings in one report (docs/RESULTS.md tells how each is calibrated): ViSP's
// Franka (its chessboard-data.txt gives the board), Jin et al.'s D415 point dataset (fixed points
// only), ViSP's Panda (board 9x6 of 26.2 mm, which its files do not say) and the rwhe KUKA
// recording (board 28x17, no intrinsics: calibrated from its own 27 images). Every method runs on
// every recording, closed-loop on rwhe-kuka1 too (27 samples x 476 corners: it screens by deletion
// diagnostics, one refit per removed sample; docs/METHOD_YANG2025.md section 3).
// The sanitizer build (scripts/sanitize.sh) runs the first three only: `handeye compare` on
// rwhe-kuka1 alone takes 624 CPU seconds there (docs/reliability.md section 7; 27 images x 476 corners, each
// solve run again in the 5-fold: closed-loop 42 s and reprojection 31 s a solve instrumented,
// against 0.97 s and 0.64 s in Release), more than CI has left. The same compare code, closed-loop
// included, runs on the other three, and reprojection on rwhe-kuka1 in evaluation/reprojection_real.
TEST(CompareRealDatasets, AllFourRecordingsInOneReport) {
  HANDEYE_REQUIRE_SHARED_DATASET(franka, "visp-franka-d435-2025");
  HANDEYE_REQUIRE_SHARED_DATASET(jin3d, "jin3d-eyeinhand-d415");
  HANDEYE_REQUIRE_SHARED_DATASET(panda, "visp-panda-d435-2022");
  HANDEYE_REQUIRE_SHARED_DATASET(kuka, "rwhe-kuka1");
  const std::string out = test::ScratchDir("cli_compare_real") + "/report";
  std::vector<std::string> args = {"compare", "--dataset", franka, "--dataset", jin3d, "--dataset",
                                   panda + ",board=9x6,square=0.0262", "--out", out};
  if (!test::kSanitized) {
    args.push_back("--dataset");
    args.push_back(kuka + ",board=28x17,calibrate-intrinsics");
  }
  const std::size_t recordings = test::kSanitized ? 3 : 4;
  const test::CliRun r = RunCli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = ReadJson(out + "/summary.json");
  ASSERT_EQ(s.at("datasets").size(), recordings);
  const nlohmann::json& f = s.at("datasets").at(0);
  const nlohmann::json& j = s.at("datasets").at(1);
  const nlohmann::json& p = s.at("datasets").at(2);
  // "all": every registered method except those that need planned motions (the grid family).
  std::size_t registry = 0;
  for (const MethodInfo& m : handeye::Methods()) registry += !m.needs_plan;
  const auto csv = test::ReadCsvRows(out + "/methods.csv");
  const auto table2 = test::ReadCsvRows(out + "/table2.csv");
  ASSERT_EQ(csv.size(), recordings * registry);
  std::size_t row = 0, t2 = 0;
  for (const nlohmann::json& d : s.at("datasets")) {
    const std::string name = d.at("name");
    SCOPED_TRACE(name);
    EXPECT_FALSE(d.at("truth").get<bool>());
    // Every method of the registry ran, or says why it did not.
    ASSERT_EQ(d.at("methods").size(), registry);
    for (const nlohmann::json& m : d.at("methods")) {
      const std::string method = m.at("method");
      SCOPED_TRACE(method);
      const std::string msg = m.at("message");
      if (m.at("status") == "not-run") {
        EXPECT_GT(msg.size(), std::string("not run: ").size() + 10) << msg;
      } else {
        EXPECT_TRUE(m.at("usable").get<bool>()) << msg;  // no method fails on these recordings
      }
      // One source of truth: result.json is the summary record, methods.csv prints its numbers.
      EXPECT_EQ(ReadJson(out + "/" + name + "/" + method + "/result.json"), m);
      ASSERT_EQ(csv[row].at("dataset"), name);
      ASSERT_EQ(csv[row].at("method"), method);
      EXPECT_EQ(csv[row].at("status"), m.at("status").get<std::string>());
      if (m.contains("point_spread")) {  // 6 decimals of millimetres
        EXPECT_NEAR(std::stod(csv[row].at("point_spread_mm")),
                    1000.0 * m.at("point_spread").at("mean_distance_m").get<double>(), 5.1e-7);
        EXPECT_TRUE(m.at("cross_validation").at("ok").get<bool>()) << m.at("cross_validation");
        EXPECT_NEAR(std::stod(csv[row].at("crossval_mm")), 1000.0 * m.at("cross_validation").at("mean_m").get<double>(), 5.1e-7);
        // Without truth, Table 2 and Fig. 9 are P_B's distances to the mean of its predictions,
        // the point_fluctuation of result.json, sample by sample.
        for (const nlohmann::json& sample : m.at("point_fluctuation").at("samples")) {
          ASSERT_LT(t2, table2.size());
          EXPECT_EQ(table2[t2].at("method"), method);
          EXPECT_EQ(table2[t2].at("reference"), "mean of predictions");
          EXPECT_EQ(table2[t2].at("sample"), sample.at("id").get<std::string>());
          EXPECT_NEAR(std::stod(table2[t2].at("distance_mm")), 1000.0 * sample.at("distance_m").get<double>(), 5.1e-7);
          ++t2;
        }
      }
      ++row;
    }
    // Every figure of a dataset with usable fixed-point predictions, rendered and on the page.
    const std::string html = test::ReadText(out + "/index.html");
    const std::vector<std::string> figures = {"overview", "timing", "fig6-yang2025", "fig8", "fig9"};
    for (const std::string& fig : figures) {
      const std::string svg = test::ReadText(out + "/plots/" + name + "-" + fig + ".svg");
      EXPECT_NE(svg.find("<path"), std::string::npos) << fig;
      const std::string unit = fig == "timing" ? "[ms]" : fig == "fig6-yang2025" ? "[1]" : "[mm]";
      EXPECT_NE(svg.find(unit), std::string::npos) << fig;  // the axes carry their units
      EXPECT_NE(html.find("id=\"fig-" + name + "-" + fig + "\""), std::string::npos) << fig;
    }
  }
  EXPECT_EQ(t2, table2.size());

  // Franka: PROVENANCE.md, the board corners scatter by about a millimetre in the base... and the
  // pose-pair methods' P_B by about 5 mm (the recording's robot): under 8 mm. Park and ViSP's own
  // solver agree to 0.4 deg / 2 mm (tests/cli/real_datasets_test.cpp holds both to ViSP's reference).
  for (const char* m : {"opencv-park", "visp", "closed-loop"}) {
    SCOPED_TRACE(m);
    EXPECT_LT(MethodIn(f, m).at("point_spread").at("mean_distance_m").get<double>(), 0.008);
    EXPECT_FALSE(MethodIn(f, m).contains("error_vs_truth"));
  }
  auto agreement = [](const nlohmann::json& d, const std::string& a, const std::string& b) {
    for (const nlohmann::json& x : d.at("agreement"))
      if (x.at("a") == a && x.at("b") == b) return x;
    throw std::runtime_error("no agreement " + a + " / " + b);
  };
  EXPECT_LT(agreement(f, "opencv-park", "visp").at("rotation_deg").get<double>(), 0.4);
  EXPECT_LT(agreement(f, "opencv-park", "visp").at("translation_m").get<double>(), 0.002);
  // Jin3d: points only, no target poses: the AX = XB methods say so; the point methods run.
  EXPECT_NE(MethodIn(j, "opencv-park").at("message").get<std::string>().find("needs target poses"), std::string::npos);
  for (const char* m : {"yang2025", "method-b", "closed-loop"}) EXPECT_TRUE(MethodIn(j, m).at("usable").get<bool>()) << m;
  // Panda, with the board given on the command line: every method ran; Park is within 1 mm of
  // ViSP's reference mount t = (-36.095, -58.724, 30.310) mm (PROVENANCE.md, docs/RESULTS.md).
  for (const nlohmann::json& m : p.at("methods")) EXPECT_NE(m.at("status"), "not-run") << m.at("method");
  const Pose panda_park = test::PoseFromJson(MethodIn(p, "opencv-park").at("flange_from_cam"));
  EXPECT_LT((panda_park.translation() - Eigen::Vector3d(-0.036095, -0.058724, 0.030310)).norm(), 0.001);
  // rwhe-kuka1, board and intrinsics from the command line: every method ran, closed-loop
  // included; Park lands within 5 mm of PROVENANCE.md's t = (259.3, 32.6, -103.6) mm with a target
  // spread under 3 mm, and the three stations without an image are rejected by id at the input
  // stage.
  if (test::kSanitized) return;
  const nlohmann::json& k = s.at("datasets").at(3);
  for (const nlohmann::json& m : k.at("methods"))
    EXPECT_TRUE(m.at("usable").get<bool>()) << m.at("method") << ": " << m.at("message");
  const nlohmann::json& kuka_park = MethodIn(k, "opencv-park");
  EXPECT_LT((test::PoseFromJson(kuka_park.at("flange_from_cam")).translation() - Eigen::Vector3d(0.2593, 0.0326, -0.1036)).norm(), 0.005);
  EXPECT_LT(kuka_park.at("target_spread").at("mean_translation_m").get<double>(), 0.003);
  std::vector<std::string> rejected;
  for (const nlohmann::json& x : kuka_park.at("rejected")) rejected.push_back(x.at("id"));
  EXPECT_EQ(rejected, (std::vector<std::string>{"10", "19", "30"}));
  const std::string rej = test::ReadText(out + "/rejected.csv");
  EXPECT_NE(rej.find("rwhe-kuka1,opencv-park,10,input,"), std::string::npos) << rej.substr(0, 400);
}

}  // namespace
}  // namespace handeye
