// Unit plausibility of a loaded dataset (docs/reliability.md, "Units"). A file in millimetres
// declared as metres (or the reverse) parses fine and calibrates to nonsense, so LoadDataset checks
// the magnitudes it read against what a robot cell can be, and says which file and which unit
// would fit. Points already get the same check per sample (points.h, CheckPointDistances).
#pragma once

#include <string>

#include "handeye/io/dataset.h"

namespace handeye::io {

// Robot flange positions |t| of base_from_flange, metres. An arm's flange is 5 cm to 3 m from its
// base (a desktop arm reaches ~0.3 m, a large industrial arm ~3 m). The median over the samples
// is checked: outside [kMinFlangeDistanceM, kMaxFlangeDistanceM] is a note; above
// kMaxFlangeDistanceErrorM (a 0.3-1.5 m workspace in mm reads 300-1500 "m") or, for a file
// declared in mm, below kMinFlangeDistanceErrorM (0.3-1.5 m in m read as mm is 0.3-1.5 mm) is an
// error.
constexpr double kMinFlangeDistanceM = 0.05;
constexpr double kMaxFlangeDistanceM = 3.0;
constexpr double kMaxFlangeDistanceErrorM = 20.0;
constexpr double kMinFlangeDistanceErrorM = 0.002;

// Every sample is checked too, so that one sample in another unit is named by its file and id:
// a flange farther than kMaxFlangeDistanceErrorM is an error; so is one more than
// kMaxSampleOutlierRatio times the median (and beyond kMaxFlangeDistanceM), or less than
// 1/kMaxSampleOutlierRatio of it (and within kMinFlangeDistanceErrorM of the base), when the
// median itself is plausible.
constexpr double kMaxSampleOutlierRatio = 100.0;

// Camera-to-target distances |t| of cam_from_target, metres: a chessboard is seen from 5 cm to a
// few metres. Median outside [0.05, 5] m is a note; above 50 m an error (mm read as m), for the
// median and for every sample. A target behind the camera (z <= 0 in cam_from_target: the file
// holds target_from_cam, or a sign is wrong) is an error naming the sample.
constexpr double kMinTargetDistanceM = 0.05;
constexpr double kMaxTargetDistanceM = 5.0;
constexpr double kMaxTargetDistanceErrorM = 50.0;

// Chessboard inner corners per side: more than kMaxBoardSide is an error (no printed board has
// them, and the corner arrays of cols x rows would not fit in memory).
constexpr int kMaxBoardSide = 500;

// Chessboard squares: printed boards have squares of 2 mm to 20 cm. Above 0.5 m ("26.2" given for
// 26.2 mm) or below 0.5 mm ("0.0262" given in mm) is an error.
constexpr double kMaxSquareErrorM = 0.5;
constexpr double kMinSquareErrorM = 0.0005;

// Checks `ds` (robot translations already converted with `robot_scale_to_m`, the declared unit:
// 1 for m, 1e-3 for mm; `robot_unit_source` says where the unit was declared, e.g.
// "dataset.yaml robot_poses.translation_unit" or "the layout's default"). Adds notes to ds->notes
// for implausible but possible values; throws IoError naming the file (the pose file of the median
// sample, or the dataset folder and the source of the square size) and the unit that would fit.
void CheckUnitPlausibility(Dataset* ds, double robot_scale_to_m, const std::string& robot_unit_source);

}  // namespace handeye::io
