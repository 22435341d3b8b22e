// dataset.yaml `target:` for every target type (map and one-line forms), inline `camera:`
// intrinsics, and how LoadDataset combines them with --target and the chessboard facts.
#include <gtest/gtest.h>

#include <algorithm>

#include "handeye/io/dataset.h"
#include "handeye/io/manifest.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/test/datasets.h"
#include "io_test_util.h"

namespace handeye::io {
namespace {

using handeye::test::ScratchDir;
using test::CatchIoError;
using test::MessageNames;
using test::WriteText;

Manifest ReadText(const std::string& name, const std::string& yaml) {
  const std::string dir = ScratchDir(name);
  WriteText(dir + "/dataset.yaml", yaml);
  return ReadManifest(dir + "/dataset.yaml");
}

IoError ErrorOf(const std::string& name, const std::string& yaml) {
  const std::string dir = ScratchDir(name);
  WriteText(dir + "/dataset.yaml", yaml);
  return CatchIoError([&] { ReadManifest(dir + "/dataset.yaml"); });
}

TEST(ManifestTarget, MapFormOfEveryType) {
  struct Case {
    const char* yaml;
    const char* text;
  };
  const Case cases[] = {
      {"target: {type: circles, grid: [7, 5], spacing_mm: 30}\n", "circles:7x5:0.03"},
      {"target: {type: circles-asym, grid: [4, 11], spacing_m: 0.02, polarity: light-on-dark}\n",
       "circles-asym:4x11:0.02:light-on-dark"},
      {"target:\n  type: charuco\n  dictionary: DICT_5X5_100\n  squares: [8, 11]\n  square_size_mm: 30\n  marker_size_mm: 22\n",
       "charuco:DICT_5X5_100:8x11:0.03:0.022"},
      {"target: {type: apriltag, family: tag36h11, tag_size_m: 0.05}\n", "apriltag:tag36h11:0.05"},
      {"target: {type: apriltag, family: tag36h11, tags: [6, 6], tag_size_m: 0.04, gap_m: 0.012}\n",
       "apriltag:tag36h11:6x6:0.04:0.012"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.yaml);
    const Manifest m = ReadText("manifest_target_map", c.yaml);
    ASSERT_TRUE(m.target.has_value());
    EXPECT_FALSE(m.board.has_value());
    EXPECT_EQ(m.target->ToText(), c.text);
    // FormatManifest writes the map form back; it reads as the same target.
    const Manifest again = ReadText("manifest_target_map_again", FormatManifest(m));
    ASSERT_TRUE(again.target.has_value());
    EXPECT_EQ(again.target->ToText(), c.text);
  }
}

TEST(ManifestTarget, OneLineForm) {
  const Manifest m = ReadText("manifest_target_line", "target: \"charuco:DICT_5X5_100:8x11:30mm:22mm\"\n");
  ASSERT_TRUE(m.target.has_value());
  EXPECT_EQ(m.target->ToText(), "charuco:DICT_5X5_100:8x11:0.03:0.022");
  // A chessboard in one line is the chessboard facts, as the map form gives them.
  const Manifest b = ReadText("manifest_target_line_chess", "target: chessboard:9x6:26.2mm\n");
  ASSERT_TRUE(b.board.has_value());
  EXPECT_FALSE(b.target.has_value());
  EXPECT_EQ(b.board->cols, 9);
  EXPECT_DOUBLE_EQ(b.board->square_m, 0.0262);
  EXPECT_EQ(FormatManifest(b), FormatManifest(ReadText("manifest_target_map_chess",
                                                       "target: {inner_corners: [9, 6], square_size_m: 0.0262}\n")));
}

TEST(ManifestTarget, MissingOrBadKeysAreNamed) {
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e1", "target: {type: charuco, squares: [8, 11], square_size_m: 0.03, marker_size_m: 0.02}\n"),
                           "dataset.yaml", "", "a charuco target needs 'target.dictionary'"));
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e2", "target: {type: circles, grid: [7, 5]}\n"), "dataset.yaml", "",
                           "a circles target needs 'target.spacing_m'"));
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e3", "target: {type: circles, grid: [7, 5], spacing_m: 0.03, spacing_mm: 30}\n"),
                           "dataset.yaml", "", "give 'target.spacing_m' or 'target.spacing_mm', not both"));
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e4", "target: {type: circles, grid: [7, 5], spacing_m: 0.03, square_size_m: 0.03}\n"),
                           "dataset.yaml", "", "unknown key 'square_size_m' in 'target'"));
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e5", "target: {type: circles-asym, grid: [4, 11], spacing_m: 0.02, polarity: grey}\n"),
                           "dataset.yaml", "", "'target.polarity' must be dark-on-light or light-on-dark, found 'grey'"));
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e6", "target: \"charuco:DICT_5X5_100:8x11:0.03\"\n"), "dataset.yaml", "",
                           "charuco takes 4 fields"));
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e7", "target: {type: charuco, dictionary: DICT_5X5_100, squares: [8, 11], "
                                            "square_size_m: 0.02, marker_size_m: 0.03}\n"),
                           "dataset.yaml", "", "marker size must be positive and smaller than the square"));
  EXPECT_TRUE(MessageNames(ErrorOf("mt_e8", "target: [9, 6]\n"), "dataset.yaml", "", "'target' must be a map"));
}

TEST(ManifestCamera, InlineIntrinsicsRoundTrip) {
  const Manifest m = ReadText("manifest_camera",
                              "camera: {fx: 605.1, fy: 604.8, cx: 325.5, cy: 244.9, size: [640, 480], "
                              "distortion: [-0.1, 0.02, 0.001, -0.002]}\n");
  ASSERT_TRUE(m.camera.has_value());
  EXPECT_TRUE(m.camera_file.empty());
  EXPECT_EQ(m.camera->width_px, 640);
  EXPECT_EQ(m.camera->height_px, 480);
  EXPECT_DOUBLE_EQ(m.camera->fx_px, 605.1);
  EXPECT_DOUBLE_EQ(m.camera->cy_px, 244.9);
  EXPECT_DOUBLE_EQ(m.camera->distortion[0], -0.1);
  EXPECT_DOUBLE_EQ(m.camera->distortion[3], -0.002);
  EXPECT_DOUBLE_EQ(m.camera->distortion[4], 0.0);
  const Manifest again = ReadText("manifest_camera_again", FormatManifest(m));
  ASSERT_TRUE(again.camera.has_value());
  EXPECT_EQ(again.camera->distortion, m.camera->distortion);
  EXPECT_EQ(again.camera->fx_px, m.camera->fx_px);
  // The file form still reads as a file name.
  EXPECT_EQ(ReadText("manifest_camera_file", "camera: intrinsics.yaml\n").camera_file, "intrinsics.yaml");
}

TEST(ManifestCamera, BadInlineIntrinsicsAreNamed) {
  EXPECT_TRUE(MessageNames(ErrorOf("mc_e1", "camera: {fx: 600, fy: 600, cx: 320, size: [640, 480]}\n"), "dataset.yaml", "",
                           "inline 'camera' needs 'cy'"));
  EXPECT_TRUE(MessageNames(ErrorOf("mc_e2", "camera: {fx: -600, fy: 600, cx: 320, cy: 240, size: [640, 480]}\n"),
                           "dataset.yaml", "", "'camera.fx' and 'camera.fy' must be positive"));
  EXPECT_TRUE(MessageNames(ErrorOf("mc_e3", "camera: {fx: 600, fy: 600, cx: 320, cy: 240, size: [640]}\n"), "dataset.yaml",
                           "", "'camera.size' must be [width, height]"));
  EXPECT_TRUE(MessageNames(ErrorOf("mc_e4", "camera: {fx: 600, fy: 600, cx: 320, cy: 240, size: [640, 480], "
                                            "distortion: [0, 0, 0, 0, 0, 0.1]}\n"),
                           "dataset.yaml", "", "'camera.distortion' entry 6 is not zero"));
  EXPECT_TRUE(MessageNames(ErrorOf("mc_e5", "camera: {fx: 600, fy: 600, cx: 320, cy: 240, size: [640, 480], k1: 0.1}\n"),
                           "dataset.yaml", "", "unknown key 'k1' in 'camera'"));
  EXPECT_TRUE(MessageNames(ErrorOf("mc_e6", "camera: {fx: .nan, fy: 600, cx: 320, cy: 240, size: [640, 480]}\n"),
                           "dataset.yaml", "", "'camera.fx'"));
}

// A ViSP folder with three robot poses (images are placeholders: io never decodes them).
std::string Folder(const std::string& name, const std::string& manifest) {
  const std::string dir = ScratchDir(name);
  for (int i = 1; i <= 3; ++i) {
    WriteVispPoseYaml(dir + "/pose_fPe_" + std::to_string(i) + ".yaml",
                      MakePose(ExpSO3(Eigen::Vector3d(0.1 * i, 0.2, 0)), Eigen::Vector3d(0.1 * i, 0.2, 0.3)));
    WriteText(dir + "/image-" + std::to_string(i) + ".png", "png");
  }
  if (!manifest.empty()) WriteText(dir + "/dataset.yaml", manifest);
  return dir;
}

bool HasNote(const Dataset& d, const std::string& part) {
  return std::any_of(d.notes.begin(), d.notes.end(), [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

TEST(DatasetTarget, ManifestTargetAndInlineCamera) {
  const std::string dir = Folder("dt_manifest", "target: circles-asym:4x11:0.02\n"
                                                "camera: {fx: 600, fy: 601, cx: 319.5, cy: 239.5, size: [640, 480]}\n");
  const Dataset d = LoadDataset(dir);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->ToText(), "circles-asym:4x11:0.02");
  EXPECT_EQ(d.target_source, "dataset.yaml");
  EXPECT_FALSE(d.board.has_value());
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_DOUBLE_EQ(d.camera->fy_px, 601);
  EXPECT_NE(d.camera_path.find("dataset.yaml (camera:)"), std::string::npos);
}

TEST(DatasetTarget, CommandLineTargetOverridesTheFilesWithNotes) {
  const std::string dir = Folder("dt_override", "target: {inner_corners: [9, 6], square_size_m: 0.025}\n");
  WriteText(dir + "/chessboard-data.txt", "Chessboard\n9 x 6\nsquare size: 0.025 m\n");
  LoadOptions o;
  std::string why;
  o.target.emplace();
  ASSERT_TRUE(ParseTargetSpec("charuco:DICT_5X5_100:8x11:0.03:0.022", &*o.target, &why)) << why;
  const Dataset d = LoadDataset(dir, o);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kCharuco);
  EXPECT_EQ(d.target_source, "the command line");
  EXPECT_FALSE(d.board.has_value());
  EXPECT_TRUE(HasNote(d, "dataset.yaml describes a chessboard; using the charuco:DICT_5X5_100:8x11:0.03:0.022 target from the command line"));
  EXPECT_TRUE(HasNote(d, "chessboard-data.txt describes a chessboard"));
}

TEST(DatasetTarget, ChessboardFromAnySourceIsTheTarget) {
  // --target chessboard:... is the same as --board/--square: it overrides the files as they do.
  const std::string dir = Folder("dt_chess", "target: {inner_corners: [9, 6], square_size_m: 0.025}\n");
  LoadOptions o;
  std::string why;
  o.target.emplace();
  ASSERT_TRUE(ParseTargetSpec("chessboard:8x5:0.02", &*o.target, &why)) << why;
  const Dataset d = LoadDataset(dir, o);
  ASSERT_TRUE(d.board.has_value() && d.target.has_value());
  EXPECT_EQ(d.target->ToText(), "chessboard:8x5:0.02");
  EXPECT_TRUE(HasNote(d, "dataset.yaml says the board has 9x6 inner corners; using 8x5 from the command line"));
  // Without options, the manifest's chessboard.
  const Dataset m = LoadDataset(dir);
  ASSERT_TRUE(m.target.has_value());
  EXPECT_EQ(m.target->ToText(), "chessboard:9x6:0.025");
  // A partial chessboard is no target.
  const Dataset p = LoadDataset(Folder("dt_partial", "target: {inner_corners: [9, 6]}\n"));
  EXPECT_TRUE(p.board.has_value());
  EXPECT_FALSE(p.target.has_value());
}

TEST(DatasetTarget, BoardFlagsOverrideAManifestTargetWithANote) {
  const std::string dir = Folder("dt_board_over", "target: circles:7x5:0.03\n");
  LoadOptions o;
  o.board_cols = 9;
  o.board_rows = 6;
  o.square_m = 0.025;
  const Dataset d = LoadDataset(dir, o);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kChessboard);
  EXPECT_TRUE(HasNote(d, "dataset.yaml says the target is circles:7x5:0.03; using the chessboard from the command line"));
}

TEST(DatasetTarget, TargetAndBoardTogetherAreAnError) {
  const std::string dir = Folder("dt_both", "");
  LoadOptions o;
  o.board_cols = 9;
  o.board_rows = 6;
  o.target = TargetSpec::Chessboard({9, 6, 0.025});
  EXPECT_TRUE(MessageNames(CatchIoError([&] { LoadDataset(dir, o); }), dir, "", "not both"));
}

}  // namespace
}  // namespace handeye::io
