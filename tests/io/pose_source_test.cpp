// robot_poses: / target_poses: blocks of dataset.yaml: every controller preset against a worked
// example computed with the vendor's own formula, round trips of every preset, the table and
// per-sample file layouts, the errors (file, line, column), and the existing layouts' readings.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "handeye/io/dataset.h"
#include "handeye/io/file_util.h"
#include "handeye/io/manifest.h"
#include "handeye/io/pose_presets.h"
#include "handeye/io/pose_source.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"
#include "io_test_util.h"

namespace handeye::io {
namespace {

using test::CatchIoError;
using test::MessageNames;
using test::WriteText;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Hamilton quaternion -> matrix, written out.
Eigen::Matrix3d QuatMatrix(double w, double x, double y, double z) {
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return r;
}

// The Basler/Roboception formula for R = rz(c) ry(b) rx(a) (KUKA with (a, b, c) = (C, B, A),
// FANUC (W, P, R), Yaskawa (Rx, Ry, Rz)), angles in degrees.
Eigen::Matrix3d ZyxVendor(double a_deg, double b_deg, double c_deg) {
  const double a = a_deg * kDeg, b = b_deg * kDeg, c = c_deg * kDeg;
  const double x = std::cos(c / 2) * std::cos(b / 2) * std::sin(a / 2) - std::sin(c / 2) * std::sin(b / 2) * std::cos(a / 2);
  const double y = std::cos(c / 2) * std::sin(b / 2) * std::cos(a / 2) + std::sin(c / 2) * std::cos(b / 2) * std::sin(a / 2);
  const double z = std::sin(c / 2) * std::cos(b / 2) * std::cos(a / 2) - std::cos(c / 2) * std::sin(b / 2) * std::sin(a / 2);
  const double w = std::cos(c / 2) * std::cos(b / 2) * std::cos(a / 2) + std::sin(c / 2) * std::sin(b / 2) * std::sin(a / 2);
  return QuatMatrix(w, x, y, z);
}

// Z-Y-Z: R = Rz(a) Ry(b) Rz(c), written out (Doosan A B C, Kawasaki O A T).
Eigen::Matrix3d Zyz(double a_deg, double b_deg, double c_deg) {
  const double a = a_deg * kDeg, b = b_deg * kDeg, c = c_deg * kDeg;
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c), sc = std::sin(c);
  Eigen::Matrix3d r;
  r << ca * cb * cc - sa * sc, -ca * cb * sc - sa * cc, ca * sb,
      sa * cb * cc + ca * sc, -sa * cb * sc + ca * cc, sa * sb,
      -sb * cc, sb * sc, cb;
  return r;
}

// Rodrigues, written out.
Eigen::Matrix3d Rodrigues(const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Vector3d k = w / th;
  Eigen::Matrix3d kx;
  kx << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
  return Eigen::Matrix3d::Identity() + std::sin(th) * kx + (1 - std::cos(th)) * kx * kx;
}

// A manifest-layout dataset: dataset.yaml plus one table `poses.txt` with two samples.
std::string MakeTableDataset(const std::string& name, const std::string& block, const std::string& table) {
  const std::string dir = handeye::test::ScratchDir(name);
  WriteText(dir + "/dataset.yaml", "robot_poses:\n" + block);
  WriteText(dir + "/poses.txt", table);
  return dir;
}

struct WorkedExample {
  const char* preset;
  const char* row;  // as the controller exports it
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation_m;
};

std::vector<WorkedExample> Examples() {
  Eigen::Matrix3d franka_r = Rodrigues(Eigen::Vector3d(2.9, 0.4, -0.3));
  std::ostringstream franka;
  franka.precision(17);
  const Eigen::Vector3d franka_t(0.307, -0.012, 0.487);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      franka << (j < 3 ? (i < 3 ? franka_r(i, j) : 0.0) : (i < 3 ? franka_t[i] : 1.0)) << (i == 3 && j == 3 ? "" : " ");
  static std::string franka_row;
  franka_row = franka.str();
  return {
      {"kuka", "512.3 -104.7 688.0 31.5 -12.25 170.0", ZyxVendor(170.0, -12.25, 31.5), {0.5123, -0.1047, 0.688}},
      {"abb", "600.5 12.0 455.25 0.1830127 0.6830127 0.1830127 0.6830127", QuatMatrix(0.1830127, 0.6830127, 0.1830127, 0.6830127),
       {0.6005, 0.012, 0.45525}},
      {"fanuc", "800.0 -50.0 300.0 179.5 -2.0 45.0", ZyxVendor(179.5, -2.0, 45.0), {0.8, -0.05, 0.3}},
      {"yaskawa", "350.0 120.0 410.0 -178.0 3.5 -92.0", ZyxVendor(-178.0, 3.5, -92.0), {0.35, 0.12, 0.41}},
      {"doosan", "400.0 10.0 500.0 30.0 150.0 -60.0", Zyz(30.0, 150.0, -60.0), {0.4, 0.01, 0.5}},
      {"ur", "0.4321 -0.2 0.35 2.2214 -2.2214 0.0", Rodrigues(Eigen::Vector3d(2.2214, -2.2214, 0.0)), {0.4321, -0.2, 0.35}},
      {"franka", franka_row.c_str(), franka_r, franka_t},
      {"ros", "0.5 0.1 0.3 0.6830127 0.1830127 0.6830127 0.1830127", QuatMatrix(0.1830127, 0.6830127, 0.1830127, 0.6830127),
       {0.5, 0.1, 0.3}},
      {"kawasaki", "420.0 -35.0 610.0 20.0 135.0 -60.0", Zyz(20.0, 135.0, -60.0), {0.42, -0.035, 0.61}},
  };
}

TEST(PosePresets, EveryPresetHasAWorkedExampleAndASource) {
  std::set<std::string> covered;
  for (const WorkedExample& e : Examples()) covered.insert(e.preset);
  for (const PosePreset& p : PosePresets()) {
    EXPECT_TRUE(covered.count(p.name)) << p.name;
    EXPECT_FALSE(p.source.empty()) << p.name;
    EXPECT_FALSE(p.reading.inverted) << p.name;
  }
  EXPECT_EQ(FindPosePreset("Motoman"), FindPosePreset("yaskawa"));
  EXPECT_EQ(FindPosePreset("nope"), nullptr);
}

TEST(PosePresets, EachPresetReadsItsWorkedExample) {
  for (const WorkedExample& e : Examples()) {
    const std::string dir = MakeTableDataset(std::string("preset_") + e.preset, std::string("  preset: ") + e.preset + "\n  table: poses.txt\n",
                                             std::string("# exported by the controller\n") + e.row + "\n");
    const Dataset ds = LoadDataset(dir);
    ASSERT_EQ(ds.layout, "manifest");
    ASSERT_EQ(ds.samples.size(), 1u) << e.preset;
    const Pose expected = MakePose(e.rotation, e.translation_m);
    // The example rows print 7 decimals of a quaternion (ABB, ROS): 1e-6 rad.
    EXPECT_TRUE(handeye::test::IsNearPose(ds.samples[0].base_from_flange, expected, 1e-6, 1e-12)) << e.preset;
    EXPECT_EQ(ds.robot_reading, FindPosePreset(e.preset)->reading) << e.preset;
  }
}

TEST(PosePresets, RoundTripEveryPresetThroughATable) {
  std::mt19937_64 rng(handeye::test::TestSeed());
  for (const PosePreset& p : PosePresets()) {
    std::vector<Pose> poses;
    std::string table = "# header-less table, row k = sample k\n";
    for (int k = 0; k < 5; ++k) {
      poses.push_back(test::RandomPose(rng));
      const std::vector<double> v = PoseToValues(p.reading, poses.back());
      for (std::size_t i = 0; i < v.size(); ++i) table += (i ? " " : "") + FormatDouble(v[i]);
      table += "\n";
    }
    const Dataset ds = LoadDataset(MakeTableDataset("preset_roundtrip_" + p.name, "  preset: " + p.name + "\n  table: poses.txt\n", table));
    ASSERT_EQ(ds.samples.size(), 5u);
    for (int k = 0; k < 5; ++k) {
      EXPECT_TRUE(handeye::test::IsNearPose(ds.samples[static_cast<std::size_t>(k)].base_from_flange, poses[static_cast<std::size_t>(k)],
                                            1e-12, 1e-12)) << p.name;
      EXPECT_EQ(ds.samples[static_cast<std::size_t>(k)].id, std::to_string(k + 1));
    }
  }
}

TEST(PoseTable, CsvWithHeaderColumnsByNameIdColumnAndComments) {
  const std::string dir = MakeTableDataset(
      "table_csv",
      "  table: poses.txt\n  id_column: image\n  columns: [X, Y, Z, A, B, C]\n  rotation: euler\n  sequence: zyx\n"
      "  axes: intrinsic\n  angle_unit: deg\n  translation_unit: mm\n",
      "# KUKA export\nimage, A, B, C, X, Y, Z, status\n3, 90, 0, 0, 100, 200, 300, ok\n# a comment line\n\n7, 0, 0, 90, 1, 2, 3, ok\n");
  const Dataset ds = LoadDataset(dir);
  ASSERT_EQ(ds.samples.size(), 2u);
  EXPECT_EQ(ds.samples[0].id, "3");
  EXPECT_EQ(ds.samples[1].id, "7");
  EXPECT_TRUE(handeye::test::IsNearPose(ds.samples[0].base_from_flange,
                                        MakePose(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), {0.1, 0.2, 0.3}),
                                        1e-15, 1e-15));
  EXPECT_TRUE(handeye::test::IsNearPose(ds.samples[1].base_from_flange,
                                        MakePose(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(), {0.001, 0.002, 0.003}),
                                        1e-15, 1e-15));
  EXPECT_EQ(ds.samples[0].robot_values, (std::vector<double>{100, 200, 300, 90, 0, 0}));
  EXPECT_NE(ds.samples[0].pose_source.find("poses.txt line 3"), std::string::npos) << ds.samples[0].pose_source;
}

TEST(PoseTable, AnglesFirstByIndexSemicolons) {
  const std::string dir = MakeTableDataset(
      "table_angles_first", "  preset: yaskawa\n  table: poses.txt\n  order: rotation-first\n",
      "-178.0; 3.5; -92.0; 350.0; 120.0; 410.0\n");
  const Dataset ds = LoadDataset(dir);
  EXPECT_TRUE(handeye::test::IsNearPose(ds.samples[0].base_from_flange, MakePose(ZyxVendor(-178.0, 3.5, -92.0), {0.35, 0.12, 0.41}),
                                        1e-12, 1e-12));
  const std::string dir2 = MakeTableDataset("table_by_index", "  preset: yaskawa\n  table: poses.txt\n  columns: [4, 5, 6, 1, 2, 3]\n",
                                            "-178.0 3.5 -92.0 350.0 120.0 410.0\n");
  EXPECT_TRUE(handeye::test::IsNearPose(LoadDataset(dir2).samples[0].base_from_flange, ds.samples[0].base_from_flange, 0, 0));
}

TEST(PoseTable, OneFilePerSample) {
  const std::string dir = handeye::test::ScratchDir("pose_files");
  std::filesystem::create_directories(dir + "/robot");
  WriteText(dir + "/dataset.yaml", "robot_poses:\n  preset: franka\n  files: robot/pose_{id}.txt\n");
  PoseReading franka = FindPosePreset("franka")->reading;
  const Pose p1 = MakePose(Rodrigues({0.1, 2.0, 0.3}), {0.3, 0.1, 0.5});
  const Pose p2 = MakePose(Rodrigues({2.5, 0.2, -0.3}), {0.4, -0.1, 0.45});
  auto write = [&](const std::string& file, const Pose& p) {
    const auto v = PoseToValues(franka, p);
    std::string text = "# O_T_EE, 4 lines of 4\n";
    for (std::size_t i = 0; i < 16; ++i) text += FormatDouble(v[i]) + (i % 4 == 3 ? "\n" : " ");
    WriteText(dir + "/robot/" + file, text);
  };
  write("pose_02.txt", p2);
  write("pose_1.txt", p1);
  WriteText(dir + "/robot/notes.txt", "not a pose\n");
  const Dataset ds = LoadDataset(dir);
  ASSERT_EQ(ds.samples.size(), 2u);
  EXPECT_EQ(ds.samples[0].id, "1");
  EXPECT_EQ(ds.samples[1].id, "02");
  EXPECT_TRUE(handeye::test::IsNearPose(ds.samples[0].base_from_flange, p1, 1e-14, 1e-15));
  EXPECT_TRUE(handeye::test::IsNearPose(ds.samples[1].base_from_flange, p2, 1e-14, 1e-15));
}

TEST(PoseTable, ErrorsNameFileLineAndColumn) {
  const std::string kuka = "  preset: kuka\n  table: poses.txt\n";
  auto error = [&](const std::string& name, const std::string& block, const std::string& table) {
    return CatchIoError([&] { LoadDataset(MakeTableDataset(name, block, table)); });
  };
  EXPECT_TRUE(MessageNames(error("err_nan", kuka, "1 2 3 4 5 6\n1 2 3 4 x5 6\n"), "poses.txt", "",
                           "line 2, column 5: 'x5' is not a number"));
  EXPECT_TRUE(MessageNames(error("err_header_name", kuka, "X Y Z A B C\n1 2 3 4 5 oops\n"), "poses.txt", "",
                           "line 2, column 6 ('C'): 'oops' is not a number"));
  EXPECT_TRUE(MessageNames(error("err_quat", "  preset: abb\n  table: poses.txt\n", "1 2 3 0.5 0.5 0.5 0.5\n1 2 3 0.9 0.5 0.5 0.5\n"),
                           "poses.txt", "2", "line 2, columns 4-7: quaternion norm 1.2"));
  EXPECT_TRUE(MessageNames(error("err_matrix", "  rotation: matrix\n  table: poses.txt\n",
                                 "1 0 0 0.1 0 1 0 0.2 0 0 1.2 0.3 0 0 0 1\n"),
                           "poses.txt", "1", "the 3x3 block is not a rotation"));
  EXPECT_TRUE(MessageNames(error("err_count", kuka, "1 2 3 4 5\n"), "poses.txt", "", "has 5 value columns but euler intrinsic ZYX"));
  EXPECT_TRUE(MessageNames(error("err_short_row", "  preset: kuka\n  table: poses.txt\n  columns: [1, 2, 3, 4, 5, 6]\n",
                                 "1 2 3 4 5 6\n1 2 3\n"),
                           "poses.txt", "2", "line 2 has 3 columns"));
  EXPECT_TRUE(MessageNames(error("err_missing_name", "  preset: kuka\n  table: poses.txt\n  columns: [X, Y, Z, A, B, Q]\n",
                                 "X Y Z A B C\n1 2 3 4 5 6\n"),
                           "poses.txt", "", "column 'Q' is not in the header (X, Y, Z, A, B, C)"));
  EXPECT_TRUE(MessageNames(error("err_dup_id", "  preset: kuka\n  table: poses.txt\n  id_column: 1\n  columns: [2, 3, 4, 5, 6, 7]\n",
                                 "1 1 2 3 4 5 6\n01 1 2 3 4 5 6\n"),
                           "poses.txt", "01", "sample 01 again (first on line 1)"));
  EXPECT_TRUE(MessageNames(error("err_no_reading", "  table: poses.txt\n", "1 2 3 4 5 6\n"), "dataset.yaml", "",
                           "names pose files but not how they read"));
  EXPECT_TRUE(MessageNames(error("err_no_axes", "  table: poses.txt\n  rotation: euler\n  sequence: zyx\n", "1 2 3 4 5 6\n"), "dataset.yaml",
                           "", "needs 'axes'"));
  EXPECT_TRUE(MessageNames(error("err_wrong_key", "  preset: kuka\n  table: poses.txt\n  quaternion_order: wxyz\n", "1 2 3 4 5 6\n"),
                           "dataset.yaml", "", "'robot_poses.quaternion_order' is for rotation: quaternion"));
  EXPECT_TRUE(MessageNames(error("err_preset", "  preset: kukka\n  table: poses.txt\n", "1 2 3 4 5 6\n"), "dataset.yaml", "",
                           "'kukka' is not a known preset"));
  EXPECT_TRUE(MessageNames(error("err_line", "  preset: kuka\n  table: poses.txt\n  axes: sideways\n", "1 2 3 4 5 6\n"), "dataset.yaml", "",
                           "'robot_poses.axes' must be intrinsic or extrinsic, found 'sideways' (dataset.yaml line 4)"));
}

TEST(PoseBlock, DirectionInvertsTheVispLayoutPoses) {
  const std::string src = handeye::test::BundledDatasetDir("sim-eye-in-hand");
  const std::string dir = handeye::test::ScratchDir("visp_inverted");
  for (const auto& e : std::filesystem::directory_iterator(src))
    if (e.path().filename().string().rfind("pose_", 0) == 0) std::filesystem::copy_file(e.path(), dir + "/" + e.path().filename().string());
  const Dataset plain = LoadDataset(dir);
  EXPECT_EQ(plain.robot_reading, PoseReading{});
  // The files declared as the inverses they are not: the targets would be behind the camera.
  WriteText(dir + "/dataset.yaml", "robot_poses: {direction: flange_from_base}\ntarget_poses: {direction: target_from_cam}\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { LoadDataset(dir); }), "pose_cPo_", plain.samples.front().id, "behind the camera"));
  // The files written as the inverses, and declared so: the same poses as the plain files.
  for (const DatasetSample& s : plain.samples) {
    WriteText(dir + "/pose_fPe_" + s.id + ".yaml", FormatVispPoseYaml(s.base_from_flange.inverse()));
    WriteText(dir + "/pose_cPo_" + s.id + ".yaml", FormatVispPoseYaml(s.cam_from_target->inverse()));
  }
  const Dataset inv = LoadDataset(dir);
  ASSERT_EQ(inv.samples.size(), plain.samples.size());
  EXPECT_TRUE(inv.robot_reading.inverted);
  // Written with 17 significant digits and read back through exp/log of SO(3): a few ulp.
  for (std::size_t i = 0; i < inv.samples.size(); ++i) {
    EXPECT_TRUE(handeye::test::IsNearPose(inv.samples[i].base_from_flange, plain.samples[i].base_from_flange, 1e-14, 1e-14));
    EXPECT_TRUE(handeye::test::IsNearPose(*inv.samples[i].cam_from_target, *plain.samples[i].cam_from_target, 1e-14, 1e-14));
  }
}

TEST(PoseBlock, TargetPosesFromATable) {
  const std::string dir = MakeTableDataset("target_table", "  preset: ur\n  table: poses.txt\n", "0.4 0.1 0.3 0.1 0.2 0.3\n0.5 0.1 0.3 0.3 0.2 0.1\n");
  WriteText(dir + "/dataset.yaml", "robot_poses:\n  preset: ur\n  table: poses.txt\ntarget_poses:\n  preset: ros\n  table: board.csv\n"
                                   "  direction: target_from_cam\n");
  // target_from_cam: the camera 0.4 m behind the board (z = -0.4 in the board's frame).
  WriteText(dir + "/board.csv", "x,y,z,qx,qy,qz,qw\n0.01,0.02,-0.4,0,0,0,1\n0.02,0.02,-0.4,0,0,1,0\n");
  const Dataset ds = LoadDataset(dir);
  ASSERT_TRUE(ds.samples[1].cam_from_target);
  EXPECT_TRUE(ds.target_from_manifest);
  const Pose given = MakePose(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix(), {0.02, 0.02, -0.4});
  EXPECT_TRUE(handeye::test::IsNearPose(*ds.samples[1].cam_from_target, given.inverse(), 1e-15, 1e-15));
}

TEST(PoseBlock, ManifestRoundTripKeepsTheBlock) {
  const std::string dir = MakeTableDataset(
      "block_roundtrip",
      "  preset: kuka\n  table: poses.txt\n  header: false\n  delimiter: whitespace\n  columns: [1, 2, 3, 4, 5, 6]\n  rotation: euler\n"
      "  sequence: zyz\n  axes: extrinsic\n  angle_unit: rad\n  order: rotation-first\n  translation_unit: m\n  direction: flange_from_base\n",
      "1 2 3 4 5 6\n");
  const Manifest m = ReadManifest(dir + "/dataset.yaml");
  ASSERT_TRUE(m.robot_pose_source);
  WriteText(dir + "/again.yaml", FormatManifest(m));
  const Manifest r = ReadManifest(dir + "/again.yaml");
  EXPECT_EQ(FormatManifest(r), FormatManifest(m));
  const PoseReading a = ApplyReadingKeys(m.robot_pose_source->keys, PoseReading{}, "x", PoseRole::kRobot);
  const PoseReading b = ApplyReadingKeys(r.robot_pose_source->keys, PoseReading{}, "x", PoseRole::kRobot);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.Describe(), "euler extrinsic zyz, rad, rotation first, m, inverted");
}

TEST(PoseBlock, FormatReadingLinesReadsBackAsTheSameReading) {
  for (const PosePreset& p : PosePresets()) {
    for (bool inverted : {false, true}) {
      PoseReading reading = p.reading;
      reading.inverted = inverted;
      const std::string dir = handeye::test::ScratchDir("reading_lines_" + p.name + (inverted ? "_inv" : ""));
      WriteText(dir + "/dataset.yaml", FormatReadingLines(reading, PoseRole::kRobot));
      const Manifest m = ReadManifest(dir + "/dataset.yaml");
      EXPECT_EQ(ApplyReadingKeys(m.robot_pose_source->keys, PoseReading{}, "x", PoseRole::kRobot), reading) << p.name;
    }
  }
}

// Every existing layout declares its reading, and that reading of the stored values gives exactly
// the poses the layout's own reader produced (the convention check relies on it).
void ExpectReadingReproducesPoses(const Dataset& ds) {
  ASSERT_FALSE(ds.samples.empty());
  EXPECT_FALSE(ds.robot_reading_source.empty());
  for (const DatasetSample& s : ds.samples) {
    Pose p;
    PoseValueError err;
    ASSERT_TRUE(PoseFromValues(ds.robot_reading, s.robot_values, &p, &err, PoseTolerances{})) << s.id << ": " << err.reason;
    EXPECT_TRUE(handeye::test::IsNearPose(p, s.base_from_flange, 0.0, 0.0)) << ds.dir << " sample " << s.id;
    if (s.cam_from_target) {
      ASSERT_TRUE(PoseFromValues(ds.target_reading, s.target_values, &p, &err));
      EXPECT_TRUE(handeye::test::IsNearPose(p, *s.cam_from_target, 0.0, 0.0));
    }
  }
}

TEST(PoseBlock, BundledLayoutsDeclareTheirReading) {
  ExpectReadingReproducesPoses(LoadDataset(handeye::test::BundledDatasetDir("sim-eye-in-hand")));
  ExpectReadingReproducesPoses(LoadDataset(handeye::test::BundledDatasetDir("sim-eye-to-hand")));
}

TEST(PoseBlock, RealLayoutsDeclareTheirReading) {
  for (const char* name : {"visp-panda-d435-2022", "visp-franka-d435-2025", "rwhe-kuka1", "jin3d-eyeinhand-d415"}) {
    HANDEYE_REQUIRE_SHARED_DATASET(dir, name);
    ExpectReadingReproducesPoses(LoadDataset(dir));
  }
}

}  // namespace
}  // namespace handeye::io
