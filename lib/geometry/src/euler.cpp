#include "handeye/geometry/euler.h"

#include <Eigen/Geometry>
#include <cmath>

namespace handeye {
namespace {

Eigen::Matrix3d Elementary(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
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
  // Eigen's eulerAngles(a0, a1, a2) returns angles with R = R_a0 * R_a1 * R_a2 and the first angle
  // in [0, pi]; we prefer the middle angle in [-pi/2, pi/2], which Tait-Bryan users expect.
  const int i = c.order[0], j = c.order[1], k = c.order[2];
  // Sign of the permutation (i, j, k): +1 for cyclic orders.
  const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  // For R = R_i(a) R_j(b) R_k(c): R(i,k) = sign * sin(b).
  const double sb = std::clamp(sign * r(i, k), -1.0, 1.0);
  const double b = std::asin(sb);
  double a, cc;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(-sign * r(j, k), r(k, k));
    cc = std::atan2(-sign * r(i, j), r(i, i));
  } else {  // gimbal lock: put everything into the first angle
    cc = 0.0;
    a = std::atan2(sign * r(k, j), r(j, j));
  }
  Eigen::Vector3d angles;
  angles[i] = a;
  angles[j] = b;
  angles[k] = cc;
  return angles;
}

}  // namespace handeye
