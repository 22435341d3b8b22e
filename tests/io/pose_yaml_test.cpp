#include "handeye/io/pose_yaml.h"

#include <gtest/gtest.h>
#include <visp3/core/vpPoseVector.h>

#include <filesystem>
#include <random>
#include <cctype>

#include "handeye/geometry/visp_convert.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"
#include "io_test_util.h"

namespace handeye::io {
namespace {

using handeye::test::IsNearPose;
using handeye::test::ScratchDir;
using test::CatchIoError;
using test::MessageNames;
using test::RandomPose;
using test::ReadText;
using test::WriteText;

TEST(PoseYaml, ReadsTheVispTutorialFile) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const Pose p = ReadVispPoseYaml(dir + "/pose_fPe_1.yaml", "1");
  EXPECT_NEAR(p.translation().x(), -0.413401, 1e-15);
  EXPECT_NEAR(p.translation().y(), -0.192101, 1e-15);
  EXPECT_NEAR(p.translation().z(), 0.434186, 1e-15);
  const Eigen::Vector3d tu = LogSO3(p.linear());
  EXPECT_NEAR(tu.x(), -1.74917, 1e-12);
  EXPECT_NEAR(tu.y(), -2.40638, 1e-12);
  EXPECT_NEAR(tu.z(), -0.761213, 1e-12);
  // ViSP's own reader agrees.
  vpPoseVector v;
  ASSERT_TRUE(vpPoseVector::loadYAML(dir + "/pose_fPe_1.yaml", v));
  EXPECT_TRUE(IsNearPose(p, FromVisp(v), 1e-12, 1e-15));
}

// Our file has ViSP's layout byte for byte; only the number of digits differs (ours round-trip).
TEST(PoseYaml, FormatIsByteCompatibleWithVispSaveYaml) {
  const std::string dir = ScratchDir("pose_yaml_bytes");
  // Values with few digits print identically in both (identity rotation gives exact zeros).
  const Pose simple = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, -0.25, 1.125));
  ASSERT_TRUE(vpPoseVector::saveYAML(dir + "/visp.yaml", ToVispPoseVector(simple)));
  EXPECT_EQ(FormatVispPoseYaml(simple), ReadText(dir + "/visp.yaml"));

  // Any pose: same text once every number is replaced by N.
  std::mt19937_64 rng(handeye::test::TestSeed());
  const Pose p = RandomPose(rng);
  ASSERT_TRUE(vpPoseVector::saveYAML(dir + "/visp_random.yaml", ToVispPoseVector(p)));
  // Each number (an optional '-', a digit, then digits, '.', 'e', 'E', '+', '-') becomes N.
  const auto numbers_as_n = [](const std::string& text) {
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
      const bool minus = text[i] == '-' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1]));
      if (!minus && !std::isdigit(static_cast<unsigned char>(text[i]))) {
        out += text[i++];
        continue;
      }
      i += minus ? 2 : 1;
      while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || std::string(".eE+-").find(text[i]) != std::string::npos)) ++i;
      out += 'N';
    }
    return out;
  };
  EXPECT_EQ(numbers_as_n(FormatVispPoseYaml(p)), numbers_as_n(ReadText(dir + "/visp_random.yaml")));
}

TEST(PoseYaml, RoundTripsThroughVispBothWays) {
  const std::string dir = ScratchDir("pose_yaml_roundtrip");
  std::mt19937_64 rng(handeye::test::TestSeed());
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial=" + std::to_string(trial));
    const Pose p = RandomPose(rng);
    // Ours -> ViSP loadYAML: full precision survives.
    WriteVispPoseYaml(dir + "/ours.yaml", p);
    vpPoseVector v;
    ASSERT_TRUE(vpPoseVector::loadYAML(dir + "/ours.yaml", v));
    ASSERT_TRUE(IsNearPose(FromVisp(v), p, 1e-14, 1e-15));
    // Ours -> ours: exact to the last bit of the file's numbers.
    ASSERT_TRUE(IsNearPose(ReadVispPoseYaml(dir + "/ours.yaml"), p, 1e-14, 1e-15));
    // ViSP saveYAML -> ours: ViSP writes 6 significant digits.
    ASSERT_TRUE(vpPoseVector::saveYAML(dir + "/visp.yaml", ToVispPoseVector(p)));
    ASSERT_TRUE(IsNearPose(ReadVispPoseYaml(dir + "/visp.yaml"), FromVisp(ToVispPoseVector(p)), 1e-5,
                           1e-5));
  }
}

TEST(PoseYaml, AcceptsFlowAndRowForms) {
  const std::string dir = ScratchDir("pose_yaml_forms");
  WriteText(dir + "/flow.yaml", "data: [0.1, 0.2, 0.3, 0, 0, 0.5]\n");
  WriteText(dir + "/row.yaml", "rows: 1\ncols: 6\ndata:\n  - [0.1, 0.2, 0.3, 0, 0, 0.5]\n");
  const Pose expected = MakePose(ExpSO3(Eigen::Vector3d(0, 0, 0.5)), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(IsNearPose(ReadVispPoseYaml(dir + "/flow.yaml"), expected, 1e-15, 1e-15));
  EXPECT_TRUE(IsNearPose(ReadVispPoseYaml(dir + "/row.yaml"), expected, 1e-15, 1e-15));
}

TEST(PoseYaml, MissingFileNamesFileAndSample) {
  const std::string dir = ScratchDir("pose_yaml_missing");
  const IoError e = CatchIoError([&] { ReadVispPoseYaml(dir + "/pose_fPe_3.yaml", "3"); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_3.yaml", "3", "does not exist"));
}

TEST(PoseYaml, DirectoryInPlaceOfFileIsUnreadable) {
  const std::string dir = ScratchDir("pose_yaml_dir");
  std::filesystem::create_directory(dir + "/pose_fPe_3.yaml");
  const IoError e = CatchIoError([&] { ReadVispPoseYaml(dir + "/pose_fPe_3.yaml", "3"); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_3.yaml", "3", "is a directory"));
}

TEST(PoseYaml, MalformedYamlGivesLine) {
  const std::string dir = ScratchDir("pose_yaml_malformed");
  WriteText(dir + "/pose_fPe_3.yaml", "rows: 6\ncols: 1\ndata: [[1], [2], [3\n");
  const IoError e = CatchIoError([&] { ReadVispPoseYaml(dir + "/pose_fPe_3.yaml", "3"); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_3.yaml", "3", "malformed YAML at line"));
}

TEST(PoseYaml, WrongNumberOfValues) {
  const std::string dir = ScratchDir("pose_yaml_count");
  WriteText(dir + "/pose_fPe_3.yaml", "rows: 6\ncols: 1\ndata:\n  - [1]\n  - [2]\n  - [3]\n  - [0]\n  - [0]\n");
  const IoError e = CatchIoError([&] { ReadVispPoseYaml(dir + "/pose_fPe_3.yaml", "3"); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_3.yaml", "3", "expected 6 numbers under 'data', found 5"));
}

TEST(PoseYaml, RowsTimesColsMustBeSix) {
  const std::string dir = ScratchDir("pose_yaml_dims");
  WriteText(dir + "/p.yaml", "rows: 3\ncols: 1\ndata: [1, 2, 3, 0, 0, 0]\n");
  const IoError e = CatchIoError([&] { ReadVispPoseYaml(dir + "/p.yaml", "7"); });
  EXPECT_TRUE(MessageNames(e, "p.yaml", "7", "'rows' x 'cols' must be 6"));
}

TEST(PoseYaml, NanIsRejected) {
  const std::string dir = ScratchDir("pose_yaml_nan");
  for (const char* nan : {"nan", ".nan", "NaN"}) {
    SCOPED_TRACE(nan);
    WriteText(dir + "/pose_fPe_3.yaml",
              std::string("rows: 6\ncols: 1\ndata:\n  - [1]\n  - [2]\n  - [3]\n  - [0]\n  - [") + nan +
                  "]\n  - [0]\n");
    const IoError e = CatchIoError([&] { ReadVispPoseYaml(dir + "/pose_fPe_3.yaml", "3"); });
    EXPECT_TRUE(MessageNames(e, "pose_fPe_3.yaml", "3", "'data' entry 5 (tuy) is NaN"));
  }
}

TEST(PoseYaml, NonNumberIsRejected) {
  const std::string dir = ScratchDir("pose_yaml_text");
  WriteText(dir + "/p.yaml", "data: [1, 2, 3, 0, zero, 0]\n");
  const IoError e = CatchIoError([&] { ReadVispPoseYaml(dir + "/p.yaml", "2"); });
  EXPECT_TRUE(MessageNames(e, "p.yaml", "2", "is not a number: 'zero'"));
}

}  // namespace
}  // namespace handeye::io
