#include "handeye/evaluation/point_accuracy.h"

#include <algorithm>

#include "handeye/evaluation/crossval.h"

namespace handeye::evaluation {

std::map<int, Eigen::Vector3d> TruePointsOf(const io::Dataset& dataset, bool point_files,
                                            std::string* source) {
  std::map<int, Eigen::Vector3d> points;
  source->clear();
  if (!dataset.truth) return points;
  if (!dataset.truth->points_in_base.empty()) {
    for (const auto& p : dataset.truth->points_in_base) points[p.id] = p.position_m;
    *source = "truth.yaml points_in_base";
  } else if (dataset.Target() && !point_files) {
    const Pose& mount = dataset.setup == Setup::kEyeInHand ? dataset.truth->base_from_target
                                                           : dataset.truth->flange_from_target;
    const auto corners = dataset.Target()->PointsInTarget();
    for (std::size_t k = 0; k < corners.size(); ++k) points[static_cast<int>(k)] = mount * corners[k];
    *source = dataset.Target()->type == TargetType::kChessboard ? "truth.yaml target pose and the board corners"
                                                              : "truth.yaml target pose and the target points";
  }
  return points;
}

PointAccuracy PointAccuracyOf(const std::vector<FixedPointSample>& test,
                              const std::map<int, Eigen::Vector3d>& true_points, int point_id,
                              const Pose& x, Setup setup) {
  PointAccuracy a;
  a.point_id = point_id;
  const auto ref = true_points.find(point_id);
  if (ref != true_points.end()) a.true_p_in_world_m = ref->second;
  double all_sum = 0.0;
  for (const FixedPointSample& s : test) {
    for (const PointObservation& p : s.points) {
      const auto t = true_points.find(p.point_id);
      if (t == true_points.end()) continue;
      const Eigen::Vector3d pred = PredictInWorld(s, p.p_in_cam, x, setup);
      const double dist = (pred - t->second).norm();
      all_sum += dist;
      ++a.all_points_count;
      if (p.point_id == point_id) a.samples.push_back({s.id, pred, dist});
    }
  }
  if (a.all_points_count > 0) a.all_points_mean_distance_m = all_sum / a.all_points_count;
  const double n = static_cast<double>(a.samples.size());
  if (a.samples.empty()) return a;
  Eigen::Vector3d lo = a.samples.front().p_in_world_m, hi = lo;
  for (const PointPrediction& p : a.samples) {
    a.mean_distance_m += p.distance_m / n;
    a.max_distance_m = std::max(a.max_distance_m, p.distance_m);
    a.mean_m += p.p_in_world_m / n;
    lo = lo.cwiseMin(p.p_in_world_m);
    hi = hi.cwiseMax(p.p_in_world_m);
  }
  a.range_m = hi - lo;
  if (a.samples.size() > 1) {
    Eigen::Vector3d sd = Eigen::Vector3d::Zero();
    for (const PointPrediction& p : a.samples) {
      a.variance_m2 += (p.distance_m - a.mean_distance_m) * (p.distance_m - a.mean_distance_m) / (n - 1.0);
      sd += (p.p_in_world_m - a.mean_m).cwiseAbs2() / (n - 1.0);
    }
    a.std_m = sd.cwiseSqrt();
  }
  return a;
}

}  // namespace handeye::evaluation
