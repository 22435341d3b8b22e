// Detection and PnP on the real ViSP data sets (../shared/datasets, read-only).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "handeye/detection/targets.h"
#include "handeye/test/cameras.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"

namespace handeye::detection {
namespace {

struct RealSet {
  const char* name;
  const char* prefix;  // image file name before the index
  BoardSpec board;
  CameraIntrinsics camera;
  // Bounds from the measured values (OpenCV 4.6, kAuto = classic on all 16 images):
  // panda per-image RMS 0.39-0.93 px, overall 0.61 px; franka 0.29-0.57 px, overall 0.43 px.
  // Those images are 8-bit, slightly blurred, and a full calibrateCamera on the same corners
  // still leaves 0.55 / 0.25 px, so the residual is the corners (and board flatness), not PnP.
  double max_image_rms_px;
  double max_overall_rms_px;
};

CameraIntrinsics Camera(double fx, double fy, double cx, double cy) {
  return test::PinholeCamera(640, 480, fx, fy, cx, cy);
}

void CheckDataset(const RealSet& set, const std::string& dir) {
  std::vector<ImageInput> inputs;
  for (int i = 1; i <= 8; ++i)
    inputs.push_back({std::to_string(i), dir + "/" + set.prefix + std::to_string(i) + ".png"});
  const std::vector<ImageResult> results = DetectTargets(inputs, set.board, set.camera);
  ASSERT_EQ(results.size(), 8u);
  double sum_sq = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ImageResult& r = results[i];
    SCOPED_TRACE(r.path);
    EXPECT_EQ(r.id, inputs[i].id);
    ASSERT_TRUE(r.corners.found) << r.corners.reason;
    ASSERT_TRUE(r.pose.ok) << r.pose.reason;
    EXPECT_EQ(r.corners.corners_px.size(), 54u);
    EXPECT_LT(r.pose.reprojection_rms_px, set.max_image_rms_px);
    // The board is 0.25-0.5 m in front of the camera in every image of both sets.
    const double z_m = r.pose.cam_from_target.translation().z();
    EXPECT_GT(z_m, 0.2);
    EXPECT_LT(z_m, 0.6);
    sum_sq += r.pose.reprojection_rms_px * r.pose.reprojection_rms_px;
  }
  EXPECT_LT(std::sqrt(sum_sq / 8.0), set.max_overall_rms_px);
}

TEST(RealData, VispPandaAllImagesDetected) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  // Intrinsics from visp-panda-d435-2022/camera.xml (kud = 0); board from its PROVENANCE.md.
  CheckDataset({"visp-panda-d435-2022", "image-", BoardSpec{9, 6, 0.0262},
                Camera(605.1467, 604.7915, 325.5325, 244.9508), 1.1, 0.75},
               dir);
}

TEST(RealData, VispFrankaAllImagesDetected) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-franka-d435-2025");
  // Intrinsics from visp-franka-d435-2025/franka_camera.xml; board from chessboard-data.txt.
  CheckDataset({"visp-franka-d435-2025", "franka_image-", BoardSpec{9, 6, 0.0236},
                Camera(607.5931, 607.5750, 323.4628, 243.2553), 0.7, 0.5},
               dir);
}

// Reads a ViSP vpPoseVector YAML ("data:" then six "- [v]" lines: t in m, theta-u in rad).
Pose ReadVispPoseVector(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> v;
  std::string line;
  while (std::getline(in, line)) {
    const auto open = line.find("- [");
    if (open != std::string::npos) v.push_back(std::stod(line.substr(open + 3)));
  }
  if (v.size() != 6) throw std::runtime_error("expected 6 values in " + path);
  return MakePose(ExpSO3(Eigen::Vector3d(v[3], v[4], v[5])), Eigen::Vector3d(v[0], v[1], v[2]));
}

// The board is fixed in the scene, so base_from_target = base_from_flange * flange_from_cam *
// cam_from_target must be the same in every image. With ViSP's own eMc (PROVENANCE.md) the
// spread is about 1 mm; a corner order flipped by 180 degrees in one image would move that
// image's target origin by the board diagonal (0.24 m) and turn it by pi.
TEST(RealData, VispPandaTargetIsFixedInTheBase) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const BoardSpec board{9, 6, 0.0262};
  const Pose flange_from_cam =
      MakePose(ExpSO3(Eigen::Vector3d(-0.00260441, 0.00671396, 0.02055947)),
               Eigen::Vector3d(-0.03609519, -0.05872368, 0.03030958));
  std::vector<ImageInput> inputs;
  for (int i = 1; i <= 8; ++i)
    inputs.push_back({std::to_string(i), dir + "/image-" + std::to_string(i) + ".png"});
  const auto results =
      DetectTargets(inputs, board, Camera(605.1467, 604.7915, 325.5325, 244.9508));
  std::vector<Pose> base_from_target;
  for (const ImageResult& r : results) {
    ASSERT_TRUE(r.usable()) << r.path;
    const Pose base_from_flange = ReadVispPoseVector(dir + "/pose_fPe_" + r.id + ".yaml");
    base_from_target.push_back(base_from_flange * flange_from_cam * r.pose.cam_from_target);
  }
  const Pose mean = MeanPose(base_from_target);
  for (std::size_t i = 0; i < base_from_target.size(); ++i) {
    SCOPED_TRACE(results[i].path);
    // Measured: worst image 1.33 deg and 1.9 mm from the mean (ViSP's eMc is an estimate too).
    EXPECT_TRUE(test::IsNearPose(base_from_target[i], mean, 3.0 * M_PI / 180.0, 0.005));
  }
}

}  // namespace
}  // namespace handeye::detection
