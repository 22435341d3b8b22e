#include "handeye/io/dataset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "handeye/io/camera_files.h"
#include "handeye/io/pose_yaml.h"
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

std::vector<std::string> Ids(const Dataset& d) {
  std::vector<std::string> ids;
  for (const auto& s : d.samples) ids.push_back(s.id);
  return ids;
}

bool HasNote(const Dataset& d, const std::string& part) {
  return std::any_of(d.notes.begin(), d.notes.end(),
                     [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

Pose PoseNumber(int i) {
  return MakePose(ExpSO3(Eigen::Vector3d(0.1 * i, -0.05 * i, 0.2)), Eigen::Vector3d(0.1 * i, 0.2, 0.3));
}

// A small ViSP 3.x folder: pose_fPe_<id>.yaml and image-<id>.png for each id (the "image" is a
// placeholder: io never decodes images).
std::string MakeVispFolder(const std::string& name, const std::vector<std::string>& ids) {
  const std::string dir = ScratchDir(name);
  for (const auto& id : ids) {
    WriteVispPoseYaml(dir + "/pose_fPe_" + id + ".yaml", PoseNumber(std::stoi(id)));
    WriteText(dir + "/image-" + id + ".png", "png");
  }
  return dir;
}

std::string RwheRow(double tx) {
  return "1 0 0 " + std::to_string(tx) + "\t0 1 0 0.5\t0 0 1 0.25\t0 0 0 1\n";
}

// ---- The three real layouts.

TEST(LoadDataset, VispPanda2022) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const Dataset d = LoadDataset(dir);
  EXPECT_EQ(d.layout, "visp");
  EXPECT_EQ(Ids(d), (std::vector<std::string>{"1", "2", "3", "4", "5", "6", "7", "8"}));
  const Eigen::Vector3d t = d.samples[0].base_from_flange.translation();
  EXPECT_NEAR(t.x(), -0.413401, 1e-12);
  EXPECT_NEAR(t.y(), -0.192101, 1e-12);
  EXPECT_NEAR(t.z(), 0.434186, 1e-12);
  for (const auto& s : d.samples) {
    EXPECT_EQ(s.image_path, dir + "/image-" + s.id + ".png");
    EXPECT_EQ(s.pose_source, dir + "/pose_fPe_" + s.id + ".yaml");
    EXPECT_FALSE(s.cam_from_target.has_value());
  }
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera_path, dir + "/camera.xml");
  EXPECT_EQ(d.camera->fx_px, 605.146728515625);
  EXPECT_EQ(d.camera->width_px, 640);
  // The square size (0.0262 m) is only in the tutorial text: the folder says nothing about the board.
  EXPECT_FALSE(d.board.has_value());
  EXPECT_TRUE(HasNote(d, "no board geometry"));
  EXPECT_EQ(d.setup, Setup::kEyeInHand);
  EXPECT_FALSE(d.truth.has_value());
}

TEST(LoadDataset, VispPanda2022WithCommandLineBoard) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  LoadOptions o;
  o.board_cols = 9;
  o.board_rows = 6;
  o.square_m = 0.0262;
  const Dataset d = LoadDataset(dir, o);
  ASSERT_TRUE(d.board.has_value());
  EXPECT_TRUE(d.board->IsValid());
  EXPECT_EQ(d.board->square_m, 0.0262);
  EXPECT_EQ(d.board_source, "the command line");
}

TEST(LoadDataset, VispFranka2025) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-franka-d435-2025");
  const Dataset d = LoadDataset(dir);
  EXPECT_EQ(d.layout, "visp-2025");
  EXPECT_EQ(Ids(d), (std::vector<std::string>{"1", "2", "3", "4", "5", "6", "7", "8"}));
  EXPECT_EQ(d.samples[0].image_path, dir + "/franka_image-1.png");
  EXPECT_NEAR(d.samples[0].base_from_flange.translation().x(), 0.335091, 1e-12);
  ASSERT_TRUE(d.board.has_value());
  EXPECT_EQ(d.board->cols, 9);
  EXPECT_EQ(d.board->rows, 6);
  EXPECT_DOUBLE_EQ(d.board->square_m, 0.0236);
  EXPECT_EQ(d.board_source, "chessboard-data.txt");
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera_path, dir + "/franka_camera.xml");
  EXPECT_EQ(d.camera->fx_px, 607.5931396484375);
  EXPECT_TRUE(d.notes.empty()) << d.notes.front();
}

TEST(LoadDataset, RwheKuka1) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "rwhe-kuka1");
  const Dataset d = LoadDataset(dir);
  EXPECT_EQ(d.layout, "rwhe");
  ASSERT_EQ(d.samples.size(), 30u);
  int with_image = 0;
  for (std::size_t k = 0; k < d.samples.size(); ++k) {
    const auto& s = d.samples[k];
    const std::string expected_id = (k + 1 < 10 ? "0" : "") + std::to_string(k + 1);
    EXPECT_EQ(s.id, expected_id);
    EXPECT_EQ(s.pose_source, dir + "/RobotPosesVec.txt row " + std::to_string(k + 1));
    if (!s.image_path.empty()) {
      ++with_image;
      EXPECT_EQ(s.image_path, dir + "/" + s.id + ".png");
    }
  }
  EXPECT_EQ(with_image, 27);
  for (const char* missing : {"10", "19", "30"}) {
    const auto it = std::find_if(d.samples.begin(), d.samples.end(),
                                 [&](const DatasetSample& s) { return s.id == missing; });
    ASSERT_NE(it, d.samples.end());
    EXPECT_TRUE(it->image_path.empty()) << missing;
    EXPECT_TRUE(HasNote(d, std::string("row ") + missing + " has no image " + missing + ".png")) << missing;
  }
  // Row 1 of PROVENANCE.md, read row-major: R(0,1) = +0.000012689, R(1,0) = -0.000012689 and the
  // translation is entries 4, 8, 12.
  const Pose& p = d.samples[0].base_from_flange;
  EXPECT_NEAR(p.translation().x(), 1.204997681, 1e-9);
  EXPECT_NEAR(p.translation().y(), -0.808000305, 1e-9);
  EXPECT_NEAR(p.translation().z(), 0.523998047, 1e-9);
  EXPECT_NEAR(p.linear()(0, 1), 0.000012689, 1e-9);
  EXPECT_NEAR(p.linear()(1, 0), -0.000012689, 1e-9);
  EXPECT_NEAR(p.linear()(1, 2), -0.000003979, 1e-9);
  ASSERT_TRUE(d.board.has_value());
  EXPECT_DOUBLE_EQ(d.board->square_m, 0.020);
  EXPECT_EQ(d.board->cols, 0);  // 28 x 17 is only in the provenance notes
  EXPECT_NE(d.board_source.find("square size from squaresize.txt"), std::string::npos) << d.board_source;
  EXPECT_TRUE(HasNote(d, "board inner corners unknown"));
  EXPECT_FALSE(d.camera.has_value());
  EXPECT_TRUE(HasNote(d, "no camera intrinsics"));
}

// ---- Scratch datasets: good cases.

TEST(LoadDataset, SimulatedLayoutWithManifestAndTruth) {
  const std::string dir = MakeVispFolder("ds_sim", {"1", "2", "3"});
  for (const char* id : {"1", "2", "3"}) {
    WriteVispPoseYaml(dir + "/pose_cPo_" + std::string(id) + ".yaml", PoseNumber(10));
  }
  CameraIntrinsics cam;
  cam.width_px = 848;
  cam.height_px = 480;
  cam.fx_px = cam.fy_px = 430.0;
  cam.cx_px = 424.0;
  cam.cy_px = 240.0;
  cam.distortion = {0.01, -0.02, 0, 0, 0};
  WriteOpenCvCameraYaml(dir + "/intrinsics.yaml", cam);
  WriteText(dir + "/dataset.yaml",
            "name: sim\ntarget: {type: chessboard, inner_corners: [9, 6], square_size_m: 0.0262}\n"
            "setup: eye-in-hand\ncamera: intrinsics.yaml\n");
  Truth truth;
  truth.flange_from_cam = PoseNumber(4);
  truth.base_from_target = PoseNumber(5);
  WriteTruthYaml(dir + "/truth.yaml", truth);

  const Dataset d = LoadDataset(dir);
  EXPECT_EQ(d.layout, "visp");
  ASSERT_EQ(d.samples.size(), 3u);
  ASSERT_TRUE(d.samples[1].cam_from_target.has_value());
  EXPECT_TRUE(IsNearPose(*d.samples[1].cam_from_target, PoseNumber(10), 1e-15, 1e-15));
  EXPECT_TRUE(IsNearPose(d.samples[1].base_from_flange, PoseNumber(2), 1e-15, 1e-15));
  ASSERT_TRUE(d.board.has_value());
  EXPECT_EQ(d.board->cols, 9);
  EXPECT_EQ(d.board_source, "dataset.yaml");
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->distortion[1], -0.02);
  ASSERT_TRUE(d.truth.has_value());
  EXPECT_TRUE(IsNearPose(d.truth->flange_from_cam, truth.flange_from_cam, 1e-15, 1e-16));
  ASSERT_TRUE(d.manifest.has_value());
  EXPECT_EQ(d.manifest->name, "sim");
  EXPECT_TRUE(d.notes.empty()) << d.notes.front();
}

TEST(LoadDataset, IdsSortNumericallyNotAlphabetically) {
  const std::string dir = MakeVispFolder("ds_sort", {"10", "2", "1", "33"});
  EXPECT_EQ(Ids(LoadDataset(dir)), (std::vector<std::string>{"1", "2", "10", "33"}));
}

TEST(LoadDataset, PoseWithoutImageIsKeptWithANote) {
  const std::string dir = MakeVispFolder("ds_no_image", {"1", "2", "3"});
  fs::remove(dir + "/image-2.png");
  const Dataset d = LoadDataset(dir);
  ASSERT_EQ(d.samples.size(), 3u);
  EXPECT_TRUE(d.samples[1].image_path.empty());
  EXPECT_TRUE(HasNote(d, "pose_fPe_2.yaml has no image image-2.png"));
}

TEST(LoadDataset, CommandLineOverridesManifestWithNotes) {
  const std::string dir = MakeVispFolder("ds_override", {"1", "2"});
  WriteText(dir + "/dataset.yaml",
            "target: {inner_corners: [9, 6], square_size_mm: 26.2}\nsetup: eye-in-hand\n");
  LoadOptions o;
  o.board_cols = 8;
  o.board_rows = 5;
  o.setup = Setup::kEyeToHand;
  const Dataset d = LoadDataset(dir, o);
  ASSERT_TRUE(d.board.has_value());
  EXPECT_EQ(d.board->cols, 8);
  EXPECT_DOUBLE_EQ(d.board->square_m, 0.0262);
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
  EXPECT_NE(d.board_source.find("inner corners from the command line"), std::string::npos);
  EXPECT_NE(d.board_source.find("square size from dataset.yaml"), std::string::npos);
  EXPECT_TRUE(HasNote(d, "dataset.yaml says the board has 9x6 inner corners; using 8x5 from the command line"));
  EXPECT_TRUE(HasNote(d, "dataset.yaml says eye-in-hand; using eye-to-hand"));
}

TEST(LoadDataset, MillimetreRobotPosesAreConverted) {
  const std::string dir = ScratchDir("ds_mm");
  WriteText(dir + "/RobotPosesVec.txt", RwheRow(1205.0) + RwheRow(1005.0));
  WriteText(dir + "/1.png", "png");
  WriteText(dir + "/dataset.yaml", "robot_poses: {translation_unit: mm}\n");
  const Dataset d = LoadDataset(dir);
  EXPECT_DOUBLE_EQ(d.samples[0].base_from_flange.translation().x(), 1.205);
  EXPECT_DOUBLE_EQ(d.samples[1].base_from_flange.translation().y(), 0.0005);
  EXPECT_TRUE(HasNote(d, "converted from mm"));
}

TEST(LoadDataset, GeneralPrefixFor2025Layout) {
  const std::string dir = ScratchDir("ds_prefix");
  WriteVispPoseYaml(dir + "/ur5_pose_rPe_1.yaml", PoseNumber(1));
  WriteText(dir + "/ur5_image-1.png", "png");
  WriteText(dir + "/ur5_image-2.png", "png");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "ur5_image-2.png", "2", "has no robot pose ur5_pose_rPe_2.yaml"));
  fs::remove(dir + "/ur5_image-2.png");
  EXPECT_EQ(LoadDataset(dir).layout, "visp-2025");
}

// ---- Bad inputs, one test each.

TEST(LoadDatasetErrors, MissingFolder) {
  const std::string dir = ScratchDir("ds_missing") + "/nope";
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "ds_missing/nope", "", "dataset folder does not exist"));
}

TEST(LoadDatasetErrors, FolderMatchingNoLayoutListsWhatWasLookedFor) {
  const std::string dir = ScratchDir("ds_nolayout");
  WriteText(dir + "/image-1.png", "png");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "ds_nolayout", "", "pose_fPe_<i>.yaml"));
  EXPECT_TRUE(MessageNames(e, "ds_nolayout", "", "pose_rPe_<i>.yaml"));
  EXPECT_TRUE(MessageNames(e, "ds_nolayout", "", "RobotPosesVec.txt"));
}

TEST(LoadDatasetErrors, DirectoryInPlaceOfPoseFile) {
  const std::string dir = MakeVispFolder("ds_dir_pose", {"1", "2"});
  fs::remove(dir + "/pose_fPe_2.yaml");
  fs::create_directory(dir + "/pose_fPe_2.yaml");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_2.yaml", "2", "is a directory"));
}

TEST(LoadDatasetErrors, MalformedPoseYaml) {
  const std::string dir = MakeVispFolder("ds_malformed", {"1", "2", "3"});
  WriteText(dir + "/pose_fPe_3.yaml", "rows: 6\ncols: 1\ndata: [[1], [2\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_3.yaml", "3", "malformed YAML"));
}

TEST(LoadDatasetErrors, WrongNumberOfValues) {
  const std::string dir = MakeVispFolder("ds_count", {"1", "2", "3"});
  WriteText(dir + "/pose_fPe_3.yaml", "rows: 6\ncols: 1\ndata: \n  - [1]\n  - [2]\n  - [3]\n  - [4]\n  - [5]\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_3.yaml", "3", "expected 6 numbers under 'data', found 5"));
}

TEST(LoadDatasetErrors, NanInPose) {
  const std::string dir = MakeVispFolder("ds_nan", {"1", "2"});
  WriteText(dir + "/pose_fPe_2.yaml", "rows: 6\ncols: 1\ndata: \n  - [nan]\n  - [2]\n  - [3]\n  - [0]\n  - [0]\n  - [0]\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_2.yaml", "2", "'data' entry 1 (tx) is NaN"));
}

TEST(LoadDatasetErrors, NanInTargetPose) {
  const std::string dir = MakeVispFolder("ds_nan_cpo", {"1", "2"});
  WriteText(dir + "/pose_cPo_2.yaml", "data: [0, 0, .nan, 0, 0, 0]\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "pose_cPo_2.yaml", "2", "'data' entry 3 (tz) is NaN"));
}

TEST(LoadDatasetErrors, NonOrthonormalRotation) {
  const std::string dir = ScratchDir("ds_ortho");
  WriteText(dir + "/RobotPosesVec.txt", RwheRow(1.0) + "1.001 0 0 1\t0 1 0 0\t0 0 1 0\t0 0 0 1\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "RobotPosesVec.txt", "2", "row 2: rotation is not orthonormal (max |R^T R - I| = 0.002"));
}

TEST(LoadDatasetErrors, DuplicateIds) {
  const std::string dir = MakeVispFolder("ds_duplicate", {"1", "2"});
  WriteVispPoseYaml(dir + "/pose_fPe_01.yaml", PoseNumber(1));
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "pose_fPe_", "", "duplicate robot pose id"));
  EXPECT_NE(std::string(e.what()).find("pose_fPe_01.yaml"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("pose_fPe_1.yaml"), std::string::npos) << e.what();
}

TEST(LoadDatasetErrors, ImageWithoutPose) {
  const std::string dir = MakeVispFolder("ds_image_no_pose", {"1", "2", "3"});
  fs::remove(dir + "/pose_fPe_2.yaml");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "image-2.png", "2", "image image-2.png has no robot pose pose_fPe_2.yaml"));
}

TEST(LoadDatasetErrors, TargetPoseWithoutRobotPose) {
  const std::string dir = MakeVispFolder("ds_cpo_no_pose", {"1", "2"});
  WriteVispPoseYaml(dir + "/pose_cPo_7.yaml", PoseNumber(7));
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "pose_cPo_7.yaml", "7", "has no robot pose pose_fPe_7.yaml"));
}

TEST(LoadDatasetErrors, RwheImageBeyondLastRow) {
  const std::string dir = ScratchDir("ds_rwhe_extra_image");
  WriteText(dir + "/RobotPosesVec.txt", RwheRow(1.0) + RwheRow(2.0));
  WriteText(dir + "/03.png", "png");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "03.png", "03", "has no robot pose: "));
  EXPECT_NE(std::string(e.what()).find("RobotPosesVec.txt has rows 1..2"), std::string::npos) << e.what();
}

TEST(LoadDatasetErrors, UnknownManifestKey) {
  const std::string dir = MakeVispFolder("ds_manifest_typo", {"1", "2"});
  WriteText(dir + "/dataset.yaml", "setpu: eye-in-hand\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "dataset.yaml", "", "unknown key 'setpu'"));
}

TEST(LoadDatasetErrors, RwheRowWith15Numbers) {
  const std::string dir = ScratchDir("ds_rwhe_15");
  WriteText(dir + "/RobotPosesVec.txt", RwheRow(1.0) + RwheRow(2.0) + "1 0 0 1\t0 1 0 0\t0 0 1 0\t0 0 1\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "RobotPosesVec.txt", "3", "row 3: expected 16 numbers (a row-major 4x4 matrix), found 15"));
}

TEST(LoadDatasetErrors, RwheBadLastMatrixRow) {
  const std::string dir = ScratchDir("ds_rwhe_last_row");
  WriteText(dir + "/RobotPosesVec.txt", "1 0 0 1\t0 1 0 0\t0 0 1 0\t0 0 1 1\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "RobotPosesVec.txt", "1", "row 1: last matrix row must be 0 0 0 1"));
}

TEST(LoadDatasetErrors, RwheBlankLineInTheMiddle) {
  const std::string dir = ScratchDir("ds_rwhe_blank");
  WriteText(dir + "/RobotPosesVec.txt", RwheRow(1.0) + "\n" + RwheRow(2.0) + "\n\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "RobotPosesVec.txt", "2", "row 2 is empty"));
}

TEST(LoadDatasetErrors, SquareSizeWithoutUnit) {
  const std::string dir = ScratchDir("ds_rwhe_square");
  WriteText(dir + "/RobotPosesVec.txt", RwheRow(1.0));
  WriteText(dir + "/squaresize.txt", "20\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "squaresize.txt", "", "must be a positive length with a unit"));
}

TEST(LoadDatasetErrors, MalformedChessboardData) {
  const std::string dir = MakeVispFolder("ds_chessboard_data", {"1"});
  WriteText(dir + "/chessboard-data.txt", "Chessboard\n9 by 6\nsquare size: 0.0236 m\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "chessboard-data.txt", "", "line 2: expected '<cols> x <rows>'"));
}

TEST(LoadDatasetErrors, SeveralLayoutsInOneFolder) {
  const std::string dir = MakeVispFolder("ds_two_layouts", {"1"});
  WriteText(dir + "/RobotPosesVec.txt", RwheRow(1.0));
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "ds_two_layouts", "", "several robot pose sets"));
}

TEST(LoadDatasetErrors, BrokenCameraFileIsNamed) {
  const std::string dir = MakeVispFolder("ds_camera_broken", {"1"});
  WriteText(dir + "/camera.xml", "<root><camera>\n");
  const IoError e = CatchIoError([&] { LoadDataset(dir); });
  EXPECT_TRUE(MessageNames(e, "camera.xml", "", "malformed XML"));
}

}  // namespace
}  // namespace handeye::io
