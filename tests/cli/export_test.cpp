// `handeye calibrate --export` and `handeye export` end to end on the bundled datasets, both
// setups: the files exist with the frames of the setup, `export` writes byte for byte what
// calibrate wrote, the printed form equals the files, and every bad input exits 2 writing
// nothing. The numbers of every format are parsed back against result.json by
// tests/report/exports_test.cpp (C++) and tests/python/test_exports.py (python, independent).
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

const std::vector<std::string> kFiles = {"camera_mount.txt",     "camera_mount.urdf",         "static_transforms.launch.py",
                                         "static_transforms.sh", "target_mount.txt",          "target_mount.urdf",
                                         "transforms.json"};

class ExportCli : public ::testing::TestWithParam<std::string> {};

TEST_P(ExportCli, CalibrateExportsEveryUsableMethodAndExportRewritesTheSameFiles) {
  const std::string setup = GetParam();
  const std::string root = test::ScratchDir("cli_export_" + setup);
  const std::string out = root + "/out";
  const test::CliRun cal = RunCli({"calibrate", "--dataset", test::BundledDatasetDir("sim-" + setup), "--out", out,
                                   "--method", "park,closed-loop", "--export", "all"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  EXPECT_NE(cal.out.find("exported (urdf,ros2,json,matrix) for 2 method(s)"), std::string::npos) << cal.out;
  const bool in_hand = setup == "eye-in-hand";
  // park: both mounts; closed-loop estimates points, not the target's rotation: the camera only.
  for (const std::string& name : kFiles) EXPECT_TRUE(fs::exists(out + "/park/" + name)) << name;
  EXPECT_TRUE(fs::exists(out + "/closed-loop/camera_mount.urdf"));
  EXPECT_FALSE(fs::exists(out + "/closed-loop/target_mount.urdf"));
  const nlohmann::json t = test::ReadJson(out + "/park/transforms.json");
  ASSERT_EQ(t.at("transforms").size(), 2u);
  EXPECT_EQ(t.at("transforms").at(0).at("parent_frame"), in_hand ? "flange" : "base");
  EXPECT_EQ(t.at("transforms").at(0).at("child_frame"), "camera_optical_frame");
  EXPECT_EQ(t.at("transforms").at(0).at("name"), in_hand ? "flange_from_cam" : "base_from_cam");
  EXPECT_EQ(t.at("transforms").at(1).at("parent_frame"), in_hand ? "base" : "flange");
  const nlohmann::json result = test::ReadJson(out + "/park/result.json");
  EXPECT_EQ(t.at("transforms").at(0).at("matrix"), result.at(in_hand ? "flange_from_cam" : "base_from_cam").at("matrix"));
  EXPECT_EQ(t.at("transforms").at(1).at("matrix"),
            result.at(in_hand ? "base_from_target" : "flange_from_target").at("matrix"));

  // handeye export on the calibrate folder: the same files, byte for byte.
  const test::CliRun exp = RunCli({"export", "--result", out, "--out", root + "/exported"});
  ASSERT_EQ(exp.code, 0) << exp.err;
  for (const std::string& name : kFiles)
    EXPECT_EQ(test::ReadText(root + "/exported/park/" + name), test::ReadText(out + "/park/" + name)) << name;
  // One method folder; printed instead of written.
  const test::CliRun one = RunCli({"export", "--result", out + "/park", "--export", "urdf"});
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(one.out, "==> camera_mount.urdf <==\n" + test::ReadText(out + "/park/camera_mount.urdf") +
                         "\n==> target_mount.urdf <==\n" + test::ReadText(out + "/park/target_mount.urdf") + "\n");
  // Frame names from the flags.
  const test::CliRun named = RunCli({"export", "--result", out, "--method", "park", "--export", "ros2", "--parent-frame",
                                     "tool0", "--child-frame", "camera_color_optical_frame"});
  ASSERT_EQ(named.code, 0) << named.err;
  EXPECT_NE(named.out.find("\"--frame-id\", \"tool0\""), std::string::npos) << named.out;
  EXPECT_NE(named.out.find("\"--child-frame-id\", \"camera_color_optical_frame\""), std::string::npos) << named.out;
  EXPECT_NE(named.out.find("--frame-id tool0 --child-frame-id camera_color_optical_frame &"), std::string::npos) << named.out;
}

INSTANTIATE_TEST_SUITE_P(BothSetups, ExportCli, ::testing::Values("eye-in-hand", "eye-to-hand"),
                         [](const auto& info) { return info.param == "eye-in-hand" ? "EyeInHand" : "EyeToHand"; });

class ExportRejected : public test::RejectedRunTest {
 protected:
  void SetUp() override {
    MakeFolders("export_bad_");
    result_ = root_ + "/result";
    ASSERT_EQ(RunCli({"calibrate", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"), "--out", result_,
                      "--method", "park,grid"})
                  .code,
              0);
  }
  std::string result_;
};

TEST_F(ExportRejected, BadFlagsOfCalibrate) {
  const std::string data = test::BundledDatasetDir("sim-eye-in-hand");
  ExpectRejected({"calibrate", "--dataset", data, "--out", out_, "--export", "urdf,sdf"},
                 {"--export urdf,sdf: unknown format 'sdf'"});
  ExpectRejected({"calibrate", "--dataset", data, "--out", out_, "--parent-frame", "tool0"},
                 {"--parent-frame: applies only with --export"});
  ExpectRejected({"calibrate", "--dataset", data, "--out", out_, "--export", "urdf", "--child-frame", "my camera"},
                 {"--child-frame: frame 'my camera' has the character ' '"});
  ExpectRejected({"calibrate", "--dataset", data, "--out", out_, "--export", "urdf", "--child-frame", "flange"},
                 {"camera mount: the parent and the child frame are both 'flange'"});
}

TEST_F(ExportRejected, BadResults) {
  ExpectRejected({"export", "--result", root_ + "/nothing", "--out", out_}, {"--result", "not a folder"});
  ExpectRejected({"export", "--result", out_, "--out", root_ + "/elsewhere"}, {"no result.json in it"});
  ExpectRejected({"export", "--result", result_, "--method", "tsai", "--out", out_},
                 {"--method tsai: no result for it", "(there: grid, park)"});
  // grid cannot run on random stations: its result.json says not-run.
  ExpectRejected({"export", "--result", result_ + "/grid", "--out", out_}, {"grid has no usable result", "nothing to export"});
  test::WriteText(result_ + "/park/result.json", "{\"method\": \"park\", \"setup\": \"eye-in-hand\", \"usable\": true}");
  ExpectRejected({"export", "--result", result_ + "/park", "--out", out_}, {"result.json", "no 'flange_from_cam'"});
  test::WriteText(result_ + "/park/result.json", "{\"method\": \"park\", \"usable\": true}");
  ExpectRejected({"export", "--result", result_ + "/park", "--out", out_}, {"result.json", "no 'setup'"});
  test::WriteText(result_ + "/park/result.json", "{\"method\": ");
  ExpectRejected({"export", "--result", result_ + "/park", "--out", out_}, {"result.json", "not a result.json"});
}

}  // namespace
}  // namespace handeye
