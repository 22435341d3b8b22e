// The robot_poses: and target_poses: blocks of dataset.yaml, and the pose files they describe
// (docs/FORMATS.md section 3.1, docs/BRING_YOUR_OWN_ROBOT.md): where the poses are (one table
// with a row per sample, or one file per sample named with {id}), which numbers of a row are the
// pose, and how they read (pose_reading.h: matrix, quaternion, rotation vector or Euler angles;
// value order, units, direction), with controller presets (pose_presets.h).
//
//   robot_poses:
//     preset: kuka                 # defaults for everything below; any key overrides it
//     table: robot/poses.csv       # or  files: robot/pose_{id}.txt
//     header: true                 # default: detected (a first row that is not all numbers)
//     delimiter: comma             # comma | semicolon | tab | whitespace; default: detected
//     id_column: image             # table only; default: data row k is sample k
//     columns: [X, Y, Z, A, B, C]  # by header name or 1-based index; default: every column
//     rotation: euler              # matrix | quaternion | rotation-vector | euler
//     sequence: ZYX                # euler: any of the 12 axis sequences ...
//     axes: intrinsic              # ... intrinsic (moving axes) or extrinsic (fixed axes)
//     angle_unit: deg              # euler, rotation-vector: deg | rad
//     quaternion_order: wxyz       # quaternion: xyzw | wxyz
//     matrix: 4x4                  # matrix: 4x4 | 3x4
//     matrix_order: row-major      # matrix: row-major | column-major
//     order: translation-first     # translation-first | rotation-first
//     translation_unit: mm         # m | mm
//     direction: base_from_flange  # or flange_from_base (target_poses: cam_from_target | target_from_cam)
//
// Without `table`/`files` the block only changes how the layout's own robot pose files read
// (e.g. `direction: flange_from_base` for inverted pose_fPe files). The legacy keys
// `translation_unit` and `euler` (jin3d's angles-by-axis convention) keep their meaning.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/pose_reading.h"

namespace YAML {
class Node;
}

namespace handeye::io {

enum class PoseRole { kRobot, kTarget };
// "robot_poses" / "target_poses".
const char* BlockName(PoseRole role);
// "base_from_flange" / "flange_from_base", "cam_from_target" / "target_from_cam".
const char* DirectionName(PoseRole role, bool inverted);

// The keys of a block that say how values read; unset = not said.
struct PoseReadingKeys {
  std::optional<std::string> preset;
  std::optional<RotationFormat> rotation;
  std::optional<int> matrix_rows;
  std::optional<MatrixOrder> matrix_order;
  std::optional<QuaternionOrder> quaternion_order;
  std::optional<std::string> sequence;  // the three axis letters
  std::optional<bool> intrinsic;
  std::optional<bool> angles_deg;
  std::optional<ValueOrder> value_order;
  std::optional<double> translation_scale_to_m;
  std::optional<bool> inverted;
  bool Any() const;
};

// A column of a table or a value of a per-sample file: by header name or by 1-based index.
struct ColumnRef {
  std::string name;
  int index = 0;  // 1-based; 0 when by name
  std::string Text() const;  // "'B'" or "3"
};

struct PoseSourceSpec {
  PoseRole role = PoseRole::kRobot;
  std::string table;  // relative to the dataset folder; one row per sample
  std::string files;  // relative; {id} in the file name
  std::optional<bool> header;
  std::string delimiter;  // "", "comma", "semicolon", "tab", "whitespace"
  std::optional<ColumnRef> id_column;
  std::vector<ColumnRef> columns;
  PoseReadingKeys keys;
  int line = 0;  // 1-based line of the block in dataset.yaml
  std::map<std::string, int> key_lines;  // key -> 1-based line in dataset.yaml
  bool HasFiles() const { return !table.empty() || !files.empty(); }
};

// Parses a robot_poses: / target_poses: block (yaml-cpp node) of `manifest_path`. Checks every
// key and value (IoError naming the key and its line); the legacy robot keys `translation_unit`
// (also stored in `*legacy_scale`) and `euler` (angles-by-axis convention, stored in
// `*legacy_euler`) are accepted for the robot block. `rotation:` and `euler:` together are an
// error.
PoseSourceSpec ParsePoseSourceBlock(const YAML::Node& block, const std::string& manifest_path, PoseRole role,
                                    std::optional<double>* legacy_scale, std::optional<std::string>* legacy_euler);
// The block as YAML lines (two-space indented under `<block>:`), for FormatManifest.
std::string FormatPoseSourceBlock(const PoseSourceSpec& spec);

// `base` with the keys applied: the preset first, then every key given. IoError (naming
// `manifest_path` and the block) for a key that does not fit the rotation (`quaternion_order`
// with `rotation: euler`), a sequence without `axes`, or a file layout without a rotation.
PoseReading ApplyReadingKeys(const PoseReadingKeys& keys, const PoseReading& base, const std::string& manifest_path,
                             PoseRole role);
// The keys that say `reading` exactly, as manifest lines under the block name ("robot_poses:\n
// rotation: euler\n  sequence: ZYX\n ..."): what the convention check proposes as a fix.
std::string FormatReadingLines(const PoseReading& reading, PoseRole role);

// One sample's values as read from a table or a per-sample file.
struct PoseRecord {
  std::string id;
  std::vector<double> values;
  Pose pose = Pose::Identity();
  std::string file;
  int line = 0;               // 1-based line of the (first) value
  std::vector<int> columns;   // 1-based column (field) of each value in its line
  std::vector<int> lines;     // 1-based line of each value
  std::string source;         // "poses.csv line 4"
};

// Reads every sample of `spec` (HasFiles()) under `reading`, relative to `dataset_dir`. IoError
// names the file, the sample, the line and the column of a value that does not parse, a row with
// too few columns, a missing column name, an id that is not a number or repeats, and a row that is
// no pose (pose_reading.h: quaternion norm, a matrix that is not a rotation).
std::vector<PoseRecord> ReadPoseSource(const std::string& dataset_dir, const PoseSourceSpec& spec,
                                       const PoseReading& reading, const PoseTolerances& tolerances = {});

// Converts `values` (read from `where`, e.g. "pose_fPe_3.yaml") under `reading`; IoError naming
// `file`, `sample_id` and the values at fault otherwise.
Pose PoseFromRecordValues(const PoseReading& reading, const std::vector<double>& values, const std::string& file,
                          const std::string& sample_id, const std::string& where,
                          const PoseTolerances& tolerances = {});

}  // namespace handeye::io
