// The 12 Euler sequences, intrinsic and extrinsic, against formulas written out independently of
// the implementation (explicit elementary matrices, the aerospace Z-Y-X matrix, the Z-Y-Z
// matrix, and the vendor quaternion formulas of the KUKA and Kawasaki pose formats), plus
// round trips including gimbal lock.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "handeye/geometry/euler.h"
#include "handeye/geometry/pose.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Elementary rotations written out (right-handed, active): independent of Eigen::AngleAxis.
Eigen::Matrix3d Rx(double a) {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return r;
}
Eigen::Matrix3d Ry(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return r;
}
Eigen::Matrix3d Rz(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}
Eigen::Matrix3d R(int axis, double a) { return axis == 0 ? Rx(a) : axis == 1 ? Ry(a) : Rz(a); }

double MaxDiff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(EulerSequence, TwelveSequencesTimesTwo) {
  const auto all = AllEulerSequences();
  ASSERT_EQ(all.size(), 24u);
  int proper = 0, intrinsic = 0;
  for (const auto& s : all) {
    proper += s.ProperEuler();
    intrinsic += s.intrinsic;
    const auto back = ParseEulerSequence(s.Name(), s.intrinsic);
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, s);
  }
  EXPECT_EQ(proper, 12);
  EXPECT_EQ(intrinsic, 12);
  EXPECT_FALSE(ParseEulerSequence("xxy", true));
  EXPECT_FALSE(ParseEulerSequence("xyy", false));
  EXPECT_FALSE(ParseEulerSequence("xy", true));
  EXPECT_FALSE(ParseEulerSequence("abc", true));
  EXPECT_TRUE(ParseEulerSequence("xyx", true));
  EXPECT_EQ(ParseEulerSequence("zyx", true)->Name(), "ZYX");
  EXPECT_EQ(ParseEulerSequence("ZYX", false)->Name(), "zyx");
}

TEST(EulerSequence, IntrinsicIsTheProductInSequenceOrderExtrinsicTheReverse) {
  const Eigen::Vector3d a(0.3, -0.7, 1.1);
  for (const auto& s : AllEulerSequences()) {
    const Eigen::Matrix3d expected = s.intrinsic ? Eigen::Matrix3d(R(s.axes[0], a[0]) * R(s.axes[1], a[1]) * R(s.axes[2], a[2]))
                                                 : Eigen::Matrix3d(R(s.axes[2], a[2]) * R(s.axes[1], a[1]) * R(s.axes[0], a[0]));
    EXPECT_LT(MaxDiff(EulerSequenceToRotation(s, a), expected), 1e-15) << s.Describe();
  }
}

TEST(EulerSequence, ScipyEquivalenceExtrinsicXyzIsIntrinsicZyxWithReversedAngles) {
  const Eigen::Vector3d a(0.3, -0.7, 1.1);
  for (const auto& s : AllEulerSequences()) {
    EulerSequence rev;
    rev.axes[0] = s.axes[2];
    rev.axes[1] = s.axes[1];
    rev.axes[2] = s.axes[0];
    rev.intrinsic = !s.intrinsic;
    EXPECT_LT(MaxDiff(EulerSequenceToRotation(s, a), EulerSequenceToRotation(rev, Eigen::Vector3d(a[2], a[1], a[0]))), 1e-15)
        << s.Name() << " vs " << rev.Name();
  }
}

// The aerospace yaw-pitch-roll matrix R = Rz(psi) Ry(theta) Rx(phi), entry by entry.
TEST(EulerSequence, ZyxAgainstTheWrittenOutMatrix) {
  const double psi = 0.4, theta = -0.25, phi = 1.3;
  const double cps = std::cos(psi), sps = std::sin(psi), cth = std::cos(theta), sth = std::sin(theta),
               cph = std::cos(phi), sph = std::sin(phi);
  Eigen::Matrix3d expected;
  expected << cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps,
      cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps,
      -sth, sph * cth, cph * cth;
  EXPECT_LT(MaxDiff(EulerSequenceToRotation(*ParseEulerSequence("ZYX", true), {psi, theta, phi}), expected), 1e-15);
  EXPECT_LT(MaxDiff(EulerSequenceToRotation(*ParseEulerSequence("xyz", false), {phi, theta, psi}), expected), 1e-15);
  // The angles-by-axis convention "zyx" of jin3d is the same matrix.
  EXPECT_LT(MaxDiff(EulerToRotation(*ParseEulerConvention("zyx"), {phi, theta, psi}), expected), 1e-15);
}

// R = Rz(a) Ry(b) Rz(c), entry by entry.
TEST(EulerSequence, ZyzAgainstTheWrittenOutMatrix) {
  const double a = 0.4, b = 0.9, c = -2.1;
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c), sc = std::sin(c);
  Eigen::Matrix3d expected;
  expected << ca * cb * cc - sa * sc, -ca * cb * sc - sa * cc, ca * sb,
      sa * cb * cc + ca * sc, -sa * cb * sc + ca * cc, sa * sb,
      -sb * cc, sb * sc, cb;
  EXPECT_LT(MaxDiff(EulerSequenceToRotation(*ParseEulerSequence("ZYZ", true), {a, b, c}), expected), 1e-15);
}

// KUKA A B C (Basler/Roboception "KUKA XYZ-ABC format": R = rz(A) ry(B) rx(C)) through the
// vendor's own quaternion formula.
TEST(EulerSequence, KukaAbcAgainstTheVendorQuaternionFormula) {
  const double A = 31.5 * kPi / 180, B = -12.25 * kPi / 180, C = 170.0 * kPi / 180;
  const double x = std::cos(A / 2) * std::cos(B / 2) * std::sin(C / 2) - std::sin(A / 2) * std::sin(B / 2) * std::cos(C / 2);
  const double y = std::cos(A / 2) * std::sin(B / 2) * std::cos(C / 2) + std::sin(A / 2) * std::cos(B / 2) * std::sin(C / 2);
  const double z = std::sin(A / 2) * std::cos(B / 2) * std::cos(C / 2) - std::cos(A / 2) * std::sin(B / 2) * std::sin(C / 2);
  const double w = std::cos(A / 2) * std::cos(B / 2) * std::cos(C / 2) + std::sin(A / 2) * std::sin(B / 2) * std::sin(C / 2);
  const Eigen::Matrix3d expected = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
  EXPECT_LT(MaxDiff(EulerSequenceToRotation(*ParseEulerSequence("ZYX", true), {A, B, C}), expected), 1e-15);
}

// Kawasaki O A T (Basler/Roboception "Kawasaki XYZ-OAT format": R = rz(O) ry(A) rz(T)) through
// the vendor's quaternion formula.
TEST(EulerSequence, KawasakiOatAgainstTheVendorQuaternionFormula) {
  const double O = 20.0 * kPi / 180, A = 135.0 * kPi / 180, T = -60.0 * kPi / 180;
  const double x = std::cos(O / 2) * std::sin(A / 2) * std::sin(T / 2) - std::sin(O / 2) * std::sin(A / 2) * std::cos(T / 2);
  const double y = std::cos(O / 2) * std::sin(A / 2) * std::cos(T / 2) + std::sin(O / 2) * std::sin(A / 2) * std::sin(T / 2);
  const double z = std::sin(O / 2) * std::cos(A / 2) * std::cos(T / 2) + std::cos(O / 2) * std::cos(A / 2) * std::sin(T / 2);
  const double w = std::cos(O / 2) * std::cos(A / 2) * std::cos(T / 2) - std::sin(O / 2) * std::cos(A / 2) * std::sin(T / 2);
  const Eigen::Matrix3d expected = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
  EXPECT_LT(MaxDiff(EulerSequenceToRotation(*ParseEulerSequence("ZYZ", true), {O, A, T}), expected), 1e-15);
}

TEST(EulerSequence, RoundTripEverySequenceRandomAndGimbalLock) {
  std::mt19937_64 rng(test::TestSeed());
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (const auto& s : AllEulerSequences()) {
    std::vector<Eigen::Vector3d> cases;
    for (int k = 0; k < 200; ++k) {
      const double a1 = u(rng), a2 = u(rng), a3 = u(rng);
      cases.emplace_back(a1, a2, a3);
    }
    const double lock = s.ProperEuler() ? 0.0 : kPi / 2;
    cases.emplace_back(0.3, lock, -0.2);
    cases.emplace_back(0.3, -lock, -0.2);
    cases.emplace_back(0.3, s.ProperEuler() ? kPi : kPi / 2 - 1e-9, 1.0);
    cases.emplace_back(0.0, 0.0, 0.0);
    for (const Eigen::Vector3d& a : cases) {
      const Eigen::Matrix3d r = EulerSequenceToRotation(s, a);
      const Eigen::Vector3d back = RotationToEulerSequence(s, r);
      EXPECT_LT(MaxDiff(EulerSequenceToRotation(s, back), r), 1e-9) << s.Name() << " " << a.transpose();
      EXPECT_GT(back[0], -kPi - 1e-12);
      EXPECT_LE(back[0], kPi + 1e-12);
      EXPECT_LE(back[2], kPi + 1e-12);
      if (s.ProperEuler()) {
        EXPECT_GE(back[1], -1e-12);
        EXPECT_LE(back[1], kPi + 1e-12);
      } else {
        EXPECT_LE(std::abs(back[1]), kPi / 2 + 1e-12);
      }
    }
  }
}

// Next to gimbal lock the middle angle's sine is within 1e-6 .. 1e-16 of +-1 (or its cosine of
// +-1 for proper Euler sequences): an asin or acos of one matrix entry loses half the digits
// there, and the angles would reproduce the matrix only to about 1e-8. Every sequence must
// reproduce it to 1e-14 (a few roundings), at lock and at every distance from it.
TEST(EulerSequence, RoundTripToRoundingNextToGimbalLock) {
  std::mt19937_64 rng(test::TestSeed());
  std::uniform_real_distribution<double> u(-kPi, kPi);
  double worst = 0.0;
  for (const auto& s : AllEulerSequences()) {
    for (double offset : {1e-3, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 1e-15, 1e-16, 0.0}) {
      for (int k = 0; k < 20; ++k) {
        const double sign = k % 2 ? 1.0 : -1.0;
        const double middle = s.ProperEuler() ? (k % 4 < 2 ? offset : kPi - offset)
                                              : sign * (kPi / 2 - offset);
        const Eigen::Vector3d a(u(rng), middle, u(rng));
        const Eigen::Matrix3d r = EulerSequenceToRotation(s, a);
        const Eigen::Vector3d back = RotationToEulerSequence(s, r);
        const double diff = MaxDiff(EulerSequenceToRotation(s, back), r);
        worst = std::max(worst, diff);
        EXPECT_LT(diff, 1e-14) << s.Name() << " offset " << offset << " angles " << a.transpose();
      }
    }
  }
  RecordProperty("worst_round_trip", std::to_string(worst));
}

TEST(EulerSequence, AnglesInsideTheCanonicalRangeComeBackUnchanged) {
  std::mt19937_64 rng(test::TestSeed());
  std::uniform_real_distribution<double> u(-3.0, 3.0), tb(-1.5, 1.5), pe(0.05, 3.0);
  for (const auto& s : AllEulerSequences()) {
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d a(u(rng), s.ProperEuler() ? pe(rng) : tb(rng), u(rng));
      const Eigen::Vector3d back = RotationToEulerSequence(s, EulerSequenceToRotation(s, a));
      EXPECT_LT((back - a).cwiseAbs().maxCoeff(), 1e-9) << s.Name() << " " << a.transpose();
    }
  }
}

TEST(EulerSequence, AnglesByAxisConventionAsASequence) {
  const Eigen::Vector3d by_axis(0.2, -0.4, 0.9);  // (ax, ay, az)
  for (const char* name : {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}) {
    const EulerConvention c = *ParseEulerConvention(name);
    int value_of[3];
    const EulerSequence s = SequenceOf(c, value_of);
    const Eigen::Vector3d in_sequence(by_axis[value_of[0]], by_axis[value_of[1]], by_axis[value_of[2]]);
    EXPECT_LT(MaxDiff(EulerSequenceToRotation(s, in_sequence), EulerToRotation(c, by_axis)), 1e-15) << name;
  }
}

TEST(EulerSequence, DescribeSaysTheMatrix) {
  EXPECT_EQ(ParseEulerSequence("zyx", true)->Describe(), "intrinsic ZYX (R = Rz(a1) Ry(a2) Rx(a3))");
  EXPECT_EQ(ParseEulerSequence("xyz", false)->Describe(), "extrinsic xyz (R = Rz(a3) Ry(a2) Rx(a1))");
}

}  // namespace
}  // namespace handeye
