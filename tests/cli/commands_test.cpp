// The handeye command end to end on simulated data: simulate -> calibrate -> result files.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"

namespace handeye {
namespace {

using test::RunCli;

TEST(Cli, VersionAndHelpExitZero) {
  test::CliRun v = RunCli({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("handeye 0."), std::string::npos) << v.out;
  for (const char* sub : {"calibrate", "simulate", "methods", "intrinsics", "tcp", "evaluate"}) {
    test::CliRun h = RunCli({sub, "--help"});
    EXPECT_EQ(h.code, 0) << sub;
    EXPECT_NE(h.out.find("--"), std::string::npos) << sub << ": " << h.out;
  }
}

TEST(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(RunCli({}).code, 2);
  EXPECT_EQ(RunCli({"frobnicate"}).code, 2);
  test::CliRun r = RunCli({"calibrate", "--out", "x"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--dataset"), std::string::npos) << r.err;
}

TEST(Cli, MethodsListsEveryRegisteredMethodWithItsInput) {
  test::CliRun r = RunCli({"methods"});
  ASSERT_EQ(r.code, 0);
  for (const MethodInfo& m : Methods()) EXPECT_NE(r.out.find(m.name + "\n"), std::string::npos) << m.name;
  EXPECT_NE(r.out.find("needs:"), std::string::npos);
}

// `handeye methods` says for every method whether it reports an uncertainty (MethodInfo::uncertainty),
// and the claim holds: on the bundled noisy dataset every usable method that claims one has
// uncertainty.available in its result.json and every other has not. reprojection cannot run there
// (no images); its claim is checked by ReprojectionCli.PandaResultCarriesItsUncertainty.
TEST(Cli, MethodsSaysWhichMethodsReportAnUncertaintyAndTheyDo) {
  const test::CliRun list = RunCli({"methods"});
  ASSERT_EQ(list.code, 0);
  for (const MethodInfo& m : Methods()) {
    SCOPED_TRACE(m.name);
    const std::size_t at = list.out.find(m.name + "\n");
    ASSERT_NE(at, std::string::npos);
    const std::size_t line = list.out.find("  uncertainty: ", at);
    ASSERT_NE(line, std::string::npos);
    const std::string text = list.out.substr(line, list.out.find('\n', line) - line);
    if (m.uncertainty.empty()) EXPECT_NE(text.find("none"), std::string::npos) << text;
    else EXPECT_NE(text.find(m.uncertainty), std::string::npos) << text;
  }
  const std::string out = test::ScratchDir("cli_methods_uncertainty") + "/out";
  const test::CliRun cal = RunCli({"calibrate", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"), "--out", out});
  ASSERT_EQ(cal.code, 0) << cal.err;
  int with = 0, without = 0;
  for (const MethodInfo& m : Methods()) {
    if (m.needs_plan) continue;  // not in --method all
    SCOPED_TRACE(m.name);
    const nlohmann::json j = test::ReadJson(out + "/" + m.name + "/result.json");
    if (!j.at("usable").get<bool>()) continue;
    const bool available = j.at("uncertainty").at("available").get<bool>();
    EXPECT_EQ(available, !m.uncertainty.empty()) << j.at("uncertainty");
    (available ? with : without) += 1;
  }
  EXPECT_EQ(with, 4);       // yang2025, method-b, closed-loop, robot-world
  EXPECT_GE(without, 8);    // the AX = XB methods and method-a
}

// Noise-free simulated dataset through the whole command: every method within 1e-9 of truth.yaml,
// read back from the files a user gets (result.json and the ViSP eMc.yaml).
void CheckNoiseFreeRoundTrip(const std::string& setup) {
  const std::string dir = test::ScratchDir("cli_noise_free_" + setup);
  const std::string data = dir + "/data", out = dir + "/out";
  test::CliRun sim = RunCli({"simulate", "--out", data, "--seed", "3", "--setup", setup});
  ASSERT_EQ(sim.code, 0) << sim.err;
  test::CliRun cal = RunCli({"calibrate", "--dataset", data, "--out", out});
  ASSERT_EQ(cal.code, 0) << cal.err;
  const io::Truth truth = io::ReadTruthYaml(data + "/truth.yaml");
  const bool in_hand = setup == "eye-in-hand";
  // Fixed-point methods run too: on the board corners p_in_cam = cam_from_target * corner.
  int point_methods = 0;
  for (const MethodInfo& m : Methods()) {
    if (m.needs_plan) continue;  // not in --method all
    SCOPED_TRACE(m.name);
    const nlohmann::json j = test::ReadJson(out + "/" + m.name + "/result.json");
    if (m.input == MethodInput::kCorners) {
      // `simulate` writes pose_cPo files, no images: the corner method says why it did not run
      // (its noise-free recovery is tested on simulated corners in tests/solvers/reprojection_test).
      EXPECT_EQ(j.at("status"), "not-run");
      EXPECT_NE(j.at("message").get<std::string>().find("reprojection method needs"), std::string::npos)
          << j.at("message");
      continue;
    }
    ASSERT_EQ(j.at("status"), "converged") << j.at("message");
    const bool points = m.input == MethodInput::kFixedPoints;
    point_methods += points ? 1 : 0;
    EXPECT_EQ(j.at("input"), points ? "fixed points" : "target poses");
    if (points) {
      EXPECT_LT(j.at("point_spread").at("max_distance_m").get<double>(), 1e-9);
    }
    const Pose x = test::PoseFromJson(j.at(in_hand ? "flange_from_cam" : "base_from_cam"));
    EXPECT_TRUE(test::IsNearPose(x, in_hand ? truth.flange_from_cam : truth.base_from_cam, 1e-9, 1e-9));
    // The ViSP pose file holds the same transform (written at full precision).
    const Pose from_yaml = io::ReadVispPoseYaml(out + "/" + m.name + (in_hand ? "/eMc.yaml" : "/rMc.yaml"));
    EXPECT_TRUE(test::IsNearPose(from_yaml, x, 1e-12, 1e-12));
    const std::string target_file = out + "/" + m.name + (in_hand ? "/fMo.yaml" : "/eMo.yaml");
    if (m.estimates_target_mount) {
      // The target mount it estimates, in result.json and its own pose file.
      const Pose w = test::PoseFromJson(j.at(in_hand ? "base_from_target" : "flange_from_target"));
      EXPECT_TRUE(test::IsNearPose(w, in_hand ? truth.base_from_target : truth.flange_from_target, 1e-9, 1e-9));
      EXPECT_TRUE(test::IsNearPose(io::ReadVispPoseYaml(target_file), w, 1e-12, 1e-12));
      if (!m.uncertainty.empty()) {
        EXPECT_TRUE(j.at("target_uncertainty").at("available").get<bool>());
      }
    } else {
      EXPECT_FALSE(std::filesystem::exists(target_file)) << target_file;
    }
    EXPECT_EQ(j.at("residuals").size(), 20u);
  }
  EXPECT_GT(point_methods, 0);
  EXPECT_NE(cal.out.find("opencv-park"), std::string::npos) << cal.out;
  EXPECT_NE(cal.out.find("results written to"), std::string::npos);
}

TEST(Cli, NoiseFreeEyeInHandThroughFiles) { CheckNoiseFreeRoundTrip("eye-in-hand"); }
TEST(Cli, NoiseFreeEyeToHandThroughFiles) { CheckNoiseFreeRoundTrip("eye-to-hand"); }

TEST(Cli, SimulateIsReproducibleAndReplacesOnlyItsOwnOutput) {
  const std::string dir = test::ScratchDir("cli_sim_repro");
  ASSERT_EQ(RunCli({"simulate", "--out", dir + "/a", "--seed", "5", "--noise-px", "0.3"}).code, 0);
  ASSERT_EQ(RunCli({"simulate", "--out", dir + "/b", "--seed", "5", "--noise-px", "0.3"}).code, 0);
  for (const char* f : {"pose_cPo_7.yaml", "pose_fPe_7.yaml", "pose_cPo_20.yaml", "camera.xml"})
    EXPECT_EQ(test::ReadText(dir + "/a/" + f), test::ReadText(dir + "/b/" + f)) << f;
  const io::Truth ta = io::ReadTruthYaml(dir + "/a/truth.yaml");
  const io::Truth tb = io::ReadTruthYaml(dir + "/b/truth.yaml");
  EXPECT_EQ(ta.flange_from_cam.matrix(), tb.flange_from_cam.matrix());
  EXPECT_EQ(ta.base_from_target.matrix(), tb.base_from_target.matrix());
  // An earlier handeye output is replaced whole, without --force.
  const std::string before = test::ReadText(dir + "/a/truth.yaml");
  ASSERT_EQ(RunCli({"simulate", "--out", dir + "/a", "--seed", "6", "--samples", "5"}).code, 0);
  EXPECT_NE(test::ReadText(dir + "/a/truth.yaml"), before);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a/pose_fPe_6.yaml"));  // nothing of the earlier run is left
  // A folder of someone else's files is not, unless --force.
  std::filesystem::create_directories(dir + "/mine");
  test::WriteText(dir + "/mine/notes.txt", "my notes");
  const test::CliRun refused = RunCli({"simulate", "--out", dir + "/mine", "--seed", "6"});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("not a handeye output"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_EQ(test::ReadText(dir + "/mine/notes.txt"), "my notes");
  ASSERT_EQ(RunCli({"simulate", "--out", dir + "/mine", "--seed", "6", "--force"}).code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/mine/notes.txt"));
}

TEST(Cli, SingleMethodAndListSelection) {
  const std::string dir = test::ScratchDir("cli_select");
  ASSERT_EQ(RunCli({"simulate", "--out", dir + "/d"}).code, 0);
  ASSERT_EQ(RunCli({"calibrate", "--dataset", dir + "/d", "--method", "opencv-park,visp", "--out", dir + "/o"}).code, 0);
  EXPECT_EQ(test::ListFiles(dir + "/o"),
            (std::vector<std::string>{"check.json", "opencv-park/eMc.yaml", "opencv-park/result.json",
                                      "summary.txt", "visp/eMc.yaml", "visp/result.json"}));
}

// Golden datasets: datasets/<name>/expected/<method>.json is the result.json of the reference run
// (scripts/make-bundled-datasets.sh). Same data, same method: the estimate must not move by more
// than 1e-7 (rad, m), which allows for floating-point differences between builds but catches any
// change of behaviour. Their error against truth.yaml is what 0.3 px of corner noise on a 9x6 board
// gives through PnP (about 0.2 deg, 1 mm for 20 stations; docs/RESULTS.md).
TEST(BundledDatasets, CalibrateReproducesTheGoldenResults) {
  for (const char* name : {"sim-eye-in-hand", "sim-eye-to-hand"}) {
    SCOPED_TRACE(name);
    const std::string data = test::BundledDatasetDir(name);
    const std::string out = test::ScratchDir(std::string("bundled_") + name);
    const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--out", out});
    ASSERT_EQ(r.code, 0) << r.err;
    const bool in_hand = std::string(name) == "sim-eye-in-hand";
    const char* key = in_hand ? "flange_from_cam" : "base_from_cam";
    for (const MethodInfo& m : Methods()) {
      if (m.needs_plan) continue;  // not in --method all
      SCOPED_TRACE(m.name);
      if (m.input == MethodInput::kCorners) continue;  // pose_cPo files only: no corner pixels
      const nlohmann::json j = test::ReadJson(out + "/" + m.name + "/result.json");
      const nlohmann::json golden = test::ReadJson(data + "/expected/" + m.name + ".json");
      ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
      EXPECT_TRUE(test::IsNearPose(test::PoseFromJson(j.at(key)), test::PoseFromJson(golden.at(key)), 1e-7, 1e-7));
      EXPECT_NEAR(j.at("error_vs_truth").at("rotation_deg").get<double>(),
                  golden.at("error_vs_truth").at("rotation_deg").get<double>(), 1e-5);
    }
  }
}

}  // namespace
}  // namespace handeye
