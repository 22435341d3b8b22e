// Files of a dataset folder that look like sample files but match none of the layout's names
// (pose_fPe_-7.yaml, pose_fPe_7.yml, "pose_fPe_ 7.yaml", an id in non-ASCII digits, image-3.png.bak):
// LoadDataset reports them in one note, so that a sample is never dropped without a word.
// Private to lib/io.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "handeye/io/manifest.h"

namespace handeye::io::internal {

// `files`: the names in the folder; `read`: those the layout read or knows (pose, image, point
// and depth files, camera, manifest, truth, board files); `dir`: the folder, to skip
// sub-folders; `expected`: the sample file names of the layout, for the note. Empty when no name
// looks like a sample file.
std::string LookAlikeNote(const std::string& dir, const std::vector<std::string>& files, const std::set<std::string>& read,
                          const std::string& expected);

// LookAlikeNote for the files of a dataset folder, added to `notes` when not empty. Besides the
// layout's own files (`read`), the folder's known files (dataset.yaml, truth.yaml, the camera file,
// board files) and those matched by dataset.yaml files: patterns count as read.
void AddLookAlikeNote(const std::string& dir, const std::vector<std::string>& files, std::set<std::string> read,
                      const std::string& expected, const Manifest& manifest, const std::string& camera_path,
                      std::vector<std::string>* notes);

}  // namespace handeye::io::internal
