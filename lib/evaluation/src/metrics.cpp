#include "handeye/evaluation/metrics.h"

#include <algorithm>
#include <cmath>

namespace handeye::evaluation {

TruthError CompareToTruth(const HandEyeResult& result, const io::Truth& truth) {
  const Pose& expected =
      result.setup == Setup::kEyeInHand ? truth.flange_from_cam : truth.base_from_cam;
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  return {RotationDistanceRad(result.camera_mount(), expected) * kDegPerRad,
          TranslationDistanceM(result.camera_mount(), expected)};
}

TargetSpread SpreadOf(const HandEyeResult& result) {
  TargetSpread s;
  s.samples = static_cast<int>(result.residuals.size());
  if (s.samples == 0) return s;
  double sum_sq = 0.0;
  for (const SampleResidual& r : result.residuals) {
    s.mean_translation_m += r.translation_m;
    s.max_translation_m = std::max(s.max_translation_m, r.translation_m);
    sum_sq += r.translation_m * r.translation_m;
    s.mean_rotation_deg += r.rotation_deg;
    s.max_rotation_deg = std::max(s.max_rotation_deg, r.rotation_deg);
  }
  s.mean_translation_m /= s.samples;
  s.mean_rotation_deg /= s.samples;
  s.rms_translation_m = std::sqrt(sum_sq / s.samples);
  return s;
}

}  // namespace handeye::evaluation
