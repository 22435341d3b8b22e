// Closed-loop's screening of single observations (docs/METHOD_YANG2025.md section 3): one point
// of one sample, as the point-level test judged it. Held by ScreeningIteration (what changed in an
// iteration) and HandEyeResult (the observations left out of the final fit).
#pragma once

#include <string>

namespace handeye {

struct ScreenedPoint {
  std::string sample_id;
  int point_id = 0;
  // The deletion chi-square of the observation (3 dof): against the fit without it when it was in
  // the fit, against the fit when it was not.
  double statistic = 0.0;
  // The chi-square(3) quantile at FixedPointOptions::outlier_false_alarm divided by the number of
  // observations (Bonferroni).
  double threshold = 0.0;
  // The statistic's robust z among the points of its sample in the fit (median, 1.4826 MAD),
  // compared with FixedPointOptions::point_robust_z.
  double robust_z = 0.0;
  std::string reason;  // why it was removed (empty for a re-admission)
};

}  // namespace handeye
