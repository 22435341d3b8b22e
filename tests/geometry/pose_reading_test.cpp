// Every representation of PoseReading: round trips (values -> pose -> values and pose -> values
// -> pose), explicit layouts, and the errors of values that are no pose.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/geometry/pose_reading.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose RandomPose(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-3), t(-1.0, 1.0);
  Eigen::Vector3d axis;
  for (int k = 0; k < 3; ++k) axis[k] = n(rng);
  const double a = angle(rng);
  Eigen::Vector3d tr;
  for (int k = 0; k < 3; ++k) tr[k] = t(rng);
  return MakePose(ExpSO3(axis.normalized() * a), tr);
}

// Every reading the check can try, plus the layouts a manifest can declare.
std::vector<PoseReading> AllReadings() {
  std::vector<PoseReading> out;
  for (double scale : {1.0, 1e-3}) {
    for (bool inverted : {false, true}) {
      PoseReading base;
      base.translation_scale_to_m = scale;
      base.inverted = inverted;
      for (int rows : {3, 4})
        for (MatrixOrder o : {MatrixOrder::kRowMajor, MatrixOrder::kColumnMajor}) {
          PoseReading r = base;
          r.format = RotationFormat::kMatrix;
          r.matrix_rows = rows;
          r.matrix_order = o;
          out.push_back(r);
        }
      for (ValueOrder vo : {ValueOrder::kTranslationFirst, ValueOrder::kRotationFirst}) {
        for (QuaternionOrder q : {QuaternionOrder::kXyzw, QuaternionOrder::kWxyz}) {
          PoseReading r = base;
          r.format = RotationFormat::kQuaternion;
          r.quaternion_order = q;
          r.value_order = vo;
          out.push_back(r);
        }
        for (bool deg : {false, true}) {
          PoseReading r = base;
          r.format = RotationFormat::kRotationVector;
          r.angles_deg = deg;
          r.value_order = vo;
          out.push_back(r);
          for (const EulerSequence& s : AllEulerSequences()) {
            PoseReading e = r;
            e.format = RotationFormat::kEuler;
            e.euler = s;
            out.push_back(e);
          }
        }
      }
    }
  }
  return out;
}

TEST(PoseReading, RoundTripEveryRepresentation) {
  std::mt19937_64 rng(test::TestSeed());
  const auto readings = AllReadings();
  ASSERT_EQ(readings.size(), 2u * 2u * (4u + 2u * (2u + 2u * 25u)));
  for (const PoseReading& reading : readings) {
    for (int k = 0; k < 20; ++k) {
      const Pose pose = RandomPose(rng);
      const std::vector<double> values = PoseToValues(reading, pose);
      ASSERT_EQ(values.size(), reading.ValueCount());
      Pose back;
      PoseValueError error;
      ASSERT_TRUE(PoseFromValues(reading, values, &back, &error)) << reading.Describe() << ": " << error.reason;
      EXPECT_TRUE(test::IsNearPose(back, pose, 1e-12, 1e-12)) << reading.Describe();
      // values -> pose -> values: the same numbers (Euler and rotation vectors are canonical).
      const std::vector<double> again = PoseToValues(reading, back);
      for (std::size_t i = 0; i < values.size(); ++i)
        EXPECT_NEAR(again[i], values[i], 1e-9 * std::max(1.0, std::abs(values[i]))) << reading.Describe() << " value " << i;
    }
  }
}

TEST(PoseReading, ExplicitLayouts) {
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0.1, -0.2, 0.3));
  const Eigen::Vector3d t(0.4, -0.5, 0.6);
  const Pose pose = MakePose(r, t);
  PoseReading m;
  m.format = RotationFormat::kMatrix;
  m.matrix_order = MatrixOrder::kColumnMajor;  // Franka O_T_EE: element (i, j) at j * 4 + i
  const auto v = PoseToValues(m, pose);
  EXPECT_EQ(v[1], r(1, 0));
  EXPECT_EQ(v[4], r(0, 1));
  EXPECT_EQ(v[12], t[0]);
  EXPECT_EQ(v[14], t[2]);
  EXPECT_EQ(v[3], 0.0);
  EXPECT_EQ(v[15], 1.0);
  m.matrix_order = MatrixOrder::kRowMajor;
  const auto w = PoseToValues(m, pose);
  EXPECT_EQ(w[1], r(0, 1));
  EXPECT_EQ(w[3], t[0]);
  m.matrix_rows = 3;
  m.matrix_order = MatrixOrder::kColumnMajor;
  const auto c34 = PoseToValues(m, pose);
  ASSERT_EQ(c34.size(), 12u);
  EXPECT_EQ(c34[1], r(1, 0));
  EXPECT_EQ(c34[3], r(0, 1));
  EXPECT_EQ(c34[9], t[0]);

  PoseReading q;
  q.format = RotationFormat::kQuaternion;
  q.quaternion_order = QuaternionOrder::kWxyz;
  q.translation_scale_to_m = 1e-3;
  const auto qv = PoseToValues(q, pose);
  const Eigen::Quaterniond qq(r);
  EXPECT_NEAR(qv[0], 400.0, 1e-12);
  EXPECT_NEAR(qv[3], std::abs(qq.w()), 1e-15);
  EXPECT_NEAR(std::abs(qv[4]), std::abs(qq.x()), 1e-15);
  q.value_order = ValueOrder::kRotationFirst;
  const auto qr = PoseToValues(q, pose);
  EXPECT_NEAR(qr[0], std::abs(qq.w()), 1e-15);
  EXPECT_NEAR(qr[4], 400.0, 1e-12);

  PoseReading e;
  e.format = RotationFormat::kEuler;
  e.euler = *ParseEulerSequence("ZYX", true);
  e.angles_deg = true;
  const Pose kuka = [] {
    Pose p;
    PoseValueError err;
    PoseReading k;
    k.format = RotationFormat::kEuler;
    k.euler = *ParseEulerSequence("ZYX", true);
    k.angles_deg = true;
    k.translation_scale_to_m = 1e-3;
    EXPECT_TRUE(PoseFromValues(k, {100, 200, 300, 90, 0, 0}, &p, &err));
    return p;
  }();
  EXPECT_NEAR(kuka.translation()[1], 0.2, 1e-15);
  EXPECT_NEAR(RotationDistanceRad(kuka.linear(), Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()), 0.0, 1e-15);
}

TEST(PoseReading, InvertedGivesTheInverse) {
  const Pose pose = MakePose(ExpSO3(Eigen::Vector3d(0.3, 0.2, -0.1)), Eigen::Vector3d(0.1, 0.2, 0.3));
  PoseReading r;
  const auto values = PoseToValues(r, pose);
  r.inverted = true;
  Pose back;
  PoseValueError err;
  ASSERT_TRUE(PoseFromValues(r, values, &back, &err));
  EXPECT_TRUE(test::IsNearPose(back, pose.inverse(), 1e-15, 1e-15));
}

TEST(PoseReading, ValuesThatAreNoPose) {
  Pose p;
  PoseValueError err;
  PoseReading q;
  q.format = RotationFormat::kQuaternion;
  EXPECT_FALSE(PoseFromValues(q, {0, 0, 0, 0.5, 0.5, 0.5}, &p, &err));
  EXPECT_NE(err.reason.find("expected 7 values"), std::string::npos) << err.reason;
  EXPECT_FALSE(PoseFromValues(q, {0, 0, 0, 0.6, 0.6, 0.6, 0.6}, &p, &err));
  EXPECT_NE(err.reason.find("quaternion norm 1.2"), std::string::npos) << err.reason;
  EXPECT_EQ(err.first_value, 3u);
  EXPECT_EQ(err.last_value, 6u);
  // Within 1e-3 of unit norm (printed with 4 decimals): accepted and normalised.
  ASSERT_TRUE(PoseFromValues(q, {0, 0, 0, 0.0, 0.0, 0.7071, 0.7071}, &p, &err)) << err.reason;
  EXPECT_NEAR(RotationDistanceRad(p.linear(), Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()), 0.0, 1e-4);
  EXPECT_FALSE(PoseFromValues(q, {0, 0, std::nan(""), 0, 0, 0, 1}, &p, &err));
  EXPECT_EQ(err.first_value, 2u);
  EXPECT_NE(err.reason.find("NaN"), std::string::npos);

  PoseReading m;
  m.format = RotationFormat::kMatrix;
  std::vector<double> v = {1, 0, 0, 0.1, 0, 1, 0, 0.2, 0, 0, 1, 0.3, 0, 0, 0, 1};
  ASSERT_TRUE(PoseFromValues(m, v, &p, &err));
  // The same numbers read column-major: the translation lands in the last row.
  m.matrix_order = MatrixOrder::kColumnMajor;
  EXPECT_FALSE(PoseFromValues(m, v, &p, &err));
  EXPECT_NE(err.reason.find("last matrix row"), std::string::npos) << err.reason;
  m.matrix_order = MatrixOrder::kRowMajor;
  v[0] = 1.1;
  EXPECT_FALSE(PoseFromValues(m, v, &p, &err));
  EXPECT_NE(err.reason.find("not a rotation"), std::string::npos) << err.reason;
  v[0] = -1;  // a reflection: orthonormal, det = -1
  EXPECT_FALSE(PoseFromValues(m, v, &p, &err));
  EXPECT_NE(err.reason.find("not a rotation"), std::string::npos) << err.reason;
}

TEST(PoseReading, DescribeAndEquality) {
  PoseReading e;
  e.format = RotationFormat::kEuler;
  e.euler = *ParseEulerSequence("ZYX", true);
  e.angles_deg = true;
  e.translation_scale_to_m = 1e-3;
  EXPECT_EQ(e.Describe(), "euler intrinsic ZYX, deg, mm");
  PoseReading f = e;
  EXPECT_EQ(e, f);
  f.euler.intrinsic = false;
  EXPECT_NE(e, f);
  PoseReading m;
  m.format = RotationFormat::kMatrix;
  m.matrix_order = MatrixOrder::kColumnMajor;
  m.inverted = true;
  EXPECT_EQ(m.Describe(), "matrix 4x4 column-major, m, inverted");
}

}  // namespace
}  // namespace handeye
