// Roles of the poses of a seed 002 grid plan (Jia et al., docs/METHOD_JIA2024.md). A plain data
// type in geometry so that sim (the plan generator) and io can produce it and the solvers consume
// it without depending on each other.
#pragma once

#include <string>

namespace handeye {

// Samples of one translation group share their orientation (pure flange translations); samples
// of one rotation group are rotations about one point (the flange origin in the paper's plan);
// compensation samples turn about the camera centre of a first estimate (seed 002 section 1.3).
// The first sample of a group is its reference.
enum class GridRole { kTranslation, kRotation, kCompensation };
const char* ToString(GridRole role);
// "translation" | "rotation" | "compensation"; false for anything else.
bool ParseGridRole(const std::string& text, GridRole* role);

// One sample may carry several labels with different roles (the start pose is the reference of
// the grid and of the rotations).
struct GridLabel {
  std::string id;
  GridRole role = GridRole::kTranslation;
  int group = 0;  // groups of one role are told apart by this number
};

}  // namespace handeye
