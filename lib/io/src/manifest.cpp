#include "handeye/io/manifest.h"

#include <cmath>
#include <sstream>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "io_util.h"
#include "manifest_target.h"

namespace handeye::io {
namespace {

std::string Str(const YAML::Node& n, const std::string& path, const std::string& what) {
  if (!n.IsScalar()) throw IoError(path, "", what + " must be a single value");
  return n.Scalar();
}

}  // namespace

Manifest ReadManifest(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path, InputKind::kManifest);
  Manifest m;
  if (root.IsNull()) return m;  // an empty manifest states nothing
  internal::RejectUnknownKeys(root, {"name", "description", "target", "setup", "robot_poses", "target_poses", "points", "camera", "depth",
                                     "files"},
                              path, "dataset.yaml");
  if (root["name"]) m.name = Str(root["name"], path, "'name'");
  if (root["description"]) m.description = Str(root["description"], path, "'description'");
  if (root["camera"]) internal::ReadCameraBlock(root["camera"], path, &m);
  if (root["setup"]) {
    const std::string s = Str(root["setup"], path, "'setup'");
    m.setup = ParseSetup(s);
    if (!m.setup) throw IoError(path, "", "'setup' must be eye-in-hand or eye-to-hand, found '" + s + "'");
  }
  if (const YAML::Node t = root["target"]) internal::ReadTargetBlock(t, path, &m);
  if (const YAML::Node r = root["robot_poses"]) {
    std::optional<std::string> legacy_euler;
    m.robot_pose_source = ParsePoseSourceBlock(r, path, PoseRole::kRobot, &m.robot_translation_scale_to_m, &legacy_euler);
    if (legacy_euler) m.euler = ParseEulerConvention(*legacy_euler);
  }
  if (const YAML::Node t = root["target_poses"]) {
    m.target_pose_source = ParsePoseSourceBlock(t, path, PoseRole::kTarget, nullptr, nullptr);
  }
  if (const YAML::Node p = root["points"]) {
    internal::RejectUnknownKeys(p, {"unit"}, path, "'points'");
    if (p["unit"]) {
      const std::string u = Str(p["unit"], path, "'points.unit'");
      if (u == "m") {
        m.points_scale_to_m = 1.0;
      } else if (u == "mm") {
        m.points_scale_to_m = 1e-3;
      } else {
        throw IoError(path, "", "'points.unit' must be m or mm, found '" + u + "'");
      }
    }
  }
  if (const YAML::Node d = root["depth"]) {
    internal::RejectUnknownKeys(d, {"scale_m_per_unit", "unit"}, path, "'depth'");
    if (d["unit"]) {
      const std::string u = d["unit"].IsScalar() ? d["unit"].Scalar() : "";
      if (u != "m" && u != "mm")
        throw IoError(path, "", "'depth.unit' (of 32-bit float depth and XYZ images) must be m or mm, found '" + u + "'");
      m.depth_float_unit_m = u == "m" ? 1.0 : 0.001;
    }
    if (d["scale_m_per_unit"]) {
      const double v = internal::FiniteNumber(d["scale_m_per_unit"], path, "", "'depth.scale_m_per_unit'");
      if (!(v > 0) || v > 0.01) {
        throw IoError(path, "", "'depth.scale_m_per_unit' must be in (0, 0.01] metres per unit (RealSense: 0.001 or 0.0001), found " +
                                    FormatDouble(v));
      }
      m.depth_scale_m_per_unit = v;
    }
  }
  if (const YAML::Node f = root["files"]) {
    internal::RejectUnknownKeys(f, {"image", "depth"}, path, "'files'");
    if (f["image"]) m.image_pattern = Str(f["image"], path, "'files.image'");
    if (f["depth"]) m.depth_pattern = Str(f["depth"], path, "'files.depth'");
    std::string why;
    if (!m.image_pattern.empty() && !ValidFilePattern(m.image_pattern, false, &why))
      throw IoError(path, "", "'files.image' " + why);
    if (!m.depth_pattern.empty() && !ValidFilePattern(m.depth_pattern, true, &why))
      throw IoError(path, "", "'files.depth' " + why);
  }
  return m;
}

bool ValidFilePattern(const std::string& pattern, bool frames, std::string* why) {
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = pattern.find(what); p != std::string::npos; p = pattern.find(what, p + 1)) ++n;
    return n;
  };
  const std::size_t slash = pattern.rfind('/');
  const std::string folder = slash == std::string::npos ? "" : pattern.substr(0, slash);
  std::string problem;
  if (count("{id}") != 1) problem = "needs {id} exactly once";
  else if (count("{frame}") > (frames ? 1u : 0u)) problem = frames ? "has {frame} more than once" : "cannot have {frame} (depth only)";
  else if (folder.find('{') != std::string::npos) problem = "has a placeholder in its folder; only the file name may have {id} and {frame}";
  else if (!pattern.empty() && pattern.front() == '/') problem = "must be relative to the dataset folder";
  else if (pattern.find("..") != std::string::npos) problem = "must stay inside the dataset folder (no '..')";
  if (problem.empty()) return true;
  if (why) *why = "'" + pattern + "' " + problem;
  return false;
}

std::string FormatManifest(const Manifest& m) {
  std::ostringstream os;
  os << "# handeye dataset manifest (docs/FORMATS.md)\n";
  if (!m.name.empty()) os << "name: " << internal::QuotedYaml(m.name) << "\n";
  if (!m.description.empty()) os << "description: " << internal::QuotedYaml(m.description) << "\n";
  internal::FormatTargetBlock(m, os);
  if (m.setup) os << "setup: " << ToString(*m.setup) << "\n";
  if (m.robot_translation_scale_to_m || m.euler || m.robot_pose_source) {
    os << "robot_poses:\n";
    if (m.robot_translation_scale_to_m) {
      const double s = *m.robot_translation_scale_to_m;
      if (s != 1.0 && s != 1e-3) {
        throw IoError("dataset.yaml", "", "translation scale " + FormatDouble(s) + " is neither m nor mm");
      }
      os << "  translation_unit: " << (s == 1.0 ? "m" : "mm") << "\n";
    }
    if (m.euler) os << "  euler: " << m.euler->Name() << "\n";
    if (m.robot_pose_source) {
      PoseSourceSpec spec = *m.robot_pose_source;
      if (m.robot_translation_scale_to_m) spec.keys.translation_scale_to_m.reset();  // written above
      os << FormatPoseSourceBlock(spec);
    }
  }
  if (m.target_pose_source) os << "target_poses:\n" << FormatPoseSourceBlock(*m.target_pose_source);
  if (m.points_scale_to_m) {
    const double s = *m.points_scale_to_m;
    if (s != 1.0 && s != 1e-3) {
      throw IoError("dataset.yaml", "", "point scale " + FormatDouble(s) + " is neither m nor mm");
    }
    os << "points:\n  unit: " << (s == 1.0 ? "m" : "mm") << "\n";
  }
  internal::FormatCameraBlock(m, os);
  if (m.depth_scale_m_per_unit || m.depth_float_unit_m) os << "depth:\n";
  if (m.depth_scale_m_per_unit) os << "  scale_m_per_unit: " << FormatDouble(*m.depth_scale_m_per_unit) << "\n";
  if (m.depth_float_unit_m) os << "  unit: " << (*m.depth_float_unit_m == 1.0 ? "m" : "mm") << "\n";
  if (!m.image_pattern.empty() || !m.depth_pattern.empty()) {
    os << "files:\n";
    if (!m.image_pattern.empty()) os << "  image: " << internal::QuotedYaml(m.image_pattern) << "\n";
    if (!m.depth_pattern.empty()) os << "  depth: " << internal::QuotedYaml(m.depth_pattern) << "\n";
  }
  return os.str();
}

}  // namespace handeye::io
