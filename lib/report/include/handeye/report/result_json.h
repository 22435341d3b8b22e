// result.json: the machine-readable record of one method's run (docs/FORMATS.md#result-json).
// One source of truth: the summary table and later reports read these same fields.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "handeye/evaluation/metrics.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/solvers/types.h"

namespace handeye::report {

struct RunContext {
  std::string dataset_dir;
  std::string tool_version;
  std::vector<RejectedSample> dropped_before_solving;  // e.g. failed detections, by id
  std::optional<io::Truth> truth;
};

// Pose as {"matrix": 4x4 row-major (metres), "translation_m": [...], "quaternion_xyzw": [...],
// "rotation_vector_rad": [...]}.
nlohmann::json PoseToJson(const Pose& pose);
// Every screening iteration (seed 000 Fig. 6 is drawn from it): per sample P_B, Z-scores or the
// test statistic with its threshold, whether it was in the fit; removed ids and why; and, when
// closed-loop tested single observations, their threshold, how many, and those removed and
// re-admitted.
nlohmann::json ScreeningToJson(const std::vector<ScreeningIteration>& iterations);
// Observations (sample id, point id) with their deletion chi-square, dof, threshold, robust z and,
// for a removal, the reason.
nlohmann::json ScreenedPointsToJson(const std::vector<ScreenedPoint>& points);
// The camera mount's 1-sigma (degrees, millimetres, per axis) and 6x6 covariance when available;
// {"available": false, "message": ...} otherwise.
nlohmann::json UncertaintyToJson(const MountUncertainty& uncertainty);
nlohmann::json ResultToJson(const HandEyeResult& result, const RunContext& context);
// The options a reprojection run used (docs/METHOD_REPROJECTION.md), in the units of the command
// line: robust loss and scale [px], intrinsics refinement, the robot pose noise model (on/off,
// model, frame, known 1-sigma per axis in degrees and millimetres, 0 = estimated), settle
// fraction and the iteration limits. `handeye calibrate` and `handeye compare` (RunToJson,
// MonteCarloToJson) write it as "reprojection_options".
nlohmann::json ReprojectionOptionsToJson(const ReprojectionOptions& options);

}  // namespace handeye::report
