// SE(3)/SO(3) helpers on Eigen. Frame convention (docs/FRAMES.md): a transform is named
// target_from_source, x_in_b = b_from_a * x_in_a. Metres and radians throughout.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace handeye {

using Pose = Eigen::Isometry3d;

// Builds a pose from a rotation matrix and a translation (metres).
Pose MakePose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m);

// Rotation vector (axis * angle, radians) <-> rotation matrix. Exact at and near identity.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotation_vector_rad);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& rotation);

// Geodesic angle between two rotations, radians, in [0, pi]. Robust near 0 and pi.
double RotationDistanceRad(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);
double RotationDistanceRad(const Pose& a, const Pose& b);
// Euclidean distance between the translations of two poses, metres.
double TranslationDistanceM(const Pose& a, const Pose& b);

// Nearest rotation matrix in the Frobenius norm (SVD projection, det = +1 enforced).
Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& m);

// True when every entry is finite.
bool IsFinite(const Pose& pose);
// True when `r` is orthonormal with det +1 within `tolerance` (max abs entry of R^T R - I and
// |det - 1|). On failure `why` (if given) says which test failed and by how much.
bool IsRotation(const Eigen::Matrix3d& r, double tolerance = 1e-6, std::string* why = nullptr);

// Chordal L2 mean of rotations (projection of the arithmetic mean) and mean translation.
Pose MeanPose(const std::vector<Pose>& poses);

}  // namespace handeye
