// Euler angle conventions, named explicitly.
//
// EulerConvention (angles by axis): the product order of elementary rotations, with the angles
// given by axis. "zyx" means R = Rz(az) * Ry(ay) * Rx(ax) (the jin3d / ROS "rpy" convention: roll
// about x, pitch about y, yaw about z, applied x first in fixed axes). Angles are passed by axis
// (ax, ay, az), never by position in the product. Only the six Tait-Bryan orders.
//
// EulerSequence (angles by position): any of the 12 axis sequences (6 Tait-Bryan: xyz, xzy, yxz,
// yzx, zxy, zyx; 6 proper Euler: xyx, xzx, yxy, yzy, zxz, zyz), intrinsic or extrinsic, with the
// angles (a1, a2, a3) in sequence order, the way controllers export them:
//   intrinsic (moving axes, z-y'-x''):  R = R_s1(a1) * R_s2(a2) * R_s3(a3)
//   extrinsic (fixed axes):             R = R_s3(a3) * R_s2(a2) * R_s1(a1)
// This is scipy's Rotation.from_euler convention (upper case = intrinsic, lower = extrinsic):
// extrinsic "xyz" with (a, b, c) is Rz(c) Ry(b) Rx(a), the same matrix as intrinsic "ZYX" with
// (c, b, a). KUKA's A B C is intrinsic ZYX (R = Rz(A) Ry(B) Rx(C)); FANUC's W P R is extrinsic xyz
// (R = Rz(R) Ry(P) Rx(W)).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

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

struct EulerSequence {
  // Axis indices (0 = x, 1 = y, 2 = z) of the rotations in sequence order; consecutive axes differ.
  int axes[3] = {2, 1, 0};
  bool intrinsic = true;
  // scipy's spelling: "ZYX" (intrinsic), "xyz" (extrinsic).
  std::string Name() const;
  // "intrinsic ZYX (R = Rz(a1) Ry(a2) Rx(a3))": the name and the matrix it stands for.
  std::string Describe() const;
  bool ProperEuler() const { return axes[0] == axes[2]; }
  bool operator==(const EulerSequence& o) const {
    return intrinsic == o.intrinsic && axes[0] == o.axes[0] && axes[1] == o.axes[1] && axes[2] == o.axes[2];
  }
  bool operator!=(const EulerSequence& o) const { return !(*this == o); }
};

// Three letters of x, y, z (any case) with no two consecutive equal: the 12 valid sequences.
// Empty optional on anything else.
std::optional<EulerSequence> ParseEulerSequence(const std::string& axes, bool intrinsic);
// Every sequence: the 12 axis sequences, intrinsic then extrinsic (24 in all).
std::vector<EulerSequence> AllEulerSequences();

// R from the angles in sequence order (a1, a2, a3), radians (see the header comment).
Eigen::Matrix3d EulerSequenceToRotation(const EulerSequence& sequence, const Eigen::Vector3d& angles_rad);
// Inverse of EulerSequenceToRotation: a1 and a3 in (-pi, pi]; a2 in [-pi/2, pi/2] for Tait-Bryan
// and in [0, pi] for proper Euler sequences. At gimbal lock (a2 = +-pi/2, or 0 / pi) a3 is 0.
Eigen::Vector3d RotationToEulerSequence(const EulerSequence& sequence, const Eigen::Matrix3d& rotation);

// The same rotation convention as an angles-by-axis EulerConvention: intrinsic sequence
// order[0] order[1] order[2], with the angles (a_{order[0]}, a_{order[1]}, a_{order[2]}).
// `angle_of_position` receives, per sequence position, the axis whose angle it takes.
EulerSequence SequenceOf(const EulerConvention& convention, int angle_of_position[3]);

}  // namespace handeye
