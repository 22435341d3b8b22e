// The `target:` and inline `camera:` blocks of dataset.yaml (manifest.h; docs/FORMATS.md section 3).
#pragma once

#include <yaml-cpp/yaml.h>

#include <ostream>
#include <string>

#include "handeye/io/manifest.h"

namespace handeye::io::internal {

// `target:` as the one-line form ("charuco:DICT_5X5_100:8x11:0.03:0.022") or a map. A chessboard
// fills Manifest::board (any of its facts may be missing, as before); any other type fills
// Manifest::target and must be complete. IoError naming the key.
void ReadTargetBlock(const YAML::Node& node, const std::string& path, Manifest* m);
void FormatTargetBlock(const Manifest& m, std::ostream& os);

// `camera:` as a file name (Manifest::camera_file) or inline intrinsics (Manifest::camera:
// fx, fy, cx, cy, size [w, h], distortion [k1, k2, p1, p2, k3] or fewer).
void ReadCameraBlock(const YAML::Node& node, const std::string& path, Manifest* m);
void FormatCameraBlock(const Manifest& m, std::ostream& os);

}  // namespace handeye::io::internal
