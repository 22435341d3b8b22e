// Private to lib/io: the parts of LoadDataset that the robot_poses: / target_poses: blocks of
// dataset.yaml drive (pose_source.h).
#pragma once

#include <string>

#include "handeye/io/dataset.h"

namespace handeye::io::internal {

// True when dataset.yaml names robot pose files (robot_poses.table or .files): the "manifest"
// layout.
bool HasManifestRobotPoses(const Manifest& manifest);

// The samples of the "manifest" layout: one per robot pose record, sorted by id.
void LoadManifestRobotPoses(const std::string& dir, const Manifest& manifest, Dataset* ds);

// After the layout's own reader filled the samples (robot_values, ds->robot_reading = the
// layout's reading): the reading keys of robot_poses (the poses are converted again from their
// values when they change the reading), and target_poses (files, or the reading of pose_cPo).
void ApplyPoseBlocks(const std::string& dir, const Manifest& manifest, Dataset* ds);

}  // namespace handeye::io::internal
