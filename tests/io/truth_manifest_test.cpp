#include <gtest/gtest.h>

#include <random>

#include "handeye/io/manifest.h"
#include "handeye/io/truth.h"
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
using test::WriteText;

TEST(TruthYaml, RoundTripsEyeInHandExactly) {
  std::mt19937_64 rng(handeye::test::TestSeed());
  Truth t;
  t.flange_from_cam = RandomPose(rng);
  t.base_from_target = RandomPose(rng);
  t.description = "handeye simulate --poses 20 --seed 7: \"quoted\"";
  const std::string dir = ScratchDir("truth_roundtrip");
  WriteTruthYaml(dir + "/truth.yaml", t);
  const Truth r = ReadTruthYaml(dir + "/truth.yaml");
  EXPECT_EQ(r.setup, Setup::kEyeInHand);
  EXPECT_EQ(r.description, t.description);
  EXPECT_TRUE(IsNearPose(r.flange_from_cam, t.flange_from_cam, 1e-15, 1e-16));
  EXPECT_TRUE(IsNearPose(r.base_from_target, t.base_from_target, 1e-15, 1e-16));
  EXPECT_EQ(r.flange_from_cam.translation(), t.flange_from_cam.translation());
}

TEST(TruthYaml, RoundTripsEyeToHand) {
  std::mt19937_64 rng(handeye::test::TestSeed());
  Truth t;
  t.setup = Setup::kEyeToHand;
  t.base_from_cam = RandomPose(rng);
  t.flange_from_target = RandomPose(rng);
  const std::string dir = ScratchDir("truth_e2h");
  WriteTruthYaml(dir + "/truth.yaml", t);
  const Truth r = ReadTruthYaml(dir + "/truth.yaml");
  EXPECT_EQ(r.setup, Setup::kEyeToHand);
  EXPECT_TRUE(IsNearPose(r.base_from_cam, t.base_from_cam, 1e-15, 1e-16));
  EXPECT_TRUE(IsNearPose(r.flange_from_target, t.flange_from_target, 1e-15, 1e-16));
}

TEST(TruthYaml, QuaternionAloneIsEnough) {
  const std::string dir = ScratchDir("truth_quat");
  WriteText(dir + "/truth.yaml",
            "setup: eye-in-hand\nflange_from_cam:\n  translation_m: [0.1, 0, 0]\n"
            "  quaternion_xyzw: [0, 0, 0.7071067811865476, 0.7071067811865476]\n"
            "base_from_target:\n  translation_m: [0, 0, 1]\n  rotation_vector_rad: [0, 0, 0]\n");
  const Truth r = ReadTruthYaml(dir + "/truth.yaml");
  EXPECT_NEAR(LogSO3(r.flange_from_cam.linear()).z(), M_PI / 2, 1e-15);
}

TEST(TruthYaml, DisagreeingRotationsAreAnError) {
  const std::string dir = ScratchDir("truth_disagree");
  WriteText(dir + "/truth.yaml",
            "flange_from_cam:\n  translation_m: [0.1, 0, 0]\n  rotation_vector_rad: [0, 0, 0.1]\n"
            "  quaternion_xyzw: [0, 0, 0, 1]\n"
            "base_from_target:\n  translation_m: [0, 0, 1]\n  rotation_vector_rad: [0, 0, 0]\n");
  const IoError e = CatchIoError([&] { ReadTruthYaml(dir + "/truth.yaml"); });
  EXPECT_TRUE(MessageNames(e, "truth.yaml", "", "'flange_from_cam' rotation_vector_rad and quaternion_xyzw disagree"));
}

TEST(TruthYaml, MissingPoseIsNamed) {
  const std::string dir = ScratchDir("truth_missing");
  WriteText(dir + "/truth.yaml", "setup: eye-in-hand\nflange_from_cam:\n  translation_m: [0.1, 0, 0]\n"
                                 "  rotation_vector_rad: [0, 0, 0]\n");
  const IoError e = CatchIoError([&] { ReadTruthYaml(dir + "/truth.yaml"); });
  EXPECT_TRUE(MessageNames(e, "truth.yaml", "", "missing pose 'base_from_target'"));
}

TEST(Manifest, RoundTripsEveryField) {
  Manifest m;
  m.name = "sim-d405-20";
  m.description = "20 poses: D405-like noise";
  m.board = BoardSpec{9, 6, 0.0262};
  m.setup = Setup::kEyeToHand;
  m.robot_translation_scale_to_m = 1e-3;
  m.euler = ParseEulerConvention("zyx");
  m.camera_file = "intrinsics.yaml";
  const std::string dir = ScratchDir("manifest_roundtrip");
  WriteText(dir + "/dataset.yaml", FormatManifest(m));
  const Manifest r = ReadManifest(dir + "/dataset.yaml");
  EXPECT_EQ(r.name, m.name);
  EXPECT_EQ(r.description, m.description);
  ASSERT_TRUE(r.board.has_value());
  EXPECT_EQ(r.board->cols, 9);
  EXPECT_EQ(r.board->rows, 6);
  EXPECT_EQ(r.board->square_m, 0.0262);
  EXPECT_EQ(r.setup, Setup::kEyeToHand);
  EXPECT_EQ(r.robot_translation_scale_to_m, 1e-3);
  ASSERT_TRUE(r.euler.has_value());
  EXPECT_EQ(r.euler->Name(), "zyx");
  EXPECT_EQ(r.camera_file, "intrinsics.yaml");
  EXPECT_EQ(FormatManifest(r), FormatManifest(m));
}

TEST(Manifest, AcceptsSquareSizeInMillimetres) {
  const std::string dir = ScratchDir("manifest_mm");
  WriteText(dir + "/dataset.yaml", "target: {type: chessboard, inner_corners: [28, 17], square_size_mm: 20}\n");
  const Manifest r = ReadManifest(dir + "/dataset.yaml");
  ASSERT_TRUE(r.board.has_value());
  EXPECT_EQ(r.board->cols, 28);
  EXPECT_DOUBLE_EQ(r.board->square_m, 0.020);
  EXPECT_FALSE(r.setup.has_value());
}

TEST(Manifest, EmptyManifestStatesNothing) {
  const std::string dir = ScratchDir("manifest_empty");
  WriteText(dir + "/dataset.yaml", "# nothing yet\n");
  const Manifest r = ReadManifest(dir + "/dataset.yaml");
  EXPECT_FALSE(r.board || r.setup || r.euler || r.robot_translation_scale_to_m);
}

TEST(Manifest, UnknownTopLevelKeyIsNamed) {
  const std::string dir = ScratchDir("manifest_unknown");
  WriteText(dir + "/dataset.yaml", "setup: eye-in-hand\ntagret: {type: chessboard}\n");
  const IoError e = CatchIoError([&] { ReadManifest(dir + "/dataset.yaml"); });
  EXPECT_TRUE(MessageNames(e, "dataset.yaml", "", "unknown key 'tagret'"));
}

TEST(Manifest, UnknownNestedKeyIsNamed) {
  const std::string dir = ScratchDir("manifest_unknown_nested");
  WriteText(dir + "/dataset.yaml", "target:\n  type: chessboard\n  square_size: 0.02\n");
  const IoError e = CatchIoError([&] { ReadManifest(dir + "/dataset.yaml"); });
  EXPECT_TRUE(MessageNames(e, "dataset.yaml", "", "unknown key 'square_size' in 'target'"));
}

TEST(Manifest, BadValuesAreNamed) {
  const std::string dir = ScratchDir("manifest_bad_values");
  WriteText(dir + "/dataset.yaml", "robot_poses: {translation_unit: inch}\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadManifest(dir + "/dataset.yaml"); }), "dataset.yaml", "",
                           "'robot_poses.translation_unit' must be m or mm, found 'inch'"));
  WriteText(dir + "/dataset.yaml", "setup: eye-on-hand\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadManifest(dir + "/dataset.yaml"); }), "dataset.yaml", "",
                           "found 'eye-on-hand'"));
  WriteText(dir + "/dataset.yaml", "target: {type: hexagons}\n");
  EXPECT_TRUE(MessageNames(CatchIoError([&] { ReadManifest(dir + "/dataset.yaml"); }), "dataset.yaml", "",
                           "'hexagons' is not supported"));
}

}  // namespace
}  // namespace handeye::io
