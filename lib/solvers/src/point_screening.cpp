#include "point_screening.h"

#include <algorithm>
#include <limits>

#include "handeye/solvers/statistics.h"

namespace handeye::point_problem {

double PointLevel::RobustZ(std::size_t i, std::size_t j) const {
  const double v = stat[i][j];
  return robust_sigma[i] > 0.0
             ? (v - median[i]) / robust_sigma[i]
             : (v > median[i] ? std::numeric_limits<double>::infinity() : 0.0);
}

bool PointLevel::Outlying(std::size_t i, std::size_t j, double robust_z) const {
  return Tested(i, j) && stat[i][j] > threshold && (robust_z <= 0.0 || RobustZ(i, j) > robust_z);
}

void PointLevel::Summarise(const std::vector<std::vector<bool>>& point_in) {
  median.assign(stat.size(), 0.0);
  robust_sigma.assign(stat.size(), 0.0);
  std::vector<double> in_fit;
  for (std::size_t i = 0; i < stat.size(); ++i) {
    in_fit.clear();
    for (std::size_t j = 0; j < stat[i].size(); ++j)
      if (point_in[i][j] && stat[i][j] >= 0.0) in_fit.push_back(stat[i][j]);
    if (in_fit.empty()) continue;
    median[i] = Median(in_fit);
    robust_sigma[i] = RobustSigma(in_fit, median[i]);
  }
}

double PointThreshold(double false_alarm, std::size_t observations) {
  return ChiSquareQuantile(3, false_alarm / static_cast<double>(std::max<std::size_t>(1, observations)));
}

std::vector<std::size_t> FlaggedPoints(const PointLevel& level, std::size_t i,
                                       const std::vector<bool>& point_in, double robust_z) {
  const std::size_t m = point_in.size();
  std::size_t out = 0;
  for (bool in : point_in) out += in ? 0 : 1;
  std::vector<std::pair<double, std::size_t>> outlying;
  for (std::size_t j = 0; j < m; ++j)
    if (point_in[j] && level.Outlying(i, j, robust_z)) outlying.push_back({level.stat[i][j], j});
  std::sort(outlying.rbegin(), outlying.rend());
  std::vector<std::size_t> flagged;
  for (const auto& [stat, j] : outlying) {
    if (2 * (out + flagged.size() + 1) >= m) break;
    flagged.push_back(j);
  }
  return flagged;
}

PointChanges DecidePoints(const PointLevel& level, const std::vector<FixedPointSample>& samples,
                          const std::vector<bool>& sample_in,
                          const std::vector<std::vector<bool>>& point_in, bool allow_removal,
                          double robust_z) {
  PointChanges c;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!sample_in[i]) continue;
    for (std::size_t j = 0; j < samples[i].points.size(); ++j)
      if (!point_in[i][j] && level.Tested(i, j) && !level.Outlying(i, j, robust_z))
        c.readmitted.push_back({i, j});
    if (!allow_removal) continue;
    for (std::size_t j : FlaggedPoints(level, i, point_in[i], robust_z)) c.removed.push_back({i, j});
  }
  return c;
}

}  // namespace handeye::point_problem
