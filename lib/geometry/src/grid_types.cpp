#include "handeye/geometry/grid_types.h"

namespace handeye {

const char* ToString(GridRole role) {
  switch (role) {
    case GridRole::kTranslation: return "translation";
    case GridRole::kRotation: return "rotation";
    case GridRole::kCompensation: return "compensation";
  }
  return "?";
}

bool ParseGridRole(const std::string& text, GridRole* role) {
  for (GridRole r : {GridRole::kTranslation, GridRole::kRotation, GridRole::kCompensation})
    if (text == ToString(r)) {
      *role = r;
      return true;
    }
  return false;
}

}  // namespace handeye
