#include "handeye/geometry/setup.h"

namespace handeye {

const char* ToString(Setup setup) {
  switch (setup) {
    case Setup::kEyeInHand: return "eye-in-hand";
    case Setup::kEyeToHand: return "eye-to-hand";
  }
  return "unknown";
}

std::optional<Setup> ParseSetup(const std::string& name) {
  if (name == "eye-in-hand") return Setup::kEyeInHand;
  if (name == "eye-to-hand") return Setup::kEyeToHand;
  return std::nullopt;
}

}  // namespace handeye
