// ViSP vpPoseVector YAML files (pose_fPe_<i>.yaml, pose_cPo_<i>.yaml, <prefix>pose_rPe_<i>.yaml):
//
//   rows: 6
//   cols: 1
//   data:
//     - [tx]
//     - [ty]
//     - [tz]
//     - [tux]
//     - [tuy]
//     - [tuz]
//
// t in metres, theta-u (axis * angle) in radians. The file `aPb` holds a_from_b (ViSP aMb), the
// same convention as handeye::Pose, so nothing is inverted here.
#pragma once

#include <string>
#include <vector>

#include "handeye/geometry/pose.h"

namespace handeye::io {

// Accepts the block form above, a flow list `data: [tx, ty, tz, tux, tuy, tuz]`, and rows: 1 /
// cols: 6. rows/cols are optional but, when present, must multiply to 6. Every number must be
// finite. IoError (naming `path` and `sample_id`) otherwise.
Pose ReadVispPoseYaml(const std::string& path, const std::string& sample_id = "");
// The six numbers of the same file as written (tx ty tz tux tuy tuz), checked as above.
std::vector<double> ReadVispPoseValues(const std::string& path, const std::string& sample_id = "");

// The exact layout vpArray2D<double>::saveYAML writes for a vpPoseVector ("rows: 6\ncols: 1\ndata:
// \n  - [v]\n" x 6), but with every number at full (round-trip) precision instead of ViSP's 6
// significant digits. vpPoseVector::loadYAML reads it back exactly.
std::string FormatVispPoseYaml(const Pose& pose);
void WriteVispPoseYaml(const std::string& path, const Pose& pose);  // atomic

}  // namespace handeye::io
