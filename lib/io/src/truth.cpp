#include "handeye/io/truth.h"

#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/pose_yaml.h"
#include "io_util.h"

namespace handeye::io {
namespace {

Pose ReadPose(const YAML::Node& root, const char* key, const std::string& path) {
  const YAML::Node n = root[key];
  if (!n) throw IoError(path, "", std::string("missing pose '") + key + "'");
  const std::string where = std::string("'") + key + "'";
  internal::RejectUnknownKeys(n, {"translation_m", "rotation_vector_rad", "quaternion_xyzw"}, path,
                              where);
  const auto t = internal::FiniteNumbers(n["translation_m"], 3, path, "", where + " translation_m");
  std::optional<Eigen::Matrix3d> r_vec, r_quat;
  if (n["rotation_vector_rad"]) {
    const auto v = internal::FiniteNumbers(n["rotation_vector_rad"], 3, path, "",
                                           where + " rotation_vector_rad");
    if (Eigen::Vector3d(v[0], v[1], v[2]).norm() > kMaxRotationVectorNormRad)
      throw IoError(path, "", where + " rotation_vector_rad is longer than pi: a rotation vector in radians has an angle of at "
                                      "most pi (degrees written as radians?)");
    r_vec = ExpSO3(Eigen::Vector3d(v[0], v[1], v[2]));
  }
  if (n["quaternion_xyzw"]) {
    const auto q = internal::FiniteNumbers(n["quaternion_xyzw"], 4, path, "",
                                           where + " quaternion_xyzw");
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    if (std::abs(quat.norm() - 1.0) > 1e-6) {
      std::ostringstream os;
      os << where << " quaternion_xyzw is not a unit quaternion (norm " << quat.norm() << ")";
      throw IoError(path, "", os.str());
    }
    r_quat = quat.normalized().toRotationMatrix();
  }
  if (!r_vec && !r_quat) {
    throw IoError(path, "", where + " needs rotation_vector_rad or quaternion_xyzw");
  }
  if (r_vec && r_quat) {
    const double d = RotationDistanceRad(*r_vec, *r_quat);
    if (d > 1e-9) {
      std::ostringstream os;
      os << where << " rotation_vector_rad and quaternion_xyzw disagree by " << d << " rad";
      throw IoError(path, "", os.str());
    }
  }
  return MakePose(r_vec ? *r_vec : *r_quat, Eigen::Vector3d(t[0], t[1], t[2]));
}

std::string List(std::initializer_list<double> v) {
  std::string out = "[";
  for (double x : v) out += (out.size() > 1 ? ", " : "") + FormatDouble(x);
  return out + "]";
}

void WritePose(std::ostringstream& os, const char* key, const Pose& p) {
  const Eigen::Vector3d t = p.translation();
  const Eigen::Vector3d w = LogSO3(p.linear());
  Eigen::Quaterniond q(p.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  os << key << ":\n"
     << "  translation_m: " << List({t.x(), t.y(), t.z()}) << "\n"
     << "  rotation_vector_rad: " << List({w.x(), w.y(), w.z()}) << "\n"
     << "  quaternion_xyzw: " << List({q.x(), q.y(), q.z(), q.w()}) << "\n";
}

}  // namespace

Truth ReadTruthYaml(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path, InputKind::kTruth);
  if (!root.IsMap()) throw IoError(path, "", "expected a map with 'setup' and poses");
  internal::RejectUnknownKeys(root, {"setup", "description", "flange_from_cam", "base_from_target",
                                     "base_from_cam", "flange_from_target", "points_in_base"},
                              path, "truth.yaml");
  Truth truth;
  // A list or map where text belongs would make yaml-cpp throw its own exception: say it here.
  for (const char* key : {"setup", "description"}) {
    if (root[key] && !root[key].IsScalar()) {
      throw IoError(path, "", std::string("'") + key + "' must be text, found a list or map");
    }
  }
  if (root["setup"]) {
    const std::string s = root["setup"].Scalar();
    const auto setup = ParseSetup(s);
    if (!setup) throw IoError(path, "", "'setup' must be eye-in-hand or eye-to-hand, found '" + s + "'");
    truth.setup = *setup;
  }
  if (root["description"]) truth.description = root["description"].Scalar();
  if (truth.setup == Setup::kEyeInHand) {
    truth.flange_from_cam = ReadPose(root, "flange_from_cam", path);
    truth.base_from_target = ReadPose(root, "base_from_target", path);
  } else {
    truth.base_from_cam = ReadPose(root, "base_from_cam", path);
    truth.flange_from_target = ReadPose(root, "flange_from_target", path);
  }
  if (const YAML::Node points = root["points_in_base"]) {
    if (!points.IsSequence()) throw IoError(path, "", "'points_in_base' must be a list of {id, position_m}");
    std::set<int> ids;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string where = "'points_in_base' entry " + std::to_string(i + 1);
      const YAML::Node n = points[i];
      if (!n.IsMap()) throw IoError(path, "", where + " must be a map {id, position_m}");
      internal::RejectUnknownKeys(n, {"id", "position_m"}, path, where);
      if (!n["id"]) throw IoError(path, "", where + " has no 'id'");
      const double id = internal::FiniteNumber(n["id"], path, "", where + " id");
      if (id < 0 || std::floor(id) != id || id > 1e9) {
        throw IoError(path, "", where + " id must be a non-negative integer");
      }
      const auto p = internal::FiniteNumbers(n["position_m"], 3, path, "", where + " position_m");
      Truth::FixedPoint point;
      point.id = static_cast<int>(id);
      point.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
      if (!ids.insert(point.id).second) {
        throw IoError(path, "", where + ": point id " + std::to_string(point.id) + " given twice");
      }
      truth.points_in_base.push_back(point);
    }
  }
  return truth;
}

std::string FormatTruthYaml(const Truth& truth) {
  std::ostringstream os;
  os << "# Ground truth of a simulated dataset (docs/FORMATS.md). Metres, radians.\n";
  os << "setup: " << ToString(truth.setup) << "\n";
  if (!truth.description.empty()) os << "description: " << internal::QuotedYaml(truth.description) << "\n";
  if (truth.setup == Setup::kEyeInHand) {
    WritePose(os, "flange_from_cam", truth.flange_from_cam);
    WritePose(os, "base_from_target", truth.base_from_target);
  } else {
    WritePose(os, "base_from_cam", truth.base_from_cam);
    WritePose(os, "flange_from_target", truth.flange_from_target);
  }
  if (!truth.points_in_base.empty()) {
    os << "points_in_base:\n";
    for (const Truth::FixedPoint& p : truth.points_in_base) {
      os << "  - {id: " << p.id << ", position_m: "
         << List({p.position_m.x(), p.position_m.y(), p.position_m.z()}) << "}\n";
    }
  }
  return os.str();
}

void WriteTruthYaml(const std::string& path, const Truth& truth) {
  WriteFileAtomic(path, FormatTruthYaml(truth));
}

}  // namespace handeye::io
