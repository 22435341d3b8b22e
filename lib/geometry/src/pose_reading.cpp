#include "handeye/geometry/pose_reading.h"

#include <cmath>
#include <sstream>

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

std::string Num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// First/last index of the translation and rotation values (not for matrices).
struct Layout {
  std::size_t t = 0;  // first translation value
  std::size_t r = 3;  // first rotation value
  std::size_t rotation_count = 3;
};

Layout LayoutOf(const PoseReading& reading) {
  Layout l;
  l.rotation_count = reading.format == RotationFormat::kQuaternion ? 4 : 3;
  if (reading.value_order == ValueOrder::kRotationFirst) {
    l.r = 0;
    l.t = l.rotation_count;
  }
  return l;
}

// Matrix entry (row, col) of a 4x4 / 3x4 stored in `values`.
std::size_t MatrixIndex(const PoseReading& reading, int row, int col) {
  const int rows = reading.matrix_rows;
  return static_cast<std::size_t>(reading.matrix_order == MatrixOrder::kRowMajor ? row * 4 + col : col * rows + row);
}

bool Fail(PoseValueError* error, std::size_t first, std::size_t last, const std::string& reason) {
  if (error) *error = {first, last, reason};
  return false;
}

}  // namespace

const char* ToString(RotationFormat f) {
  switch (f) {
    case RotationFormat::kMatrix: return "matrix";
    case RotationFormat::kQuaternion: return "quaternion";
    case RotationFormat::kRotationVector: return "rotation-vector";
    case RotationFormat::kEuler: return "euler";
  }
  return "unknown";
}
const char* ToString(MatrixOrder o) { return o == MatrixOrder::kRowMajor ? "row-major" : "column-major"; }
const char* ToString(QuaternionOrder o) { return o == QuaternionOrder::kXyzw ? "xyzw" : "wxyz"; }
const char* ToString(ValueOrder o) {
  return o == ValueOrder::kTranslationFirst ? "translation-first" : "rotation-first";
}

std::size_t PoseReading::ValueCount() const {
  switch (format) {
    case RotationFormat::kMatrix: return matrix_rows == 3 ? 12 : 16;
    case RotationFormat::kQuaternion: return 7;
    case RotationFormat::kRotationVector:
    case RotationFormat::kEuler: return 6;
  }
  return 0;
}

std::string PoseReading::Describe() const {
  std::ostringstream os;
  os << ToString(format);
  switch (format) {
    case RotationFormat::kMatrix:
      os << " " << (matrix_rows == 3 ? "3x4" : "4x4") << " " << ToString(matrix_order);
      break;
    case RotationFormat::kQuaternion:
      os << " " << ToString(quaternion_order);
      break;
    case RotationFormat::kEuler:
      os << " " << (euler.intrinsic ? "intrinsic " : "extrinsic ") << euler.Name();
      if (euler_value[0] != 0 || euler_value[1] != 1 || euler_value[2] != 2)
        os << " (angles " << euler_value[0] + 1 << euler_value[1] + 1 << euler_value[2] + 1 << ")";
      [[fallthrough]];
    case RotationFormat::kRotationVector:
      os << ", " << (angles_deg ? "deg" : "rad");
      break;
  }
  if (format != RotationFormat::kMatrix && value_order == ValueOrder::kRotationFirst) os << ", rotation first";
  if (translation_scale_to_m == 1.0) os << ", m";
  else if (translation_scale_to_m == 1e-3) os << ", mm";
  else if (translation_scale_to_m == 1e-2) os << ", cm";
  else os << ", x" << Num(translation_scale_to_m) << " m";
  if (inverted) os << ", inverted";
  return os.str();
}

bool PoseReading::operator==(const PoseReading& o) const {
  if (format != o.format || translation_scale_to_m != o.translation_scale_to_m || inverted != o.inverted) return false;
  if (format != RotationFormat::kMatrix && value_order != o.value_order) return false;
  switch (format) {
    case RotationFormat::kMatrix: return matrix_rows == o.matrix_rows && matrix_order == o.matrix_order;
    case RotationFormat::kQuaternion: return quaternion_order == o.quaternion_order;
    case RotationFormat::kRotationVector: return angles_deg == o.angles_deg;
    case RotationFormat::kEuler:
      return angles_deg == o.angles_deg && euler == o.euler && euler_value[0] == o.euler_value[0] &&
             euler_value[1] == o.euler_value[1] && euler_value[2] == o.euler_value[2];
  }
  return false;
}

bool PoseFromValues(const PoseReading& reading, const std::vector<double>& v, Pose* pose,
                    PoseValueError* error, const PoseTolerances& tol) {
  const std::size_t n = reading.ValueCount();
  if (v.size() != n) {
    return Fail(error, 0, v.empty() ? 0 : v.size() - 1,
                "expected " + std::to_string(n) + " values (" + reading.Describe() + "), found " + std::to_string(v.size()));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(v[k])) return Fail(error, k, k, std::string("value is ") + (std::isnan(v[k]) ? "NaN" : "infinite"));
  }
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  const double angle_scale = reading.angles_deg ? kRadPerDeg : 1.0;
  if (reading.format == RotationFormat::kMatrix) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r(i, j) = v[MatrixIndex(reading, i, j)];
      t[i] = v[MatrixIndex(reading, i, 3)];
    }
    if (reading.matrix_rows == 4) {
      const double d[4] = {v[MatrixIndex(reading, 3, 0)], v[MatrixIndex(reading, 3, 1)], v[MatrixIndex(reading, 3, 2)],
                           v[MatrixIndex(reading, 3, 3)] - 1.0};
      double worst = 0;
      for (double x : d) worst = std::max(worst, std::abs(x));
      if (worst > tol.matrix_last_row) {
        const std::size_t first = std::min(MatrixIndex(reading, 3, 0), MatrixIndex(reading, 3, 3));
        const std::size_t last = std::max(MatrixIndex(reading, 3, 0), MatrixIndex(reading, 3, 3));
        return Fail(error, first, last,
                    "the last matrix row (" + std::string(ToString(reading.matrix_order)) + ") is " + Num(d[0]) + " " + Num(d[1]) +
                        " " + Num(d[2]) + " " + Num(d[3] + 1.0) + ", expected 0 0 0 1");
      }
    }
    std::string why;
    if (!IsRotation(r, tol.orthonormality, &why))
      return Fail(error, 0, n - 1, "the 3x3 block is not a rotation: " + why);
    r = ProjectToSO3(r);
  } else {
    const Layout l = LayoutOf(reading);
    t = Eigen::Vector3d(v[l.t], v[l.t + 1], v[l.t + 2]);
    if (reading.format == RotationFormat::kQuaternion) {
      const bool wxyz = reading.quaternion_order == QuaternionOrder::kWxyz;
      const double w = v[l.r + (wxyz ? 0 : 3)];
      const std::size_t x0 = l.r + (wxyz ? 1 : 0);
      Eigen::Quaterniond q(w, v[x0], v[x0 + 1], v[x0 + 2]);
      const double norm = q.norm();
      if (std::abs(norm - 1.0) > tol.quaternion_norm) {
        return Fail(error, l.r, l.r + 3,
                    "quaternion norm " + Num(norm) + ", expected 1 within " + Num(tol.quaternion_norm));
      }
      r = q.normalized().toRotationMatrix();
    } else if (reading.format == RotationFormat::kRotationVector) {
      r = ExpSO3(angle_scale * Eigen::Vector3d(v[l.r], v[l.r + 1], v[l.r + 2]));
    } else {
      Eigen::Vector3d a;
      for (int p = 0; p < 3; ++p) a[p] = angle_scale * v[l.r + static_cast<std::size_t>(reading.euler_value[p])];
      r = EulerSequenceToRotation(reading.euler, a);
    }
  }
  Pose p = MakePose(r, reading.translation_scale_to_m * t);
  *pose = reading.inverted ? Pose(p.inverse()) : p;
  return true;
}

std::vector<double> PoseToValues(const PoseReading& reading, const Pose& pose_in) {
  const Pose pose = reading.inverted ? Pose(pose_in.inverse()) : pose_in;
  const Eigen::Matrix3d r = pose.linear();
  const Eigen::Vector3d t = pose.translation() / reading.translation_scale_to_m;
  std::vector<double> v(reading.ValueCount(), 0.0);
  const double angle_scale = reading.angles_deg ? 1.0 / kRadPerDeg : 1.0;
  if (reading.format == RotationFormat::kMatrix) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) v[MatrixIndex(reading, i, j)] = r(i, j);
      v[MatrixIndex(reading, i, 3)] = t[i];
    }
    if (reading.matrix_rows == 4) v[MatrixIndex(reading, 3, 3)] = 1.0;
    return v;
  }
  const Layout l = LayoutOf(reading);
  for (int i = 0; i < 3; ++i) v[l.t + static_cast<std::size_t>(i)] = t[i];
  if (reading.format == RotationFormat::kQuaternion) {
    Eigen::Quaterniond q(r);
    if (q.w() < 0) q.coeffs() *= -1.0;
    const bool wxyz = reading.quaternion_order == QuaternionOrder::kWxyz;
    v[l.r + (wxyz ? 0 : 3)] = q.w();
    const std::size_t x0 = l.r + (wxyz ? 1 : 0);
    v[x0] = q.x();
    v[x0 + 1] = q.y();
    v[x0 + 2] = q.z();
  } else if (reading.format == RotationFormat::kRotationVector) {
    const Eigen::Vector3d w = angle_scale * LogSO3(r);
    for (int i = 0; i < 3; ++i) v[l.r + static_cast<std::size_t>(i)] = w[i];
  } else {
    const Eigen::Vector3d a = angle_scale * RotationToEulerSequence(reading.euler, r);
    for (int p = 0; p < 3; ++p) v[l.r + static_cast<std::size_t>(reading.euler_value[p])] = a[p];
  }
  return v;
}

}  // namespace handeye
