// EstimateTargetPose on exact projections: the pose must come back to machine precision.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/detection/target_pose.h"
#include "handeye/test/cameras.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye::detection {
namespace {

CameraIntrinsics D435Like() { return test::VispPandaCamera(); }

// A random pose that keeps the whole board in front of the camera, 0.3-0.8 m away, tilted up to
// 40 degrees.
Pose RandomBoardPose(const BoardSpec& board, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(0.3, 0.8);
  // One draw per statement, so the scene is the same on every compiler (argument order is unspecified).
  Eigen::Vector3d axis;
  for (int k = 0; k < 3; ++k) axis[k] = unit(rng);
  axis.normalize();
  const double tilt_rad = 40.0 * M_PI / 180.0 * std::abs(unit(rng));
  const double spin_rad = M_PI * unit(rng);
  const Eigen::Matrix3d r =
      ExpSO3(Eigen::Vector3d(axis.x(), axis.y(), 0).normalized() * tilt_rad) *
      ExpSO3(Eigen::Vector3d(0, 0, spin_rad));
  // Board centre on the optical axis at the chosen depth, plus a small lateral offset.
  const double cx = 0.03 * unit(rng);
  const double cy = 0.03 * unit(rng);
  const Eigen::Vector3d centre_in_cam(cx, cy, depth(rng));
  return MakePose(r, centre_in_cam - r * board.Centre());
}

std::vector<Eigen::Vector2d> ProjectBoard(const Pose& cam_from_target, const BoardSpec& board,
                                          const CameraIntrinsics& camera) {
  std::vector<Eigen::Vector2d> px;
  for (const Eigen::Vector3d& p : board.CornersInTarget())
    px.push_back(camera.Project(cam_from_target * p));
  return px;
}

TEST(EstimateTargetPose, ExactProjectionsRecoverThePose) {
  std::mt19937_64 rng(test::TestSeed());
  const BoardSpec board{9, 6, 0.0262};
  const CameraIntrinsics camera = D435Like();
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Pose truth = RandomBoardPose(board, rng);
    const TargetPoseEstimate est = EstimateTargetPose(ProjectBoard(truth, board, camera), board, camera);
    ASSERT_TRUE(est.ok) << est.reason;
    EXPECT_TRUE(est.reason.empty());
    ASSERT_TRUE(test::IsNearPose(est.cam_from_target, truth, 1e-9, 1e-9));
    EXPECT_LT(est.reprojection_rms_px, 1e-7);
    ASSERT_EQ(est.corner_errors_px.size(), 54u);
  }
}

TEST(EstimateTargetPose, ExactProjectionsWithDistortionRecoverThePose) {
  std::mt19937_64 rng(test::TestSeed());
  const BoardSpec board{28, 17, 0.020};
  CameraIntrinsics camera;
  // rwhe-kuka1 values from its PROVENANCE.md (OpenCV calibrateCamera on the 27 images).
  camera.width_px = 1928;
  camera.height_px = 1208;
  camera.fx_px = 2057.7;
  camera.fy_px = 2058.0;
  camera.cx_px = 959.6;
  camera.cy_px = 610.3;
  camera.distortion = {-0.1185, 0.1766, 0.00024, 0.00005, -0.0878};
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Pose truth = RandomBoardPose(board, rng);
    truth.translation().z() += 0.5;  // the 0.56 m wide board needs more distance
    const TargetPoseEstimate est = EstimateTargetPose(ProjectBoard(truth, board, camera), board, camera);
    ASSERT_TRUE(est.ok) << est.reason;
    ASSERT_TRUE(test::IsNearPose(est.cam_from_target, truth, 1e-9, 1e-9));
  }
}

TEST(EstimateTargetPose, NoisyCornersGiveRmsOfTheNoise) {
  std::mt19937_64 rng(test::TestSeed());
  const BoardSpec board{9, 6, 0.0262};
  const CameraIntrinsics camera = D435Like();
  const double sigma_px = 0.2;
  std::normal_distribution<double> noise(0.0, sigma_px);
  double sum_sq = 0;
  int n = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Pose truth = RandomBoardPose(board, rng);
    std::vector<Eigen::Vector2d> px = ProjectBoard(truth, board, camera);
    for (Eigen::Vector2d& p : px) {
      p.x() += noise(rng);
      p.y() += noise(rng);
    }
    const TargetPoseEstimate est = EstimateTargetPose(px, board, camera);
    ASSERT_TRUE(est.ok) << est.reason;
    sum_sq += est.reprojection_rms_px * est.reprojection_rms_px;
    ++n;
  }
  // E[rms^2] = 2 sigma^2 (2N - 6) / (2N) for the least-squares residual (6 pose parameters).
  const double expected = sigma_px * std::sqrt(2.0 * (108.0 - 6.0) / 108.0);
  EXPECT_NEAR(std::sqrt(sum_sq / n), expected, 0.1 * expected);
}

TEST(EstimateTargetPose, RejectsWrongCornerCount) {
  const BoardSpec board{9, 6, 0.0262};
  const CameraIntrinsics camera = D435Like();
  std::vector<Eigen::Vector2d> px =
      ProjectBoard(MakePose(Eigen::Matrix3d::Identity(), {0, 0, 0.5}), board, camera);
  px.pop_back();
  const TargetPoseEstimate est = EstimateTargetPose(px, board, camera);
  EXPECT_FALSE(est.ok);
  EXPECT_NE(est.reason.find("53 corners"), std::string::npos) << est.reason;
}

TEST(EstimateTargetPose, RejectsNonFiniteCorner) {
  const BoardSpec board{9, 6, 0.0262};
  const CameraIntrinsics camera = D435Like();
  std::vector<Eigen::Vector2d> px =
      ProjectBoard(MakePose(Eigen::Matrix3d::Identity(), {0, 0, 0.5}), board, camera);
  px[7].x() = std::numeric_limits<double>::quiet_NaN();
  const TargetPoseEstimate est = EstimateTargetPose(px, board, camera);
  EXPECT_FALSE(est.ok);
  EXPECT_NE(est.reason.find("corner 7"), std::string::npos) << est.reason;
  px[7].x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(EstimateTargetPose(px, board, camera).ok);
}

TEST(EstimateTargetPose, RejectsInvalidCameraAndBoard) {
  const BoardSpec board{9, 6, 0.0262};
  CameraIntrinsics camera = D435Like();
  const std::vector<Eigen::Vector2d> px =
      ProjectBoard(MakePose(Eigen::Matrix3d::Identity(), {0, 0, 0.5}), board, camera);
  camera.fx_px = 0;
  TargetPoseEstimate est = EstimateTargetPose(px, board, camera);
  EXPECT_FALSE(est.ok);
  EXPECT_NE(est.reason.find("intrinsics"), std::string::npos) << est.reason;
  est = EstimateTargetPose(px, BoardSpec{9, 6, -1.0}, D435Like());
  EXPECT_FALSE(est.ok);
  EXPECT_NE(est.reason.find("invalid board"), std::string::npos) << est.reason;
}

}  // namespace
}  // namespace handeye::detection
