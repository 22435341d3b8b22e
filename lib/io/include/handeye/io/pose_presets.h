// Controller presets for the robot_poses: block of dataset.yaml (docs/BRING_YOUR_OWN_ROBOT.md):
// the representation, value order, units and direction of a pose as the controller exports it,
// each with the source of the convention. A preset only sets defaults; every key of the block
// overrides it (e.g. `preset: kuka` with `translation_unit: m`).
#pragma once

#include <string>
#include <vector>

#include "handeye/geometry/pose_reading.h"

namespace handeye::io {

struct PosePreset {
  std::string name;        // "kuka"
  std::string controller;  // "KUKA KRL (E6POS / FRAME)"
  PoseReading reading;     // base_from_flange as exported, not inverted
  std::string values;      // the exported values in order: "X Y Z A B C"
  std::string matrix;      // the rotation they stand for: "R = Rz(A) Ry(B) Rx(C)"
  std::string source;      // where the convention is documented
};

// Every preset, in the order of the docs.
const std::vector<PosePreset>& PosePresets();
// nullptr for an unknown name (case-insensitive; "motoman" = "yaskawa", "ros-tf" = "ros").
const PosePreset* FindPosePreset(const std::string& name);
// "kuka, abb, fanuc, ..." for messages.
std::string PosePresetNames();

}  // namespace handeye::io
