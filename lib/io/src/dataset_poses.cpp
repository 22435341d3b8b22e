#include "dataset_poses.h"

#include <map>

#include "handeye/io/error.h"
#include "io_util.h"

namespace handeye::io::internal {
namespace {

std::string ManifestPath(const std::string& dir) { return JoinPath(dir, "dataset.yaml"); }

std::string BlockSource(const PoseSourceSpec& spec) {
  return std::string("dataset.yaml ") + BlockName(spec.role) + " (line " + std::to_string(spec.line) + ")";
}

// The reading of a block that names its own files: a preset or a rotation is required.
PoseReading FileReading(const std::string& dir, const PoseSourceSpec& spec) {
  if (!spec.keys.preset && !spec.keys.rotation) {
    throw IoError(ManifestPath(dir), "",
                  std::string("'") + BlockName(spec.role) + "' names pose files but not how they read: give 'preset' (e.g. kuka) "
                  "or 'rotation' (matrix, quaternion, rotation-vector, euler); docs/BRING_YOUR_OWN_ROBOT.md lists both");
  }
  return ApplyReadingKeys(spec.keys, PoseReading{}, ManifestPath(dir), spec.role);
}

}  // namespace

bool HasManifestRobotPoses(const Manifest& manifest) {
  return manifest.robot_pose_source && manifest.robot_pose_source->HasFiles();
}

void LoadManifestRobotPoses(const std::string& dir, const Manifest& manifest, Dataset* ds) {
  const PoseSourceSpec& spec = *manifest.robot_pose_source;
  ds->layout = "manifest";
  ds->robot_reading = FileReading(dir, spec);
  ds->robot_reading_source = BlockSource(spec);
  for (PoseRecord& r : ReadPoseSource(dir, spec, ds->robot_reading)) {
    DatasetSample s;
    s.id = r.id;
    s.base_from_flange = r.pose;
    s.robot_values = std::move(r.values);
    s.pose_source = r.source;
    ds->samples.push_back(std::move(s));
  }
}

void ApplyPoseBlocks(const std::string& dir, const Manifest& manifest, Dataset* ds) {
  if (manifest.robot_pose_source && !HasManifestRobotPoses(manifest) && manifest.robot_pose_source->keys.Any()) {
    const PoseSourceSpec& spec = *manifest.robot_pose_source;
    const PoseReading declared = ApplyReadingKeys(spec.keys, ds->robot_reading, ManifestPath(dir), PoseRole::kRobot);
    if (declared != ds->robot_reading) {
      for (DatasetSample& s : ds->samples) {
        const std::string file = s.pose_source.substr(0, s.pose_source.rfind(" row "));
        s.base_from_flange = PoseFromRecordValues(declared, s.robot_values, file, s.id, s.pose_source);
      }
      ds->robot_reading_source = ds->layout + " files as " + BlockSource(spec) + " says";
      ds->notes.push_back("robot poses read as " + declared.Describe() + " (" + BlockSource(spec) + ")");
    }
    ds->robot_reading = declared;
  }
  if (!manifest.target_pose_source) return;
  const PoseSourceSpec& spec = *manifest.target_pose_source;
  if (!spec.HasFiles()) {
    // The reading of the layout's own pose_cPo files (theta-u vectors in metres).
    PoseReading cpo;
    const PoseReading declared = ApplyReadingKeys(spec.keys, cpo, ManifestPath(dir), PoseRole::kTarget);
    int converted = 0;
    for (DatasetSample& s : ds->samples) {
      if (!s.cam_from_target) continue;
      s.cam_from_target = PoseFromRecordValues(declared, s.target_values, s.target_source, s.id, s.target_source);
      ++converted;
    }
    if (converted == 0)
      throw IoError(ManifestPath(dir), "", "'target_poses' (line " + std::to_string(spec.line) +
                                               ") says how target poses read, but the dataset has no pose_cPo files: give "
                                               "'table' or 'files'");
    ds->target_reading = declared;
    if (declared != cpo) ds->notes.push_back("target poses read as " + declared.Describe() + " (" + BlockSource(spec) + ")");
    return;
  }
  const PoseReading reading = FileReading(dir, spec);
  std::map<unsigned long long, DatasetSample*> by_value;
  for (DatasetSample& s : ds->samples) by_value[std::stoull(s.id)] = &s;
  for (PoseRecord& r : ReadPoseSource(dir, spec, reading)) {
    const auto it = by_value.find(std::stoull(r.id));
    if (it == by_value.end())
      throw IoError(r.file, r.id, r.source + ": target pose of sample " + r.id + " has no robot pose");
    DatasetSample& s = *it->second;
    if (s.cam_from_target)
      throw IoError(r.file, r.id, "sample " + r.id + " has a target pose in " + s.target_source + " and in " + r.source +
                                      ": keep one source of target poses");
    s.cam_from_target = r.pose;
    s.target_values = std::move(r.values);
    s.target_source = r.source;
  }
  ds->target_reading = reading;
  ds->target_from_manifest = true;
}

}  // namespace handeye::io::internal
