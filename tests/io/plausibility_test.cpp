// Unit plausibility (plausibility.h): a dataset in millimetres declared as metres, or the reverse,
// is an error naming the file and the unit that would fit; implausible but possible magnitudes
// are notes.
#include <gtest/gtest.h>

#include <fstream>

#include "handeye/io/dataset.h"
#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/plausibility.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/test/datasets.h"

namespace handeye::io {
namespace {

// A ViSP-layout folder with `n` robot poses at about `reach` (in the file's unit) from the base and
// target poses `target_distance` from the camera; `manifest` is written as dataset.yaml when set.
std::string MakeDataset(const std::string& name, double reach, double target_distance,
                        const std::string& manifest = "", int n = 6) {
  const std::string dir = test::ScratchDir(name);
  for (int i = 1; i <= n; ++i) {
    const Pose flange = MakePose(ExpSO3(Eigen::Vector3d(0.1 * i, -0.05 * i, 0.2)),
                                 reach * Eigen::Vector3d(0.6, 0.1 * i - 0.3, 0.7).normalized());
    const Pose target = MakePose(ExpSO3(Eigen::Vector3d(3.0, 0.02 * i, 0.1)),
                                 target_distance * Eigen::Vector3d(0.05, -0.02 * i, 1.0).normalized());
    WriteVispPoseYaml(dir + "/pose_fPe_" + std::to_string(i) + ".yaml", flange);
    WriteVispPoseYaml(dir + "/pose_cPo_" + std::to_string(i) + ".yaml", target);
  }
  if (!manifest.empty()) WriteFileAtomic(dir + "/dataset.yaml", manifest);
  return dir;
}

std::string LoadError(const std::string& dir, const LoadOptions& options = {}) {
  try {
    LoadDataset(dir, options);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

bool HasNote(const Dataset& ds, const std::string& text) {
  for (const std::string& n : ds.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

TEST(UnitPlausibility, MetresAsDeclaredLoadWithoutNote) {
  const Dataset ds = LoadDataset(MakeDataset("units_ok", 0.7, 0.45));
  EXPECT_EQ(ds.samples.size(), 6u);
  EXPECT_FALSE(HasNote(ds, "check the unit"));
}

TEST(UnitPlausibility, RobotPosesInMillimetresDeclaredAsMetresNameTheFile) {
  const std::string dir = MakeDataset("units_robot_mm", 700.0, 0.45);
  const std::string e = LoadError(dir);
  // The median sample of six is the fourth by distance; every pose is equally far here, so any
  // pose file may be named: the message names a pose_fPe file of this folder.
  EXPECT_NE(e.find(dir + "/pose_fPe_"), std::string::npos) << e;
  EXPECT_NE(e.find("median |t| = 700 m"), std::string::npos) << e;
  EXPECT_NE(e.find("looks like millimetres"), std::string::npos) << e;
  EXPECT_NE(e.find("translation_unit: mm"), std::string::npos) << e;
}

TEST(UnitPlausibility, RobotPosesInMillimetresDeclaredAsMillimetresLoad) {
  const Dataset ds =
      LoadDataset(MakeDataset("units_robot_mm_ok", 700.0, 0.45, "robot_poses: {translation_unit: mm}\n"));
  EXPECT_NEAR(ds.samples[0].base_from_flange.translation().norm(), 0.7, 1e-12);
  EXPECT_FALSE(HasNote(ds, "check the unit"));
}

TEST(UnitPlausibility, RobotPosesInMetresDeclaredAsMillimetresNameTheFile) {
  const std::string dir = MakeDataset("units_robot_m_as_mm", 0.7, 0.45, "robot_poses: {translation_unit: mm}\n");
  const std::string e = LoadError(dir);
  EXPECT_NE(e.find(dir + "/pose_fPe_"), std::string::npos) << e;
  EXPECT_NE(e.find("read as mm (dataset.yaml robot_poses.translation_unit)"), std::string::npos) << e;
  EXPECT_NE(e.find("looks like metres"), std::string::npos) << e;
}

TEST(UnitPlausibility, UnusualReachIsANoteNotAnError) {
  // 4 m: beyond any arm, but a gantry or a base frame placed away from the robot can do it.
  const Dataset ds = LoadDataset(MakeDataset("units_far", 4.0, 0.45));
  EXPECT_TRUE(HasNote(ds, "outside the plausible 0.05-3 m of a robot arm")) << ds.notes.size();
}

TEST(UnitPlausibility, TargetPosesInMillimetresAreAnError) {
  const std::string e = LoadError(MakeDataset("units_target_mm", 0.7, 450.0));
  EXPECT_NE(e.find("pose_cPo files"), std::string::npos) << e;
  EXPECT_NE(e.find("median |t| = 450 m"), std::string::npos) << e;
  EXPECT_NE(e.find("look like millimetres"), std::string::npos) << e;
}

TEST(UnitPlausibility, BoardSquareGivenInMillimetresAsMetresIsAnError) {
  const std::string dir = MakeDataset("units_square", 0.7, 0.45);
  LoadOptions o;
  o.board_cols = 9;
  o.board_rows = 6;
  o.square_m = 26.2;
  const std::string e = LoadError(dir, o);
  EXPECT_NE(e.find(dir + ": board square size 26.2 m (from the command line)"), std::string::npos) << e;
  EXPECT_NE(e.find("looks like mm given as m"), std::string::npos) << e;
  o.square_m = 0.0262;
  EXPECT_EQ(LoadError(dir, o), "");
  o.square_m = 0.0000262;
  EXPECT_NE(LoadError(dir, o).find("looks like m given as mm"), std::string::npos);
}

TEST(UnitPlausibility, SquareSizeFromTheManifestNamesIt) {
  const std::string dir = MakeDataset("units_square_manifest", 0.7, 0.45,
                                      "target: {type: chessboard, inner_corners: [9, 6], square_size_m: 25}\n");
  const std::string e = LoadError(dir);
  EXPECT_NE(e.find("board square size 25 m (from dataset.yaml)"), std::string::npos) << e;
}

}  // namespace
}  // namespace handeye::io
