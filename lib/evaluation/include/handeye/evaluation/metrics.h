// Metrics of a hand-eye result: against ground truth (simulated data) and without it (real data:
// the spread of the target in the base frame, DESIGN.md section 7).
#pragma once

#include <optional>

#include "handeye/io/truth.h"
#include "handeye/solvers/types.h"

namespace handeye::evaluation {

struct TruthError {
  double rotation_deg = 0.0;    // geodesic angle between estimated and true camera mount
  double translation_m = 0.0;   // distance between their translations
};
// Error of the camera mount (flange_from_cam or base_from_cam, by the result's setup).
TruthError CompareToTruth(const HandEyeResult& result, const io::Truth& truth);

// Spread of the target pose predicted by each accepted sample around the consensus
// (from the common residuals): the ground-truth-free consistency of a calibration.
struct TargetSpread {
  int samples = 0;
  double mean_translation_m = 0.0, max_translation_m = 0.0, rms_translation_m = 0.0;
  double mean_rotation_deg = 0.0, max_rotation_deg = 0.0;
};
TargetSpread SpreadOf(const HandEyeResult& result);

}  // namespace handeye::evaluation
