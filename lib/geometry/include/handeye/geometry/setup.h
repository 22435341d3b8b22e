// Where the camera is mounted. Eye-to-hand is an input transformation (docs/FRAMES.md): the robot
// poses are inverted at the solver boundary, and the result is base_from_cam instead of
// flange_from_cam. The same variable never carries both meanings.
#pragma once

#include <optional>
#include <string>

namespace handeye {

enum class Setup { kEyeInHand, kEyeToHand };

const char* ToString(Setup setup);  // "eye-in-hand" / "eye-to-hand"
std::optional<Setup> ParseSetup(const std::string& name);

}  // namespace handeye
