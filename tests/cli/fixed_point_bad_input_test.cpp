// Bad input of the fixed-point commands (calibrate on point files, tcp, evaluate): a clear
// message naming the file and sample, exit code 2, and no partial or overwritten output.
// Datasets are made by `handeye simulate --scenario yang2025` in scratch folders and broken one
// way each (as tests/cli/bad_input_test.cpp does for the chessboard layouts).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cli_helpers.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

class FixedPointBadInput : public test::RejectedRunTest {
 protected:
  void SetUp() override {
    MakeFolders("fpbad_");
    ASSERT_EQ(RunCli({"simulate", "--scenario", "yang2025", "--out", data_, "--samples", "8", "--test-samples", "0",
                      "--points", "single", "--seed", "11"})
                  .code,
              0);
  }
  void ExpectCalibrateRejected(const std::vector<std::string>& needles) {
    ExpectRejected({"calibrate", "--dataset", data_, "--out", out_, "--method", "closed-loop"}, needles);
  }
};

TEST_F(FixedPointBadInput, MalformedPointLine) {
  test::WriteText(data_ + "/points_3.txt", "0 0.1 0.2\n");
  ExpectCalibrateRejected({"points_3.txt", "(sample 3)", "line 1", "expected 4 values"});
}

TEST_F(FixedPointBadInput, NaNPoint) {
  test::WriteText(data_ + "/points_5.txt", "0 0.1 nan 0.4\n");
  ExpectCalibrateRejected({"points_5.txt", "(sample 5)", "line 1", "NaN"});
}

TEST_F(FixedPointBadInput, PointFileWithoutRobotPose) {
  test::WriteText(data_ + "/points_42.txt", test::ReadText(data_ + "/points_1.txt"));
  ExpectCalibrateRejected({"points_42.txt", "(sample 42)", "no robot pose pose_fPe_42.yaml"});
}

TEST_F(FixedPointBadInput, SampleWithoutPoints) {
  test::WriteText(data_ + "/points_2.txt", "# no points here\n");
  ExpectCalibrateRejected({"points_2.txt", "(sample 2)", "no points"});
}

TEST_F(FixedPointBadInput, PointsInMillimetresDeclaredAsMetres) {
  // The scenario writes metres; the same numbers times 1000 read as metres are hundreds of metres.
  test::WriteText(data_ + "/points_4.txt", "0 54.9 68.3 470.9\n");
  ExpectCalibrateRejected({"points_4.txt", "(sample 4)", "m from the camera", "points: {unit: mm}"});
}

TEST_F(FixedPointBadInput, PointsInMetresDeclaredAsMillimetres) {
  std::string manifest = test::ReadText(data_ + "/dataset.yaml");
  manifest.replace(manifest.find("unit: m"), 7, "unit: mm");
  test::WriteText(data_ + "/dataset.yaml", manifest);
  ExpectCalibrateRejected({"points_1.txt", "(sample 1)", "within", "points: {unit: m}"});
}

TEST_F(FixedPointBadInput, TcpWithFewerThanFourPoses) {
  test::WriteText(root_ + "/poses.txt", "0.1 0.2 0.3 0 0 0 1\n0.1 0.2 0.3 1 0 0 0\n0.1 0.2 0.3 0 1 0 0\n");
  ExpectRejected({"tcp", "--poses", root_ + "/poses.txt", "--out", out_ + "/tcp.yaml"}, {"poses.txt", "3 flange poses", "at least 4"});
}

TEST_F(FixedPointBadInput, TcpPosesThatDoNotSpan) {
  // Four orientations about one axis (z): the tip offset along z is not observable.
  std::string text;
  for (double a : {0.0, 0.4, 0.8, 1.2})
    text += "0.1 0.2 0.3 0 0 " + std::to_string(std::sin(a / 2)) + " " + std::to_string(std::cos(a / 2)) + "\n";
  test::WriteText(root_ + "/poses.txt", text);
  ExpectRejected({"tcp", "--poses", root_ + "/poses.txt", "--out", out_ + "/tcp.yaml"}, {"poses.txt", "degenerate"});
}

TEST_F(FixedPointBadInput, TcpMalformedPoseLine) {
  test::WriteText(root_ + "/poses.txt", "0.1 0.2 0.3 0 0 0 1\n0.1 0.2 0.3 0 0 x 1\n");
  ExpectRejected({"tcp", "--poses", root_ + "/poses.txt", "--out", out_ + "/tcp.yaml"}, {"poses.txt", "(sample 2)", "line 2"});
}

TEST_F(FixedPointBadInput, EvaluateWithoutTruth) {
  const std::string result = root_ + "/result";
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result, "--method", "method-b"}).code, 0);
  fs::remove(data_ + "/truth.yaml");
  const std::vector<std::string> before = test::ListFiles(result);
  ExpectRejected({"evaluate", "--dataset", data_, "--result", result}, {"no true point", "--tcp", "--ground-truth-free"});
  EXPECT_EQ(test::ListFiles(result), before);  // no evaluation.json
}

TEST_F(FixedPointBadInput, EvaluateWithABrokenTcpFile) {
  const std::string result = root_ + "/result";
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result, "--method", "method-b"}).code, 0);
  test::WriteText(root_ + "/tcp.yaml", "p_in_flange_m: [0, 0, 0.1]\n");
  const std::vector<std::string> before = test::ListFiles(result);
  ExpectRejected({"evaluate", "--dataset", data_, "--result", result, "--tcp", root_ + "/tcp.yaml"}, {"tcp.yaml", "p_in_base_m"});
  EXPECT_EQ(test::ListFiles(result), before);
}

}  // namespace
}  // namespace handeye
