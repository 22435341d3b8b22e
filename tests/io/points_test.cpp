// Fixed-point observation files: points_<i>.txt, the jin3d layout, Euler pose rows, TCP pose
// lists, and the points_in_base of truth.yaml (docs/FORMATS.md section 8).
#include "handeye/io/points.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "handeye/io/dataset.h"
#include "handeye/io/manifest.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"
#include "io_test_util.h"

namespace handeye::io {
namespace {

namespace fs = std::filesystem;
using handeye::test::IsNearPose;
using handeye::test::ScratchDir;
using test::CatchIoError;
using test::MessageNames;
using test::WriteText;

TEST(PointsTxt, ReadsIdsAndPositionsWithCommentsAndScale) {
  const std::string dir = ScratchDir("points_read");
  WriteText(dir + "/points_3.txt", "# id X Y Z\n0 10 -20 450\n\n7, 12.5, 3, 470  # corner 7\n");
  const auto m = ReadPointsTxt(dir + "/points_3.txt", "3", 1e-3, "mm");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].point_id, 0);
  EXPECT_EQ(m[1].point_id, 7);
  EXPECT_EQ(m[1].line, 4);
  EXPECT_NEAR((m[0].p_in_cam_m - Eigen::Vector3d(0.010, -0.020, 0.450)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((m[1].p_in_cam_m - Eigen::Vector3d(0.0125, 0.003, 0.470)).norm(), 0.0, 1e-15);
}

TEST(PointsTxt, BadLinesNameFileSampleAndLine) {
  const std::string dir = ScratchDir("points_bad");
  const std::string f = dir + "/points_4.txt";
  WriteText(f, "0 0.1 0.2 0.5\n1 0.1 0.2\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "4"); }), "points_4.txt", "4", "line 2: expected 4 values"));
  WriteText(f, "0 0.1 nan 0.5\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "4"); }), "points_4.txt", "4", "line 1 value 3 is NaN"));
  WriteText(f, "0 0.1 abc 0.5\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "4"); }), "points_4.txt", "4", "'abc' is not a number"));
  WriteText(f, "1.5 0.1 0.2 0.5\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "4"); }), "points_4.txt", "4", "not a non-negative integer"));
  WriteText(f, "2 0.1 0.2 0.5\n2 0.1 0.2 0.6\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "4"); }), "points_4.txt", "4", "already given on line 1"));
  WriteText(f, "# nothing\n\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "4"); }), "points_4.txt", "4", "no points"));
}

TEST(PointsTxt, WrongUnitIsImplausible) {
  const std::string dir = ScratchDir("points_unit");
  const std::string f = dir + "/points_5.txt";
  WriteText(f, "0 54.9 68.3 470.9\n");  // mm, read as metres
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "5", 1.0, "m"); }), "points_5.txt", "5",
                           "declare points: {unit: mm}"));
  WriteText(f, "0 0.0549 0.0683 0.4709\n");  // metres, read as mm
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadPointsTxt(f, "5", 1e-3, "mm"); }), "points_5.txt", "5",
                           "declare points: {unit: m}"));
  EXPECT_EQ(ReadPointsTxt(f, "5", 1.0, "m").size(), 1u);
}

TEST(Jin3dPointFile, KeepsThe3dLinesAndChecksThePixelLines) {
  const std::string dir = ScratchDir("jin3d_file");
  const std::string f = dir + "/4_undistort.txt";
  WriteText(f, "0 -33.08 101.11 581.06\n0 592.29 514.16 0\n1 -12.05 79.50 577.05\n1 625.17 481.14 0");
  const auto m = ReadJin3dPointFile(f, "4");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[1].point_id, 1);
  EXPECT_NEAR((m[1].p_in_cam_m - Eigen::Vector3d(-0.01205, 0.07950, 0.57705)).norm(), 0.0, 1e-15);
  WriteText(f, "0 -33.08 101.11 581.06\n1 625.17 481.14 0\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadJin3dPointFile(f, "4"); }), "4_undistort.txt", "4",
                           "line 2: expected the pixel line"));
  WriteText(f, "0 -33.08 101.11 581.06\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadJin3dPointFile(f, "4"); }), "4_undistort.txt", "4", "no pixel line"));
}

TEST(EulerPoseRows, ZyxMeansRzRyRxWithAnglesByAxis) {
  const std::string dir = ScratchDir("euler_rows");
  WriteText(dir + "/tcp.txt", "20.89 -443.14 545.78 -2.2371 0.7151 2.1129\n1 2 3 0 0 0.5");
  const auto poses = ReadEulerPoseRows(dir + "/tcp.txt", *ParseEulerConvention("zyx"), 1e-3);
  ASSERT_EQ(poses.size(), 2u);
  using Eigen::AngleAxisd;
  const Eigen::Matrix3d r = (AngleAxisd(2.1129, Eigen::Vector3d::UnitZ()) * AngleAxisd(0.7151, Eigen::Vector3d::UnitY()) *
                             AngleAxisd(-2.2371, Eigen::Vector3d::UnitX())).toRotationMatrix();
  EXPECT_TRUE(IsNearPose(poses[0], MakePose(r, Eigen::Vector3d(0.02089, -0.44314, 0.54578)), 1e-12, 1e-12));
  WriteText(dir + "/tcp.txt", "1 2 3 0 0 0.5\n1 2 3 0 0\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadEulerPoseRows(dir + "/tcp.txt", *ParseEulerConvention("zyx"), 1e-3); }),
                           "tcp.txt", "2", "expected 6 values"));
}

// A ViSP folder with points_<i>.txt beside the robot poses, units from dataset.yaml.
TEST(PointDataset, ViSPPosesWithPointFiles) {
  const std::string dir = ScratchDir("point_dataset");
  for (int i = 1; i <= 3; ++i) {
    WriteVispPoseYaml(dir + "/pose_fPe_" + std::to_string(i) + ".yaml",
                      MakePose(ExpSO3(Eigen::Vector3d(0.1 * i, 0, 0)), Eigen::Vector3d(0.1, 0.2, 0.3)));
    WriteText(dir + "/points_" + std::to_string(i) + ".txt", "0 10 20 400\n1 40 20 400\n");
  }
  WriteText(dir + "/dataset.yaml", "points:\n  unit: mm\n");
  const Dataset d = LoadDataset(dir);
  EXPECT_EQ(d.layout, "visp");
  EXPECT_EQ(d.samples_with_points, 3);
  ASSERT_EQ(d.samples[2].points.size(), 2u);
  EXPECT_NEAR(d.samples[2].points[1].p_in_cam_m.x(), 0.040, 1e-15);
  EXPECT_NE(d.samples[2].points_path.find("points_3.txt"), std::string::npos);
  for (const std::string& n : d.notes) EXPECT_EQ(n.find("no camera intrinsics"), std::string::npos) << n;

  WriteText(dir + "/points_9.txt", "0 10 20 400\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { LoadDataset(dir); }), "points_9.txt", "9", "has no robot pose pose_fPe_9.yaml"));
  fs::remove(dir + "/points_9.txt");
  WriteText(dir + "/dataset.yaml", "points:\n  unit: inch\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { LoadDataset(dir); }), "dataset.yaml", "", "'points.unit' must be m or mm"));
}

TEST(PointDataset, Jin3dLayoutIsDetectedWithoutAManifest) {
  const std::string dir = ScratchDir("jin3d_layout");
  fs::create_directories(dir + "/robot");
  fs::create_directories(dir + "/pointUndistort");
  WriteText(dir + "/robot/tcp.txt", "20 -443 545 -2.2 0.7 2.1\n55 -376 544 -2.2 0.72 2.19\n85 -344 514 -2.1 0.81 2.35");
  WriteText(dir + "/pointUndistort/2_undistort.txt", "0 54.9 68.3 470.9\n0 750.6 487.7 0\n");
  const Dataset d = LoadDataset(dir);
  EXPECT_EQ(d.layout, "jin3d");
  ASSERT_EQ(d.samples.size(), 3u);
  EXPECT_EQ(d.samples_with_points, 1);
  EXPECT_TRUE(d.samples[0].points.empty());
  ASSERT_EQ(d.samples[1].points.size(), 1u);
  EXPECT_NEAR(d.samples[1].points[0].p_in_cam_m.z(), 0.4709, 1e-15);
  EXPECT_NEAR(d.samples[2].base_from_flange.translation().x(), 0.085, 1e-15);

  WriteText(dir + "/pointUndistort/7_undistort.txt", "0 54.9 68.3 470.9\n0 750.6 487.7 0\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { LoadDataset(dir); }), "7_undistort.txt", "7", "has no robot pose"));
}

TEST(FlangePoses, TextRowsAndPoseFolder) {
  const std::string dir = ScratchDir("flange_poses");
  WriteText(dir + "/poses.txt", "# x y z qx qy qz qw\n0.1 0.2 0.3 0 0 0 1\n0.1, 0.2, 0.3, 0, 0, 0.7071067811865476, 0.7071067811865476\n");
  const auto p = ReadFlangePoses(dir + "/poses.txt");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].id, "3");
  EXPECT_NEAR(RotationDistanceRad(p[1].base_from_flange.linear(), Eigen::Matrix3d::Identity()), 3.14159265358979 / 2, 1e-12);
  WriteText(dir + "/poses.txt", "0.1 0.2 0.3 0 0 0 2\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadFlangePoses(dir + "/poses.txt"); }), "poses.txt", "1", "not unit"));
  fs::create_directories(dir + "/folder");
  WriteVispPoseYaml(dir + "/folder/pose_fPe_2.yaml", MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3)));
  const auto q = ReadFlangePoses(dir + "/folder");
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].id, "2");
}

TEST(TruthPoints, PointsInBaseRoundTripAndManifestUnit) {
  Truth t;
  t.flange_from_cam = MakePose(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(0.01, 0.02, 0.03));
  t.points_in_base = {{0, Eigen::Vector3d(0.45, -0.05, 0.02)}, {5, Eigen::Vector3d(0.1, 1e-17, -3)}};
  const std::string dir = ScratchDir("truth_points");
  WriteTruthYaml(dir + "/truth.yaml", t);
  const Truth r = ReadTruthYaml(dir + "/truth.yaml");
  ASSERT_EQ(r.points_in_base.size(), 2u);
  EXPECT_EQ(r.points_in_base[1].id, 5);
  EXPECT_EQ(r.points_in_base[1].position_m, t.points_in_base[1].position_m);
  WriteText(dir + "/truth.yaml", test::ReadText(dir + "/truth.yaml") + "  - {id: 5, position_m: [0, 0, 0]}\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadTruthYaml(dir + "/truth.yaml"); }), "truth.yaml", "", "given twice"));

  Manifest m;
  m.points_scale_to_m = 1e-3;
  WriteText(dir + "/dataset.yaml", FormatManifest(m));
  EXPECT_EQ(ReadManifest(dir + "/dataset.yaml").points_scale_to_m, 1e-3);
}

}  // namespace
}  // namespace handeye::io
