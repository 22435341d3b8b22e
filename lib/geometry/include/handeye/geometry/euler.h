// Euler angle conventions, named explicitly. A convention is the product order of elementary
// rotations about the fixed axes of the *resulting* frame: "zyx" means R = Rz(az) * Ry(ay) * Rx(ax)
// (the jin3d / ROS "rpy" convention: roll about x, pitch about y, yaw about z, applied x first in
// fixed axes). Angles are always passed by axis (ax, ay, az), never by position in the product.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace handeye {

struct EulerConvention {
  // Axis indices (0 = x, 1 = y, 2 = z) of the product R = R_{order[0]} * R_{order[1]} * R_{order[2]}.
  int order[3] = {2, 1, 0};
  std::string Name() const;  // e.g. "zyx"
};

// Parses "zyx", "xyz", ... (the six Tait-Bryan orders). Empty optional on anything else.
std::optional<EulerConvention> ParseEulerConvention(const std::string& name);

// Rotation from angles given by axis: angles_rad = (ax, ay, az).
Eigen::Matrix3d EulerToRotation(const EulerConvention& convention, const Eigen::Vector3d& angles_rad);
// Inverse of EulerToRotation (one of the two solutions; the middle angle in [-pi/2, pi/2]).
Eigen::Vector3d RotationToEuler(const EulerConvention& convention, const Eigen::Matrix3d& rotation);

}  // namespace handeye
