// How a row of numbers becomes a pose: the representation of the rotation (matrix, quaternion,
// rotation vector, Euler angles), the order of the values, the units and the direction. Robot
// controllers, trackers and other tools export poses in every one of these; io/pose_source.h
// reads the files, this header turns one sample's values into a Pose and back.
//
// Values of one sample, by format (t = translation x y z in the reading's unit):
//   kMatrix          16 values (4x4) or 12 (3x4: the top three rows), row-major or column-major;
//                    the translation is the last column. A 4x4's last row must be 0 0 0 1.
//   kQuaternion      t, then the quaternion in `quaternion_order` (xyzw: x y z w, scalar last as
//                    ROS; wxyz: w x y z, scalar first as ABB's q1..q4), or the rotation first
//                    (`value_order`). Hamilton convention, R = R(q); unit norm within tolerance.
//   kRotationVector  t, then the rotation vector (axis * angle, radians or degrees): ViSP's
//                    theta-u, Universal Robots' rx ry rz, OpenCV's Rodrigues vector.
//   kEuler           t, then three angles (a1, a2, a3) in `euler`'s sequence order (euler.h:
//                    intrinsic R = R_s1(a1) R_s2(a2) R_s3(a3), extrinsic R = R_s3(a3) R_s2(a2)
//                    R_s1(a1)), radians or degrees.
// The pose built is `values_from`: the transform the values describe. With `inverted` the values
// describe its inverse (e.g. flange_from_base given where base_from_flange is wanted) and the pose
// returned is the inverse of the one they describe.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "handeye/geometry/euler.h"
#include "handeye/geometry/pose.h"

namespace handeye {

enum class RotationFormat { kMatrix, kQuaternion, kRotationVector, kEuler };
enum class MatrixOrder { kRowMajor, kColumnMajor };
enum class QuaternionOrder { kXyzw, kWxyz };
enum class ValueOrder { kTranslationFirst, kRotationFirst };

const char* ToString(RotationFormat f);  // "matrix", "quaternion", "rotation-vector", "euler"
const char* ToString(MatrixOrder o);     // "row-major", "column-major"
const char* ToString(QuaternionOrder o); // "xyzw", "wxyz"
const char* ToString(ValueOrder o);      // "translation-first", "rotation-first"

struct PoseReading {
  RotationFormat format = RotationFormat::kRotationVector;
  int matrix_rows = 4;  // kMatrix: 4 (4x4, 16 values) or 3 (3x4, 12 values)
  MatrixOrder matrix_order = MatrixOrder::kRowMajor;
  QuaternionOrder quaternion_order = QuaternionOrder::kXyzw;
  EulerSequence euler;  // kEuler
  // kEuler: sequence position p takes the rotation value euler_value[p] (0, 1, 2 = the first,
  // second, third rotation value). The identity for controllers; a permutation expresses an
  // angles-by-axis EulerConvention (euler.h, SequenceOf).
  int euler_value[3] = {0, 1, 2};
  bool angles_deg = false;  // kEuler and kRotationVector: degrees instead of radians
  ValueOrder value_order = ValueOrder::kTranslationFirst;  // kQuaternion, kRotationVector, kEuler
  double translation_scale_to_m = 1.0;  // metres per unit of the translation values (1, 1e-3 for mm)
  bool inverted = false;

  std::size_t ValueCount() const;
  // One line, e.g. "euler intrinsic ZYX, deg, mm" or "matrix 4x4 column-major, m, inverted".
  std::string Describe() const;
  bool operator==(const PoseReading& o) const;
  bool operator!=(const PoseReading& o) const { return !(*this == o); }
};

// How far a row may be from an exact pose before it is refused (then the rotation is projected
// onto SO(3) / the quaternion normalised). Exports print 4 to 9 decimals: an exact rotation
// printed with 4 decimals is within 1e-4 of orthonormal, and a wrong column read as part of a
// quaternion or a matrix is off by far more than 1e-3.
struct PoseTolerances {
  double quaternion_norm = 1e-3;     // | |q| - 1 |
  double orthonormality = 1e-3;      // max |R^T R - I| and |det R - 1|
  double matrix_last_row = 1e-6;     // 4x4: max |last row - (0 0 0 1)|
};

// Why a sample's values are no pose: the 0-based indices [first, last] of the values at fault,
// and the reason ("quaternion norm 1.31, expected 1 within 0.001").
struct PoseValueError {
  std::size_t first_value = 0;
  std::size_t last_value = 0;
  std::string reason;
};

// The pose of `values` under `reading`, in metres. False (and `error`) when the count is wrong, a
// value is not finite, the quaternion is far from unit norm, or the matrix is not a rotation.
bool PoseFromValues(const PoseReading& reading, const std::vector<double>& values, Pose* pose,
                    PoseValueError* error, const PoseTolerances& tolerances = {});

// The values that PoseFromValues reads back as `pose` (metres in, the reading's unit out): for
// writing files in any convention and for round-trip tests. Euler angles come from
// RotationToEulerSequence, quaternions with w >= 0, rotation vectors of angle <= pi.
std::vector<double> PoseToValues(const PoseReading& reading, const Pose& pose);

}  // namespace handeye
