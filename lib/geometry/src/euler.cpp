#include "handeye/geometry/euler.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d Elementary(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// Wraps to (-pi, pi].
double Wrap(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// Below this, cos b (Tait-Bryan) or sin b (proper Euler) is taken as exactly zero: gimbal lock,
// where only a + c (or a - c) is defined and everything goes into the first angle. The matrix is
// then reproduced to about this value.
constexpr double kLock = 1e-15;

// Intrinsic R = R_i(a) R_j(b) R_k(c), i != j != k (Tait-Bryan), middle angle in [-pi/2, pi/2].
// With s the sign of the permutation (i, j, k) (+1 for cyclic orders):
//   R(i, k) = s sin b, R(j, k) = -s sin a cos b, R(k, k) = cos a cos b.
// a comes from the k column; b and c from M = R_i(a)^T R = R_j(b) R_k(c), whose entries are all
// of order one: M(i, k) = s sin b, M(k, k) = cos b, M(j, i) = s sin c, M(j, j) = cos c. So the
// angles reproduce R to rounding even next to gimbal lock, where a alone is ill-determined (an
// asin of R(i, k) would lose half the digits of b there).
Eigen::Vector3d TaitBryan(int i, int j, int k, const Eigen::Matrix3d& r) {
  const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double cos_b = std::hypot(r(j, k), r(k, k));
  if (cos_b < kLock) {  // gimbal lock: everything into the first angle, c = 0
    const double b = std::atan2(sign * r(i, k), cos_b);
    return {std::atan2(sign * r(k, j), r(j, j)), b, 0.0};
  }
  const double a = std::atan2(-sign * r(j, k), r(k, k));
  const Eigen::Matrix3d m = Elementary(i, a).transpose() * r;
  return {a, std::atan2(sign * m(i, k), m(k, k)), std::atan2(sign * m(j, i), m(j, j))};
}

// Intrinsic R = R_i(a) R_j(b) R_i(c), j != i (proper Euler), middle angle in [0, pi]. With k the
// third axis and s the sign of the permutation (i, j, k):
//   R(i, i) = cos b, R(j, i) = sin a sin b, R(k, i) = -s cos a sin b,
// and M = R_i(a)^T R = R_j(b) R_i(c) has M(i, i) = cos b, M(k, i) = -s sin b, M(j, j) = cos c,
// M(j, k) = -s sin c (the same construction as TaitBryan).
Eigen::Vector3d ProperEuler(int i, int j, const Eigen::Matrix3d& r) {
  const int k = 3 - i - j;
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sin_b = std::hypot(r(j, i), r(k, i));
  if (sin_b < kLock) {
    // b = 0: R = R_i(a + c); b = pi: R = R_i(a) R_j(pi) R_i(c). With c = 0 the j column is
    // R_i(a) e_j in both cases: R(j, j) = cos a, R(k, j) = s sin a.
    return {std::atan2(s * r(k, j), r(j, j)), std::atan2(sin_b, r(i, i)), 0.0};
  }
  const double a = std::atan2(r(j, i), -s * r(k, i));
  const Eigen::Matrix3d m = Elementary(i, a).transpose() * r;
  return {a, std::atan2(-s * m(k, i), m(i, i)), std::atan2(-s * m(j, k), m(j, j))};
}

}  // namespace

std::string EulerConvention::Name() const {
  std::string name;
  for (int a : order) name += static_cast<char>('x' + a);
  return name;
}

std::optional<EulerConvention> ParseEulerConvention(const std::string& name) {
  if (name.size() != 3) return std::nullopt;
  EulerConvention c;
  bool seen[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const char ch = static_cast<char>(std::tolower(static_cast<unsigned char>(name[i])));
    if (ch < 'x' || ch > 'z') return std::nullopt;
    const int axis = ch - 'x';
    if (seen[axis]) return std::nullopt;
    seen[axis] = true;
    c.order[i] = axis;
  }
  return c;
}

Eigen::Matrix3d EulerToRotation(const EulerConvention& c, const Eigen::Vector3d& angles_rad) {
  return Elementary(c.order[0], angles_rad[c.order[0]]) *
         Elementary(c.order[1], angles_rad[c.order[1]]) *
         Elementary(c.order[2], angles_rad[c.order[2]]);
}

Eigen::Vector3d RotationToEuler(const EulerConvention& c, const Eigen::Matrix3d& r) {
  const Eigen::Vector3d abc = TaitBryan(c.order[0], c.order[1], c.order[2], r);
  Eigen::Vector3d angles;
  angles[c.order[0]] = abc[0];
  angles[c.order[1]] = abc[1];
  angles[c.order[2]] = abc[2];
  return angles;
}

std::string EulerSequence::Name() const {
  std::string name;
  for (int a : axes) name += static_cast<char>((intrinsic ? 'X' : 'x') + a);
  return name;
}

std::string EulerSequence::Describe() const {
  const char* names[3] = {"Rx", "Ry", "Rz"};
  std::string product;
  for (int p = 0; p < 3; ++p) {
    const int pos = intrinsic ? p : 2 - p;  // extrinsic: the last angle's rotation comes first
    if (!product.empty()) product += " ";
    product += std::string(names[axes[pos]]) + "(a" + std::to_string(pos + 1) + ")";
  }
  return std::string(intrinsic ? "intrinsic " : "extrinsic ") + Name() + " (R = " + product + ")";
}

std::optional<EulerSequence> ParseEulerSequence(const std::string& axes, bool intrinsic) {
  if (axes.size() != 3) return std::nullopt;
  EulerSequence s;
  s.intrinsic = intrinsic;
  for (int i = 0; i < 3; ++i) {
    const char ch = static_cast<char>(std::tolower(static_cast<unsigned char>(axes[static_cast<std::size_t>(i)])));
    if (ch < 'x' || ch > 'z') return std::nullopt;
    s.axes[i] = ch - 'x';
  }
  if (s.axes[0] == s.axes[1] || s.axes[1] == s.axes[2]) return std::nullopt;
  return s;
}

std::vector<EulerSequence> AllEulerSequences() {
  std::vector<EulerSequence> all;
  for (bool intrinsic : {true, false}) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c) {
          if (a == b || b == c) continue;
          EulerSequence s;
          s.axes[0] = a;
          s.axes[1] = b;
          s.axes[2] = c;
          s.intrinsic = intrinsic;
          all.push_back(s);
        }
  }
  return all;
}

Eigen::Matrix3d EulerSequenceToRotation(const EulerSequence& s, const Eigen::Vector3d& angles_rad) {
  const Eigen::Matrix3d r1 = Elementary(s.axes[0], angles_rad[0]);
  const Eigen::Matrix3d r2 = Elementary(s.axes[1], angles_rad[1]);
  const Eigen::Matrix3d r3 = Elementary(s.axes[2], angles_rad[2]);
  return s.intrinsic ? Eigen::Matrix3d(r1 * r2 * r3) : Eigen::Matrix3d(r3 * r2 * r1);
}

Eigen::Vector3d RotationToEulerSequence(const EulerSequence& s, const Eigen::Matrix3d& r) {
  // Extrinsic s with (a1, a2, a3) = intrinsic reversed(s) with (a3, a2, a1).
  const int i = s.intrinsic ? s.axes[0] : s.axes[2];
  const int j = s.axes[1];
  const int k = s.intrinsic ? s.axes[2] : s.axes[0];
  Eigen::Vector3d abc = s.ProperEuler() ? ProperEuler(i, j, r) : TaitBryan(i, j, k, r);
  abc[0] = Wrap(abc[0]);
  abc[2] = Wrap(abc[2]);
  if (s.intrinsic) return abc;
  return {abc[2], abc[1], abc[0]};
}

EulerSequence SequenceOf(const EulerConvention& c, int angle_of_position[3]) {
  EulerSequence s;
  s.intrinsic = true;
  for (int p = 0; p < 3; ++p) {
    s.axes[p] = c.order[p];
    angle_of_position[p] = c.order[p];
  }
  return s;
}

}  // namespace handeye
