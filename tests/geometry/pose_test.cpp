#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/geometry/euler.h"
#include "handeye/geometry/pose.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d RandomRotationVector(std::mt19937_64& rng, double max_angle_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, max_angle_rad);
  Eigen::Vector3d axis;
  for (int k = 0; k < 3; ++k) axis[k] = n(rng);  // one draw per statement: a fixed order on every compiler
  return axis.normalized() * u(rng);
}

TEST(ExpLogSO3, RoundTripIdentityNearIdentityRandomAndNearPi) {
  std::mt19937_64 rng(test::TestSeed());
  std::vector<Eigen::Vector3d> cases = {Eigen::Vector3d::Zero(), Eigen::Vector3d(1e-8, -2e-8, 3e-9),
                                        Eigen::Vector3d(0, 0, kPi - 1e-9)};
  for (int i = 0; i < 200; ++i) cases.push_back(RandomRotationVector(rng, kPi - 1e-6));
  for (const Eigen::Vector3d& w : cases) {
    const Eigen::Matrix3d r = ExpSO3(w);
    ASSERT_TRUE(IsRotation(r, 1e-12));
    const Eigen::Vector3d w2 = LogSO3(r);
    ASSERT_LE((w2 - w).norm(), 1e-9 * std::max(1.0, w.norm())) << w.transpose();
  }
}

TEST(RotationDistance, IsTheGeodesicAngle) {
  const Eigen::Matrix3d a = ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.1));
  for (double angle : {0.0, 1e-9, 0.5, 2.0, kPi - 1e-7}) {
    const Eigen::Matrix3d b = a * ExpSO3(Eigen::Vector3d(0, angle, 0));
    EXPECT_NEAR(RotationDistanceRad(a, b), angle, 1e-9) << angle;
  }
}

TEST(ProjectToSO3, ReturnsNearestRotationWithPositiveDeterminant) {
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0.4, 0.1, -0.7));
  Eigen::Matrix3d noisy = r;
  noisy(0, 1) += 1e-3;
  noisy(2, 2) -= 2e-3;
  const Eigen::Matrix3d p = ProjectToSO3(noisy);
  EXPECT_TRUE(IsRotation(p, 1e-12));
  EXPECT_LT(RotationDistanceRad(p, r), 3e-3);
  // A reflection projects to a proper rotation, never to det = -1.
  Eigen::Matrix3d reflection = r;
  reflection.col(2) *= -1.0;
  EXPECT_NEAR(ProjectToSO3(reflection).determinant(), 1.0, 1e-12);
}

TEST(IsRotation, RejectsNonOrthonormalAndNaNWithReason) {
  std::string why;
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 0) = 1.01;
  EXPECT_FALSE(IsRotation(m, 1e-6, &why));
  EXPECT_NE(why.find("not orthonormal"), std::string::npos) << why;
  m(0, 0) = std::nan("");
  EXPECT_FALSE(IsRotation(m, 1e-6, &why));
  EXPECT_NE(why.find("non-finite"), std::string::npos) << why;
}

TEST(MeanPose, OfIdenticalPosesIsThatPose) {
  const Pose p = MakePose(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(test::IsNearPose(MeanPose({p, p, p}), p, 1e-12, 1e-12));
}

TEST(Euler, ZyxIsRzRyRxWithAnglesByAxis) {
  const EulerConvention zyx = *ParseEulerConvention("zyx");
  const Eigen::Vector3d angles(0.3, -0.4, 1.2);  // (ax, ay, az) = (roll, pitch, yaw)
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((EulerToRotation(zyx, angles) - expected).norm(), 1e-15);
  EXPECT_EQ(zyx.Name(), "zyx");
}

TEST(Euler, RoundTripForAllSixOrders) {
  std::mt19937_64 rng(test::TestSeed());
  std::uniform_real_distribution<double> u(-kPi, kPi), half(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (const char* name : {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}) {
    SCOPED_TRACE(name);
    const EulerConvention c = *ParseEulerConvention(name);
    for (int i = 0; i < 100; ++i) {
      Eigen::Vector3d angles;
      for (int k = 0; k < 3; ++k) angles[k] = u(rng);  // sequenced draws
      angles[c.order[1]] = half(rng);  // middle angle in (-pi/2, pi/2): the unique branch
      const Eigen::Matrix3d r = EulerToRotation(c, angles);
      const Eigen::Vector3d back = RotationToEuler(c, r);
      ASSERT_LT((back - angles).norm(), 1e-9) << back.transpose() << " vs " << angles.transpose();
    }
  }
}

TEST(Euler, RejectsMalformedNames) {
  EXPECT_FALSE(ParseEulerConvention("zzx"));
  EXPECT_FALSE(ParseEulerConvention("zyxw"));
  EXPECT_FALSE(ParseEulerConvention("abc"));
}

}  // namespace
}  // namespace handeye
