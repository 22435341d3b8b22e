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
