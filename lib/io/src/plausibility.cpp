#include "handeye/io/plausibility.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "handeye/io/error.h"

namespace handeye::io {
namespace {

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// The file of a pose source "dir/RobotPosesVec.txt row 3" -> "dir/RobotPosesVec.txt".
std::string FileOf(const std::string& source) {
  const auto row = source.rfind(" row ");
  return row == std::string::npos ? source : source.substr(0, row);
}

struct Median {
  double value = 0.0;
  std::size_t index = 0;  // the sample at the median
};

Median MedianOf(std::vector<std::pair<double, std::size_t>> v) {
  std::sort(v.begin(), v.end());
  const auto& m = v[v.size() / 2];
  return {m.first, m.second};
}

// A sample's robot position against the bound and against the other samples (`median`, metres).
void CheckFlangeSample(const DatasetSample& s, double median, const std::string& unit, const std::string& unit_source) {
  const double d = s.base_from_flange.translation().stableNorm();
  const std::string what = "robot flange position |t| = " + Fmt(d) + " m, read as " + unit + " (" + unit_source + ")";
  if (d > kMaxFlangeDistanceErrorM)
    throw IoError(FileOf(s.pose_source), s.id,
                  what + ": a robot flange is 5 cm to 3 m from its base, and more than " + Fmt(kMaxFlangeDistanceErrorM) +
                      " m is no robot arm; the median of the samples is " + Fmt(median) + " m. Is this sample in another unit?");
  if (median >= kMinFlangeDistanceM && d > kMaxSampleOutlierRatio * median && d > kMaxFlangeDistanceM)
    throw IoError(FileOf(s.pose_source), s.id,
                  what + ": " + Fmt(d / median) + " times the median of the samples (" + Fmt(median) +
                      " m). Is this sample in another unit?");
  if (median >= kMinFlangeDistanceM && d < median / kMaxSampleOutlierRatio && d < kMinFlangeDistanceErrorM)
    throw IoError(FileOf(s.pose_source), s.id,
                  what + ": within " + Fmt(1000 * kMinFlangeDistanceErrorM) + " mm of the base while the median of the samples is " +
                      Fmt(median) + " m. Is this sample in metres among millimetres?");
}

// A sample's target pose: in front of the camera, within the bound.
void CheckTargetSample(const DatasetSample& s, const std::string& dir) {
  const Pose& t = *s.cam_from_target;
  const std::string file = s.target_source.empty() ? dir + " (pose_cPo files)" : s.target_source;
  const double d = t.translation().stableNorm();
  if (d > kMaxTargetDistanceErrorM)
    throw IoError(file, s.id, "camera-to-target distance |t| = " + Fmt(d) + " m: a camera sees its target from 5 cm to a few metres, and more than " +
                                  Fmt(kMaxTargetDistanceErrorM) + " m is no calibration view. Is this file in millimetres (pose_cPo files are metres)?");
  if (!(t.translation().z() > 0.0))
    throw IoError(file, s.id, "the target is behind the camera (z = " + Fmt(t.translation().z()) +
                                  " m in cam_from_target): a camera sees only what is in front of it. Is the file target_from_cam, the inverse?");
}

// The rotation values of one sample under `reading`: a rotation vector longer than a half turn
// or an Euler angle beyond a full turn is not in the unit the reading says (degrees read as radians).
void CheckAngles(const PoseReading& reading, const std::vector<double>& v, const std::string& file, const std::string& id,
                 const std::string& what) {
  if (v.size() != reading.ValueCount()) return;
  const std::size_t r = reading.value_order == ValueOrder::kTranslationFirst ? 3 : 0;
  const double half_turn = reading.angles_deg ? 180.0 : M_PI;
  const char* unit = reading.angles_deg ? " deg" : " rad";
  std::ostringstream os;
  if (reading.format == RotationFormat::kRotationVector) {
    const double angle = Eigen::Vector3d(v[r], v[r + 1], v[r + 2]).stableNorm();
    if (angle <= half_turn * (1 + 1e-6)) return;
    os << what << " rotation vector (" << v[r] << ", " << v[r + 1] << ", " << v[r + 2] << ") has length " << angle << unit
       << ", more than a half turn (" << half_turn << unit << "): a rotation vector's angle is at most that";
    if (!reading.angles_deg) os << ". If these are degrees, the angle is " << angle * M_PI / 180.0 << " rad: write radians or declare degrees in dataset.yaml";
  } else if (reading.format == RotationFormat::kEuler) {
    for (std::size_t k = r; k < r + 3; ++k) {
      if (std::abs(v[k]) <= 2 * half_turn * (1 + 1e-6)) continue;
      os << what << " Euler angle " << v[k] << unit << " is beyond a full turn";
      if (!reading.angles_deg) os << ": are the angles degrees? Declare them in dataset.yaml";
      break;
    }
    if (os.str().empty()) return;
  } else {
    return;
  }
  throw IoError(file, id, os.str() + " (read as " + reading.Describe() + ")");
}

}  // namespace

void CheckUnitPlausibility(Dataset* ds, double robot_scale_to_m, const std::string& robot_unit_source) {
  const std::string unit = robot_scale_to_m == 1.0 ? "m" : "mm";
  for (const DatasetSample& s : ds->samples) {
    CheckAngles(ds->robot_reading, s.robot_values, FileOf(s.pose_source), s.id, "robot pose:");
    if (s.cam_from_target) CheckAngles(ds->target_reading, s.target_values, s.target_source, s.id, "target pose:");
  }
  if (!ds->samples.empty()) {
    std::vector<std::pair<double, std::size_t>> d;
    for (std::size_t i = 0; i < ds->samples.size(); ++i)
      d.push_back({ds->samples[i].base_from_flange.translation().stableNorm(), i});
    const Median m = MedianOf(d);
    const DatasetSample& s = ds->samples[m.index];
    const std::string file = FileOf(s.pose_source);
    const std::string what = "robot flange positions: median |t| = " + Fmt(m.value) + " m over " +
                             std::to_string(d.size()) + " samples (sample " + s.id + " at the median), " +
                             "read as " + unit + " (" + robot_unit_source + ")";
    if (m.value > kMaxFlangeDistanceErrorM) {
      throw IoError(file, "", what + "; a robot flange is 5 cm to 3 m from its base: the file looks like " +
                                  (unit == "m" ? "millimetres" : "a smaller unit than mm") +
                                  ". Declare robot_poses: {translation_unit: mm} in dataset.yaml");
    }
    if (unit == "mm" && m.value < kMinFlangeDistanceErrorM) {
      throw IoError(file, "", what + "; a robot flange is 5 cm to 3 m from its base: the file looks like "
                                     "metres. Declare robot_poses: {translation_unit: m} in dataset.yaml");
    }
    if (m.value > kMaxFlangeDistanceM || m.value < kMinFlangeDistanceM) {
      ds->notes.push_back(file + ": " + what + ", outside the plausible 0.05-3 m of a robot arm: check the unit");
    }
    // Every sample, not just the median: one sample in another unit names itself.
    for (const DatasetSample& each : ds->samples) CheckFlangeSample(each, m.value, unit, robot_unit_source);
  }

  std::vector<std::pair<double, std::size_t>> targets;
  for (std::size_t i = 0; i < ds->samples.size(); ++i)
    if (ds->samples[i].cam_from_target) targets.push_back({ds->samples[i].cam_from_target->translation().stableNorm(), i});
  if (!targets.empty()) {
    const Median m = MedianOf(targets);
    const std::string what = "camera-to-target distances: median |t| = " + Fmt(m.value) + " m over " +
                             std::to_string(targets.size()) + " target pose files (sample " +
                             ds->samples[m.index].id + " at the median)";
    const std::string file = ds->dir + " (pose_cPo files)";
    if (m.value > kMaxTargetDistanceErrorM) {
      throw IoError(file, "", what + "; a camera sees its target from 5 cm to a few metres: the files look "
                                     "like millimetres (pose_cPo files are metres)");
    }
    if (m.value > kMaxTargetDistanceM || m.value < kMinTargetDistanceM) {
      ds->notes.push_back(file + ": " + what + ", outside the plausible 0.05-5 m: check the unit");
    }
    for (const DatasetSample& each : ds->samples)
      if (each.cam_from_target) CheckTargetSample(each, ds->dir);
  }

  if (ds->board && (ds->board->cols > kMaxBoardSide || ds->board->rows > kMaxBoardSide))
    throw IoError(ds->dir, "", "a board of " + std::to_string(ds->board->cols) + "x" + std::to_string(ds->board->rows) +
                                   " inner corners (from " + ds->board_source + "): more than " + std::to_string(kMaxBoardSide) +
                                   " a side is no printed board");
  if (ds->board && ds->board->square_m > 0.0) {
    const double q = ds->board->square_m;
    const std::string what = "board square size " + Fmt(q) + " m (from " + ds->board_source + ")";
    if (q > kMaxSquareErrorM) {
      throw IoError(ds->dir, "", what + " is larger than any printed board: it looks like mm given "
                                              "as m (write e.g. 26.2mm or 0.0262)");
    }
    if (q < kMinSquareErrorM) {
      throw IoError(ds->dir, "", what + " is smaller than any printed board: it looks like m given "
                                              "as mm");
    }
  }
}

}  // namespace handeye::io
