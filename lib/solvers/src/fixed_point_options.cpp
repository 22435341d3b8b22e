#include "handeye/solvers/fixed_point_options.h"

#include <cmath>
#include <sstream>

namespace handeye {

const char* ToString(ScreeningRule rule) {
  switch (rule) {
    case ScreeningRule::kZScore: return "z-score";
    case ScreeningRule::kChiSquare: return "chi-square";
  }
  return "unknown";
}

const char* ToString(NoiseWeighting weighting) {
  switch (weighting) {
    case NoiseWeighting::kConfigured: return "configured";
    case NoiseWeighting::kFitted: return "fitted";
    case NoiseWeighting::kIsotropic: return "isotropic";
  }
  return "unknown";
}

bool FixedPointOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(depth_sigma_at_1m_m >= 0.0) || !std::isfinite(depth_sigma_at_1m_m)) {
    os << "depth_sigma_at_1m_m must be finite and >= 0, got " << depth_sigma_at_1m_m;
  } else if (!(pixel_sigma_px >= 0.0) || !std::isfinite(pixel_sigma_px)) {
    os << "pixel_sigma_px must be finite and >= 0, got " << pixel_sigma_px;
  } else if (!(focal_px > 0.0) || !std::isfinite(focal_px)) {
    os << "focal_px must be finite and > 0, got " << focal_px;
  } else if (!(sigma_floor_m > 0.0) || !std::isfinite(sigma_floor_m)) {
    os << "sigma_floor_m must be finite and > 0, got " << sigma_floor_m;
  } else if (!(zscore_threshold > 0.0)) {
    os << "zscore_threshold must be > 0, got " << zscore_threshold;
  } else if (!(z_range_m >= 0.0)) {
    os << "z_range_m must be >= 0, got " << z_range_m;
  } else if (!(outlier_false_alarm > 0.0 && outlier_false_alarm < 0.5)) {
    os << "outlier_false_alarm must be in (0, 0.5), got " << outlier_false_alarm;
  } else if (!(sample_robust_z >= 0.0) || !std::isfinite(sample_robust_z)) {
    os << "sample_robust_z must be finite and >= 0 (0: the chi-square test alone), got "
       << sample_robust_z;
  } else if (!(point_robust_z >= 0.0) || !std::isfinite(point_robust_z)) {
    os << "point_robust_z must be finite and >= 0 (0: the chi-square test alone), got "
       << point_robust_z;
  } else if (!(noise_model_false_alarm > 0.0 && noise_model_false_alarm < 0.5)) {
    os << "noise_model_false_alarm must be in (0, 0.5), got " << noise_model_false_alarm;
  } else if (!(noise_weighting_z >= 0.0) || !std::isfinite(noise_weighting_z)) {
    os << "noise_weighting_z must be finite and >= 0, got " << noise_weighting_z;
  } else if (max_screening_iterations < 1) {
    os << "max_screening_iterations must be at least 1, got " << max_screening_iterations;
  } else if (max_lm_iterations < 1) {
    os << "max_lm_iterations must be at least 1, got " << max_lm_iterations;
  } else if (!(lm_step_tolerance > 0.0)) {
    os << "lm_step_tolerance must be > 0, got " << lm_step_tolerance;
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

}  // namespace handeye
