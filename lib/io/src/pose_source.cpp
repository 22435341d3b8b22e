// The robot_poses: / target_poses: block: parsing, formatting, applying to a reading.
#include "handeye/io/pose_source.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/pose_presets.h"
#include "io_util.h"

namespace handeye::io {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct BlockParser {
  const YAML::Node& block;
  std::string path;
  std::string name;  // "robot_poses"
  PoseSourceSpec* spec;

  int Line(const YAML::Node& n) const { return n.Mark().line + 1; }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    const auto it = spec->key_lines.find(key);
    throw IoError(path, "", "'" + name + "." + key + "' " + what +
                                (it == spec->key_lines.end() ? "" : " (dataset.yaml line " + std::to_string(it->second) + ")"));
  }
  std::string Scalar(const std::string& key) const {
    const YAML::Node n = block[key];
    if (!n.IsScalar()) Fail(key, "must be a single value");
    return n.Scalar();
  }
  // One of `choices` (case-insensitive); returns its index.
  std::size_t Choice(const std::string& key, const std::vector<std::string>& choices) const {
    const std::string v = Lower(Scalar(key));
    for (std::size_t i = 0; i < choices.size(); ++i)
      if (v == choices[i]) return i;
    std::string list;
    for (std::size_t i = 0; i < choices.size(); ++i)
      list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
    Fail(key, "must be " + list + ", found '" + block[key].Scalar() + "'");
  }
  ColumnRef Column(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(key, "entries must be column names or 1-based column numbers");
    ColumnRef c;
    const std::string s = n.Scalar();
    if (!s.empty() && std::all_of(s.begin(), s.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); })) {
      if (s.size() > 6 || std::stoi(s) < 1) Fail(key, "column number must be 1 to 999999, found '" + s + "'");
      c.index = std::stoi(s);
    } else {
      if (s.empty()) Fail(key, "has an empty column name");
      c.name = s;
    }
    return c;
  }
};

}  // namespace

const char* BlockName(PoseRole role) { return role == PoseRole::kRobot ? "robot_poses" : "target_poses"; }

const char* DirectionName(PoseRole role, bool inverted) {
  if (role == PoseRole::kRobot) return inverted ? "flange_from_base" : "base_from_flange";
  return inverted ? "target_from_cam" : "cam_from_target";
}

bool PoseReadingKeys::Any() const {
  return preset || rotation || matrix_rows || matrix_order || quaternion_order || sequence || intrinsic || angles_deg ||
         value_order || translation_scale_to_m || inverted;
}

std::string ColumnRef::Text() const { return index > 0 ? std::to_string(index) : "'" + name + "'"; }

PoseSourceSpec ParsePoseSourceBlock(const YAML::Node& block, const std::string& path, PoseRole role,
                                    std::optional<double>* legacy_scale, std::optional<std::string>* legacy_euler) {
  PoseSourceSpec spec;
  spec.role = role;
  spec.line = block.Mark().line + 1;
  const std::string name = BlockName(role);
  if (role == PoseRole::kRobot) {
    internal::RejectUnknownKeys(block, {"preset", "table", "files", "header", "delimiter", "id_column", "columns", "rotation",
                                        "sequence", "axes", "angle_unit", "quaternion_order", "matrix", "matrix_order",
                                        "order", "translation_unit", "direction", "euler"},
                                path, "'" + name + "'");
  } else {
    internal::RejectUnknownKeys(block, {"preset", "table", "files", "header", "delimiter", "id_column", "columns", "rotation",
                                        "sequence", "axes", "angle_unit", "quaternion_order", "matrix", "matrix_order",
                                        "order", "translation_unit", "direction"},
                                path, "'" + name + "'");
  }
  for (const auto& kv : block) spec.key_lines[kv.first.Scalar()] = kv.first.Mark().line + 1;
  BlockParser p{block, path, name, &spec};
  PoseReadingKeys& k = spec.keys;
  if (block["preset"]) {
    const std::string s = p.Scalar("preset");
    if (!FindPosePreset(s)) p.Fail("preset", "'" + s + "' is not a known preset (known: " + PosePresetNames() + ")");
    k.preset = FindPosePreset(s)->name;
  }
  if (block["table"] && block["files"]) p.Fail("files", "and 'table' cannot both be given: one table, or one file per sample");
  if (block["table"]) spec.table = p.Scalar("table");
  if (block["files"]) {
    spec.files = p.Scalar("files");
    const std::size_t slash = spec.files.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : spec.files.substr(0, slash);
    std::size_t ids = 0;
    for (std::size_t q = spec.files.find("{id}"); q != std::string::npos; q = spec.files.find("{id}", q + 1)) ++ids;
    if (ids != 1) p.Fail("files", "'" + spec.files + "' needs {id} exactly once");
    if (folder.find('{') != std::string::npos) p.Fail("files", "'" + spec.files + "' has a placeholder in its folder");
  }
  for (const std::string& f : {spec.table, spec.files}) {
    if (f.empty()) continue;
    if (f.front() == '/') p.Fail(block["table"] ? "table" : "files", "must be relative to the dataset folder");
    if (f.find("..") != std::string::npos) p.Fail(block["table"] ? "table" : "files", "must stay inside the dataset folder (no '..')");
  }
  if (block["header"]) {
    const std::size_t c = p.Choice("header", {"true", "false", "yes", "no"});
    spec.header = c == 0 || c == 2;
  }
  if (block["delimiter"]) {
    static const std::vector<std::string> names = {"comma", "semicolon", "tab", "whitespace", ",", ";"};
    const std::size_t c = p.Choice("delimiter", names);
    spec.delimiter = c == 4 ? "comma" : c == 5 ? "semicolon" : names[c];
  }
  if (block["id_column"]) {
    if (spec.table.empty()) p.Fail("id_column", "is for a table (with files: the id comes from the file name)");
    spec.id_column = p.Column(block["id_column"], "id_column");
  }
  if (block["columns"]) {
    const YAML::Node c = block["columns"];
    if (!c.IsSequence() || c.size() == 0) p.Fail("columns", "must be a list of column names or 1-based numbers");
    for (const auto& e : c) spec.columns.push_back(p.Column(e, "columns"));
  }
  if (block["rotation"]) {
    const std::size_t c = p.Choice("rotation", {"matrix", "quaternion", "rotation-vector", "euler"});
    k.rotation = static_cast<RotationFormat>(c);
  }
  if (block["sequence"]) {
    const std::string s = p.Scalar("sequence");
    if (!ParseEulerSequence(s, true))
      p.Fail("sequence", "must be three axis letters with no two consecutive equal (xyz, zyx, zyz, ...), found '" + s + "'");
    k.sequence = Lower(s);
  }
  if (block["axes"]) k.intrinsic = p.Choice("axes", {"intrinsic", "extrinsic"}) == 0;
  if (block["angle_unit"]) k.angles_deg = p.Choice("angle_unit", {"rad", "deg"}) == 1;
  if (block["quaternion_order"])
    k.quaternion_order = static_cast<QuaternionOrder>(p.Choice("quaternion_order", {"xyzw", "wxyz"}));
  if (block["matrix"]) k.matrix_rows = p.Choice("matrix", {"4x4", "3x4"}) == 0 ? 4 : 3;
  if (block["matrix_order"])
    k.matrix_order = static_cast<MatrixOrder>(p.Choice("matrix_order", {"row-major", "column-major"}));
  if (block["order"]) k.value_order = static_cast<ValueOrder>(p.Choice("order", {"translation-first", "rotation-first"}));
  if (block["translation_unit"]) {
    k.translation_scale_to_m = p.Choice("translation_unit", {"m", "mm"}) == 0 ? 1.0 : 1e-3;
    if (legacy_scale) *legacy_scale = k.translation_scale_to_m;
  }
  if (block["direction"]) {
    k.inverted = p.Choice("direction", {DirectionName(role, false), DirectionName(role, true)}) == 1;
  }
  if (block["euler"]) {
    if (block["rotation"] || block["sequence"] || block["axes"])
      p.Fail("euler", "is the angles-by-axis convention of jin3d's robot/tcp.txt; with 'rotation', 'sequence' or 'axes' "
                      "give the Euler convention by those keys only");
    const std::string e = p.Scalar("euler");
    if (!ParseEulerConvention(e)) p.Fail("euler", "must be one of xyz, xzy, yxz, yzx, zxy, zyx, found '" + e + "'");
    if (legacy_euler) *legacy_euler = Lower(e);
  }
  return spec;
}

std::string FormatPoseSourceBlock(const PoseSourceSpec& s) {
  std::ostringstream os;
  const PoseReadingKeys& k = s.keys;
  if (k.preset) os << "  preset: " << *k.preset << "\n";
  if (!s.table.empty()) os << "  table: " << internal::QuotedYaml(s.table) << "\n";
  if (!s.files.empty()) os << "  files: " << internal::QuotedYaml(s.files) << "\n";
  if (s.header) os << "  header: " << (*s.header ? "true" : "false") << "\n";
  if (!s.delimiter.empty()) os << "  delimiter: " << s.delimiter << "\n";
  auto col = [](const ColumnRef& c) { return c.index > 0 ? std::to_string(c.index) : internal::QuotedYaml(c.name); };
  if (s.id_column) os << "  id_column: " << col(*s.id_column) << "\n";
  if (!s.columns.empty()) {
    os << "  columns: [";
    for (std::size_t i = 0; i < s.columns.size(); ++i) os << (i ? ", " : "") << col(s.columns[i]);
    os << "]\n";
  }
  if (k.rotation) os << "  rotation: " << ToString(*k.rotation) << "\n";
  if (k.sequence) os << "  sequence: " << *k.sequence << "\n";
  if (k.intrinsic) os << "  axes: " << (*k.intrinsic ? "intrinsic" : "extrinsic") << "\n";
  if (k.angles_deg) os << "  angle_unit: " << (*k.angles_deg ? "deg" : "rad") << "\n";
  if (k.quaternion_order) os << "  quaternion_order: " << ToString(*k.quaternion_order) << "\n";
  if (k.matrix_rows) os << "  matrix: " << (*k.matrix_rows == 4 ? "4x4" : "3x4") << "\n";
  if (k.matrix_order) os << "  matrix_order: " << ToString(*k.matrix_order) << "\n";
  if (k.value_order) os << "  order: " << ToString(*k.value_order) << "\n";
  if (k.translation_scale_to_m) {
    const double v = *k.translation_scale_to_m;
    if (v != 1.0 && v != 1e-3) throw IoError("dataset.yaml", "", "translation scale " + FormatDouble(v) + " is neither m nor mm");
    os << "  translation_unit: " << (v == 1.0 ? "m" : "mm") << "\n";
  }
  if (k.inverted) os << "  direction: " << DirectionName(s.role, *k.inverted) << "\n";
  return os.str();
}

PoseReading ApplyReadingKeys(const PoseReadingKeys& k, const PoseReading& base, const std::string& path, PoseRole role) {
  const std::string name = BlockName(role);
  PoseReading r = base;
  if (k.preset) {
    const PosePreset* p = FindPosePreset(*k.preset);
    if (!p) throw IoError(path, "", "'" + name + ".preset' '" + *k.preset + "' is not a known preset (known: " + PosePresetNames() + ")");
    r = p->reading;
  }
  if (k.rotation && *k.rotation != r.format) {
    const PoseReading defaults;
    r.format = *k.rotation;
    // A new rotation type starts from its own defaults, not the preset's.
    r.matrix_rows = defaults.matrix_rows;
    r.matrix_order = defaults.matrix_order;
    r.quaternion_order = defaults.quaternion_order;
    r.angles_deg = defaults.angles_deg;
    for (int p = 0; p < 3; ++p) r.euler_value[p] = p;
    if (r.format == RotationFormat::kEuler && !k.sequence)
      throw IoError(path, "", "'" + name + ".rotation' euler needs 'sequence' (e.g. ZYX) and 'axes' (intrinsic or extrinsic)");
  }
  auto need = [&](bool ok, const std::string& key, const char* format) {
    if (!ok)
      throw IoError(path, "", "'" + name + "." + key + "' is for rotation: " + format + ", but the rotation is " +
                                  ToString(r.format));
  };
  if (k.matrix_rows) { need(r.format == RotationFormat::kMatrix, "matrix", "matrix"); r.matrix_rows = *k.matrix_rows; }
  if (k.matrix_order) { need(r.format == RotationFormat::kMatrix, "matrix_order", "matrix"); r.matrix_order = *k.matrix_order; }
  if (k.quaternion_order) {
    need(r.format == RotationFormat::kQuaternion, "quaternion_order", "quaternion");
    r.quaternion_order = *k.quaternion_order;
  }
  if (k.sequence || k.intrinsic) {
    need(r.format == RotationFormat::kEuler, k.sequence ? "sequence" : "axes", "euler");
    if (k.sequence && !k.intrinsic && !k.preset)
      throw IoError(path, "", "'" + name + ".sequence' " + *k.sequence +
                                  " needs 'axes': intrinsic (moving axes, R = R_" + std::string(1, static_cast<char>(std::toupper((*k.sequence)[0]))) +
                                  "(a1) ...) or extrinsic (fixed axes, R = ... R_" + std::string(1, static_cast<char>(std::toupper((*k.sequence)[0]))) +
                                  "(a1)); the two are different rotations");
    const std::string axes = k.sequence ? *k.sequence : r.euler.Name();
    r.euler = *ParseEulerSequence(axes, k.intrinsic ? *k.intrinsic : r.euler.intrinsic);
    for (int p = 0; p < 3; ++p) r.euler_value[p] = p;
  }
  if (k.angles_deg) {
    need(r.format == RotationFormat::kEuler || r.format == RotationFormat::kRotationVector, "angle_unit", "euler or rotation-vector");
    r.angles_deg = *k.angles_deg;
  }
  if (k.value_order) {
    if (r.format == RotationFormat::kMatrix)
      throw IoError(path, "", "'" + name + ".order' is for quaternion, rotation-vector and euler rows; a matrix has its own layout");
    r.value_order = *k.value_order;
  }
  if (k.translation_scale_to_m) r.translation_scale_to_m = *k.translation_scale_to_m;
  if (k.inverted) r.inverted = *k.inverted;
  return r;
}

std::string FormatReadingLines(const PoseReading& r, PoseRole role) {
  std::ostringstream os;
  os << BlockName(role) << ":\n  rotation: " << ToString(r.format) << "\n";
  switch (r.format) {
    case RotationFormat::kMatrix:
      os << "  matrix: " << (r.matrix_rows == 4 ? "4x4" : "3x4") << "\n  matrix_order: " << ToString(r.matrix_order) << "\n";
      break;
    case RotationFormat::kQuaternion:
      os << "  quaternion_order: " << ToString(r.quaternion_order) << "\n";
      break;
    case RotationFormat::kEuler:
      os << "  sequence: " << Lower(r.euler.Name()) << "\n  axes: " << (r.euler.intrinsic ? "intrinsic" : "extrinsic") << "\n";
      [[fallthrough]];
    case RotationFormat::kRotationVector:
      os << "  angle_unit: " << (r.angles_deg ? "deg" : "rad") << "\n";
      break;
  }
  if (r.format != RotationFormat::kMatrix && r.value_order != ValueOrder::kTranslationFirst)
    os << "  order: " << ToString(r.value_order) << "\n";
  const double s = r.translation_scale_to_m;
  os << "  translation_unit: " << (s == 1.0 ? "m" : s == 1e-3 ? "mm" : FormatDouble(s) + " (m per unit)") << "\n";
  os << "  direction: " << DirectionName(role, r.inverted) << "\n";
  return os.str();
}

Pose PoseFromRecordValues(const PoseReading& reading, const std::vector<double>& values, const std::string& file,
                          const std::string& sample_id, const std::string& where, const PoseTolerances& tolerances) {
  Pose pose;
  PoseValueError error;
  if (!PoseFromValues(reading, values, &pose, &error, tolerances)) {
    const std::string which = error.first_value == error.last_value
                                  ? "value " + std::to_string(error.first_value + 1)
                                  : "values " + std::to_string(error.first_value + 1) + "-" + std::to_string(error.last_value + 1);
    throw IoError(file, sample_id, where + " " + which + ": " + error.reason + " (read as " + reading.Describe() + ")");
  }
  return pose;
}

}  // namespace handeye::io
