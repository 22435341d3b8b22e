// Closed-loop's point-level screening (internal to lib/solvers; docs/METHOD_YANG2025.md section
// 3): which observations of the samples in the fit are outlying by their own deletion chi-square,
// and what one screening iteration removes and re-admits at that level.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/types.h"

namespace handeye::point_problem {

// The point-level statistics of one iteration, by sample and by index in the sample's points:
// the deletion chi-square (3 dof; -1 not tested: the sample is out of the fit, or the point
// cannot be tested), and per sample the median and robust sigma (1.4826 MAD) of the statistics
// of its points in the fit.
struct PointLevel {
  std::vector<std::vector<double>> stat;
  std::vector<double> median, robust_sigma;
  double threshold = 0.0;  // chi-square(3) at outlier_false_alarm / observations
  int tested = 0;

  bool Tested(std::size_t i, std::size_t j) const { return stat[i][j] >= 0.0; }
  double RobustZ(std::size_t i, std::size_t j) const;
  // Above the threshold and, when robust_z > 0, more than robust_z robust sigmas above the median
  // of its sample's points.
  bool Outlying(std::size_t i, std::size_t j, double robust_z) const;
  // Fills median and robust_sigma from stat, over the points in the fit (point_in).
  void Summarise(const std::vector<std::vector<bool>>& point_in);
};

// The threshold of every observation: the chi-square(3) quantile at false_alarm / observations.
double PointThreshold(double false_alarm, std::size_t observations);

// The outlying points in the fit of sample i (indices in its points), worst first, at most as
// many as leave the sample more than half of its points (with those already removed).
std::vector<std::size_t> FlaggedPoints(const PointLevel& level, std::size_t i,
                                       const std::vector<bool>& point_in, double robust_z);

// What one iteration changes at the point level, as (sample, point index) pairs.
struct PointChanges {
  std::vector<std::pair<std::size_t, std::size_t>> removed, readmitted;
  bool empty() const { return removed.empty() && readmitted.empty(); }
};

// The point-level decisions of one iteration, for the samples in the fit (sample_in): with
// allow_removal, the flagged points of every sample are removed (FlaggedPoints: a sample keeps
// more than half of its points; when half or more of them disagree with the fit, the sample test
// decides, since an error of the sample's pose moves all its points); removed points that are no
// longer outlying are re-admitted. All at once: an observation's leverage on the fit is small
// (its point id's P_B rests on every sample that sees it), so a bad one barely moves the others'
// statistics, and a good one removed beside it comes back at the next iteration.
PointChanges DecidePoints(const PointLevel& level, const std::vector<FixedPointSample>& samples,
                          const std::vector<bool>& sample_in,
                          const std::vector<std::vector<bool>>& point_in, bool allow_removal,
                          double robust_z);

}  // namespace handeye::point_problem
