#include "handeye/io/pose_yaml.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "io_util.h"

namespace handeye::io {

void CheckThetaU(double x, double y, double z, const std::string& path, const std::string& sample_id) {
  // theta-u is the rotation axis times an angle of at most pi (ViSP writes it so): a longer
  // vector is not a rotation vector in radians, most often one in degrees.
  const double angle = Eigen::Vector3d(x, y, z).stableNorm();
  if (angle > kMaxRotationVectorNormRad) {
    std::ostringstream os;
    os << "the rotation vector (tux, tuy, tuz) = (" << x << ", " << y << ", " << z << ") has length " << angle
       << ", more than pi: theta-u holds an angle of at most pi radians. If these are degrees, the angle is "
       << angle * M_PI / 180.0 << " rad: write radians";
    throw IoError(path, sample_id, os.str());
  }
}

std::vector<double> ReadVispPoseValues(const std::string& path, const std::string& sample_id) {
  const YAML::Node root = internal::LoadYamlFile(path, InputKind::kPoseYaml, sample_id);
  if (!root.IsMap()) {
    throw IoError(path, sample_id, "expected a vpPoseVector map with 'rows', 'cols' and 'data'");
  }
  const YAML::Node data = root["data"];
  if (!data) throw IoError(path, sample_id, "no 'data' key (not a vpPoseVector YAML file)");
  if (!data.IsSequence()) throw IoError(path, sample_id, "'data' must be a list of numbers");

  // Flatten [[a], [b], ...], [[a, b, ...]] and [a, b, ...] alike.
  std::vector<YAML::Node> scalars;
  for (const auto& entry : data) {
    if (entry.IsSequence()) {
      for (const auto& inner : entry) scalars.push_back(inner);
    } else {
      scalars.push_back(entry);
    }
  }
  if (scalars.size() != 6) {
    throw IoError(path, sample_id,
                  "expected 6 numbers under 'data', found " + std::to_string(scalars.size()));
  }
  const YAML::Node rows = root["rows"];
  const YAML::Node cols = root["cols"];
  if (rows || cols) {
    const double r = rows ? internal::FiniteNumber(rows, path, sample_id, "'rows'") : 1.0;
    const double c = cols ? internal::FiniteNumber(cols, path, sample_id, "'cols'") : 1.0;
    if (r * c != 6.0) {
      std::ostringstream os;
      os << "'rows' x 'cols' must be 6 for a pose vector, found " << r << " x " << c;
      throw IoError(path, sample_id, os.str());
    }
  }
  static const char* kNames[6] = {"tx", "ty", "tz", "tux", "tuy", "tuz"};
  std::vector<double> v(6);
  for (std::size_t i = 0; i < 6; ++i) {
    v[i] = internal::FiniteNumber(scalars[i], path, sample_id, "'data' entry " + std::to_string(i + 1) + " (" + kNames[i] + ")");
  }
  return v;
}

Pose ReadVispPoseYaml(const std::string& path, const std::string& sample_id) {
  const std::vector<double> v = ReadVispPoseValues(path, sample_id);
  CheckThetaU(v[3], v[4], v[5], path, sample_id);
  return MakePose(ExpSO3(Eigen::Vector3d(v[3], v[4], v[5])), Eigen::Vector3d(v[0], v[1], v[2]));
}

std::string FormatVispPoseYaml(const Pose& pose) {
  const Eigen::Vector3d t = pose.translation();
  const Eigen::Vector3d tu = LogSO3(pose.linear());
  std::string out = "rows: 6\ncols: 1\ndata: \n";
  for (int i = 0; i < 3; ++i) out += "  - [" + FormatDouble(t[i]) + "]\n";
  for (int i = 0; i < 3; ++i) out += "  - [" + FormatDouble(tu[i]) + "]\n";
  return out;
}

void WriteVispPoseYaml(const std::string& path, const Pose& pose) {
  if (!IsFinite(pose)) throw IoError(path, "", "refusing to write a pose with non-finite entries");
  WriteFileAtomic(path, FormatVispPoseYaml(pose));
}

}  // namespace handeye::io
