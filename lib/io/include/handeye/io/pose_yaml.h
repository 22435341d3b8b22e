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

// Longest theta-u vector read: pi (ViSP writes the angle in [0, pi]), with room for the rounding
// of a file written with few digits.
constexpr double kMaxRotationVectorNormRad = 3.14159265358979323846 + 1e-6;

// Accepts the block form above, a flow list `data: [tx, ty, tz, tux, tuy, tuz]`, and rows: 1 /
// cols: 6. rows/cols are optional but, when present, must multiply to 6. Every number must be
// finite, and |theta-u| at most kMaxRotationVectorNormRad (a longer one is most often degrees
// written as radians). IoError (naming `path` and `sample_id`) otherwise.
Pose ReadVispPoseYaml(const std::string& path, const std::string& sample_id = "");
// The six numbers of the same file as written (tx ty tz tux tuy tuz), checked as above except for
// the length of theta-u: a dataset.yaml may say they are degrees (the dataset checks them with
// its reading, plausibility.h).
std::vector<double> ReadVispPoseValues(const std::string& path, const std::string& sample_id = "");
// IoError naming `path` when |(x, y, z)| > kMaxRotationVectorNormRad.
void CheckThetaU(double x, double y, double z, const std::string& path, const std::string& sample_id = "");

// The exact layout vpArray2D<double>::saveYAML writes for a vpPoseVector ("rows: 6\ncols: 1\ndata:
// \n  - [v]\n" x 6), but with every number at full (round-trip) precision instead of ViSP's 6
// significant digits. vpPoseVector::loadYAML reads it back exactly.
std::string FormatVispPoseYaml(const Pose& pose);
void WriteVispPoseYaml(const std::string& path, const Pose& pose);  // atomic

}  // namespace handeye::io
