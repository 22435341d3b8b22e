// The short human summary `handeye calibrate` prints: one row per method.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handeye/io/truth.h"
#include "handeye/solvers/types.h"

namespace handeye::report {

// Columns: method, status, camera-mount translation (mm) and rotation vector (deg), target spread
// in the world frame (mean/max mm), error against truth when given, time. Failed methods show
// their message. The 1-sigma of methods that report an uncertainty, the warnings, and the samples
// and single observations each screening removed follow the table.
std::string FormatSummaryTable(const std::vector<HandEyeResult>& results,
                               const std::optional<io::Truth>& truth);

}  // namespace handeye::report
