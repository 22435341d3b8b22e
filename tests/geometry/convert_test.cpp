#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "handeye/geometry/opencv_convert.h"
#include "handeye/geometry/visp_convert.h"
#include "handeye/test/matchers.h"

namespace handeye {
namespace {

const Pose kPose = MakePose(ExpSO3(Eigen::Vector3d(-0.4, 0.9, 1.3)), Eigen::Vector3d(0.1, -0.2, 0.3));

TEST(VispConvert, HomogeneousMatrixRoundTripAndSameConvention) {
  const vpHomogeneousMatrix m = ToVisp(kPose);
  EXPECT_TRUE(test::IsNearPose(FromVisp(m), kPose, 1e-15, 1e-15));
  // ViSP's aMb maps points of b into a, like our a_from_b.
  const vpColVector p_in_b = vpColVector({0.5, -1.0, 2.0, 1.0});
  const vpColVector p_in_a = m * p_in_b;
  const Eigen::Vector3d expected = kPose * Eigen::Vector3d(0.5, -1.0, 2.0);
  for (unsigned i = 0; i < 3; ++i) EXPECT_NEAR(p_in_a[i], expected[i], 1e-15);
}

TEST(VispConvert, PoseVectorIsTranslationThenThetaU) {
  const vpPoseVector v = ToVispPoseVector(kPose);
  const vpHomogeneousMatrix from_visp(v);  // ViSP's own interpretation of the vector
  EXPECT_TRUE(test::IsNearPose(FromVisp(from_visp), kPose, 1e-14, 1e-15));
  EXPECT_TRUE(test::IsNearPose(FromVisp(v), kPose, 1e-14, 1e-15));
}

TEST(VispConvert, ThetaUAndQuaternionAgreeWithVisp) {
  const Eigen::Matrix3d r = kPose.linear();
  EXPECT_LT(RotationDistanceRad(FromVisp(vpRotationMatrix(ToVispThetaU(r))), r), 1e-14);
  EXPECT_LT(RotationDistanceRad(FromVisp(vpRotationMatrix(ToVispQuaternion(r))), r), 1e-14);
  EXPECT_LT(RotationDistanceRad(FromVisp(ToVispQuaternion(r)), r), 1e-14);
  EXPECT_LT(RotationDistanceRad(FromVisp(ToVispThetaU(r)), r), 1e-14);
}

TEST(OpenCvConvert, RotationTranslationAndRodriguesAgreeWithOpenCv) {
  cv::Mat r, t;
  ToOpenCv(kPose, &r, &t);
  EXPECT_TRUE(test::IsNearPose(FromOpenCv(r, t), kPose, 1e-15, 1e-15));
  cv::Mat rvec;
  cv::Rodrigues(r, rvec);  // OpenCV's own Rodrigues
  EXPECT_TRUE(test::IsNearPose(FromOpenCv(rvec, t), kPose, 1e-14, 1e-15));
  const cv::Mat ours = ToOpenCvRodrigues(kPose.linear());
  EXPECT_LT(cv::norm(ours - rvec), 1e-14);
  cv::Mat rf, tf;  // float input is accepted
  r.convertTo(rf, CV_32F);
  t.convertTo(tf, CV_32F);
  EXPECT_TRUE(test::IsNearPose(FromOpenCv(rf, tf), kPose, 1e-6, 1e-7));
}

}  // namespace
}  // namespace handeye
