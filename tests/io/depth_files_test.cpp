// Depth images in the ViSP layouts and the manifest's depth scale (docs/IMAGES_AND_DEPTH.md 5).
#include <gtest/gtest.h>

#include <filesystem>

#include "handeye/io/dataset.h"
#include "handeye/io/manifest.h"
#include "handeye/io/points.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/test/datasets.h"
#include "io_test_util.h"

namespace handeye::io {
namespace {

std::string MakeDataset(const std::string& name) {
  const std::string dir = handeye::test::ScratchDir(name);
  for (int i = 1; i <= 2; ++i) WriteVispPoseYaml(dir + "/pose_fPe_" + std::to_string(i) + ".yaml", Pose::Identity());
  return dir;
}

TEST(DepthFiles, FramesAreFoundPerSampleInFrameOrderWithTheScale) {
  const std::string dir = MakeDataset("io_depth_frames");
  for (const char* f : {"/depth-1_2.png", "/depth-1_10.png", "/depth-1_1.png", "/depth-2.png"}) test::WriteText(dir + f, "x");
  test::WriteText(dir + "/dataset.yaml", "depth:\n  scale_m_per_unit: 0.0001\n");
  const Dataset ds = LoadDataset(dir);
  ASSERT_EQ(ds.samples.size(), 2u);
  ASSERT_EQ(ds.samples[0].depth_paths.size(), 3u);
  EXPECT_EQ(ds.samples[0].depth_paths[0], dir + "/depth-1_1.png");
  EXPECT_EQ(ds.samples[0].depth_paths[1], dir + "/depth-1_2.png");
  EXPECT_EQ(ds.samples[0].depth_paths[2], dir + "/depth-1_10.png");
  ASSERT_EQ(ds.samples[1].depth_paths.size(), 1u);
  EXPECT_EQ(ds.samples_with_depth, 2);
  ASSERT_TRUE(ds.depth_scale_m_per_unit);
  EXPECT_EQ(*ds.depth_scale_m_per_unit, 0.0001);
}

TEST(DepthFiles, MissingScaleIsANoteAndDepthWithoutPoseAnError) {
  const std::string dir = MakeDataset("io_depth_errors");
  test::WriteText(dir + "/depth-1.png", "x");
  const Dataset ds = LoadDataset(dir);
  EXPECT_FALSE(ds.depth_scale_m_per_unit);
  bool noted = false;
  for (const std::string& n : ds.notes) noted = noted || n.find("depth.scale_m_per_unit") != std::string::npos;
  EXPECT_TRUE(noted);
  test::WriteText(dir + "/depth-7_1.png", "x");
  EXPECT_TRUE(test::MessageNames(test::CatchIoError([&] { LoadDataset(dir); }), "depth-7_1.png", "7", "has no robot pose"));
  std::filesystem::remove(dir + "/depth-7_1.png");
  test::WriteText(dir + "/depth-1_01.png", "x");
  test::WriteText(dir + "/depth-1_1.png", "x");
  EXPECT_TRUE(test::MessageNames(test::CatchIoError([&] { LoadDataset(dir); }), "depth-1_", "1", "duplicate depth frame"));
}

TEST(DepthFiles, ManifestScaleRoundTripsAndIsChecked) {
  const std::string dir = handeye::test::ScratchDir("io_depth_manifest");
  Manifest m;
  m.depth_scale_m_per_unit = 0.001;
  test::WriteText(dir + "/dataset.yaml", FormatManifest(m));
  EXPECT_EQ(ReadManifest(dir + "/dataset.yaml").depth_scale_m_per_unit, 0.001);
  test::WriteText(dir + "/dataset.yaml", "depth:\n  scale_m_per_unit: 1\n");
  EXPECT_TRUE(test::MessageNames(test::CatchIoError([&] { ReadManifest(dir + "/dataset.yaml"); }), "dataset.yaml", "",
                                 "scale_m_per_unit"));
  test::WriteText(dir + "/dataset.yaml", "depth:\n  scale: 0.001\n");
  EXPECT_THROW(ReadManifest(dir + "/dataset.yaml"), IoError);
}

TEST(DepthFiles, ManifestPatternsFindImagesAndDepthFramesInFolders) {
  // A RealSense recording kept as color/000001.png and depth/000001_<k>.png beside ViSP pose files.
  const std::string dir = MakeDataset("io_depth_patterns");
  std::filesystem::create_directories(dir + "/color");
  std::filesystem::create_directories(dir + "/depth");
  for (const char* f : {"/color/000001.png", "/color/000002.png", "/depth/000001_2.png", "/depth/000001_10.png",
                        "/depth/000002_1.png", "/depth/notes.txt", "/image-1.png"})
    test::WriteText(dir + f, "x");
  Manifest m;
  m.depth_scale_m_per_unit = 0.001;
  m.image_pattern = "color/{id}.png";
  m.depth_pattern = "depth/{id}_{frame}.png";
  test::WriteText(dir + "/dataset.yaml", FormatManifest(m));
  const Manifest back = ReadManifest(dir + "/dataset.yaml");
  EXPECT_EQ(back.image_pattern, m.image_pattern);
  EXPECT_EQ(back.depth_pattern, m.depth_pattern);
  const Dataset ds = LoadDataset(dir);
  ASSERT_EQ(ds.samples.size(), 2u);
  EXPECT_EQ(ds.samples[0].image_path, dir + "/color/000001.png");  // the pattern replaces image-1.png
  ASSERT_EQ(ds.samples[0].depth_paths.size(), 2u);
  EXPECT_EQ(ds.samples[0].depth_paths[0], dir + "/depth/000001_2.png");
  EXPECT_EQ(ds.samples[0].depth_paths[1], dir + "/depth/000001_10.png");
  EXPECT_EQ(ds.samples[1].depth_paths, std::vector<std::string>{dir + "/depth/000002_1.png"});
  EXPECT_EQ(ds.samples_with_depth, 2);
  EXPECT_EQ(*ds.depth_scale_m_per_unit, 0.001);
}

TEST(DepthFiles, BadManifestPatternsNameTheKeyOrTheFile) {
  const std::string dir = MakeDataset("io_depth_pattern_errors");
  const std::string manifest = dir + "/dataset.yaml";
  auto expect_manifest_error = [&](const std::string& files, const std::string& what) {
    test::WriteText(manifest, "files:\n" + files);
    EXPECT_TRUE(test::MessageNames(test::CatchIoError([&] { LoadDataset(dir); }), "dataset.yaml", "", what)) << files;
  };
  expect_manifest_error("  image: color/frame.png\n", "needs {id} exactly once");
  expect_manifest_error("  image: color/{id}_{frame}.png\n", "depth only");
  expect_manifest_error("  depth: d{id}/x_{frame}.png\n", "placeholder in its folder");
  expect_manifest_error("  depth: ../d/{id}.png\n", "no '..'");
  expect_manifest_error("  depth: depth/{id}.png\n", "does not exist");
  expect_manifest_error("  colour: c/{id}.png\n", "colour");
  std::filesystem::create_directories(dir + "/depth");
  expect_manifest_error("  depth: depth/{id}.png\n", "matches no file");
  test::WriteText(dir + "/depth/9.png", "x");
  test::WriteText(manifest, "files:\n  depth: depth/{id}.png\n");
  EXPECT_TRUE(test::MessageNames(test::CatchIoError([&] { LoadDataset(dir); }), "depth/9.png", "9", "has no robot pose"));
  std::filesystem::remove(dir + "/depth/9.png");
  test::WriteText(dir + "/depth/1.png", "x");
  test::WriteText(dir + "/depth/01.png", "x");
  EXPECT_TRUE(test::MessageNames(test::CatchIoError([&] { LoadDataset(dir); }), "depth/", "1", "duplicate files.depth file"));
}

TEST(DepthFiles, PointsTextReadsBackExactly) {
  const std::vector<PointObservation> points = {{0, Eigen::Vector3d(0.1, -1.0 / 3, 0.45)}, {7, Eigen::Vector3d(1e-7, 2, 3)}};
  const std::string dir = handeye::test::ScratchDir("io_points_format");
  test::WriteText(dir + "/points_1.txt", FormatPointsTxt(points, "test"));
  const std::vector<PointRecord> r = ReadPointsTxt(dir + "/points_1.txt", "1");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].point_id, 7);
  EXPECT_EQ(r[0].p_in_cam_m, points[0].p_in_cam);
  EXPECT_EQ(r[1].p_in_cam_m, points[1].p_in_cam);
}

}  // namespace
}  // namespace handeye::io
