#include "handeye/evaluation/convention_input.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <map>

namespace handeye::evaluation {

ConventionCheckInput CheckInputFromTargets(const io::Dataset& dataset, const Observations& target) {
  ConventionCheckInput in;
  in.setup = dataset.setup;
  in.declared = dataset.robot_reading;
  in.target_source = target.target_source;
  in.target_direction_known = target.target_source.rfind("images", 0) == 0;  // "images", "images, Harris corners"
  std::map<std::string, const PoseSample*> by_id;
  for (const PoseSample& s : target.samples) by_id[s.id] = &s;
  for (const io::DatasetSample& s : dataset.samples) {
    CheckSample c;
    c.id = s.id;
    c.robot_values = s.robot_values;
    if (const auto it = by_id.find(s.id); it != by_id.end()) c.cam_from_target = it->second->cam_from_target;
    in.samples.push_back(std::move(c));
  }
  return in;
}

ConventionCheckInput CheckInputFromPoints(const io::Dataset& dataset, const FixedPointObservations& points,
                                          std::string* why_not) {
  ConventionCheckInput in;
  in.setup = dataset.setup;
  in.declared = dataset.robot_reading;
  in.target_source = "the point sets (rigid alignment to a reference sample)";
  in.target_direction_known = true;
  const FixedPointSample* ref = nullptr;
  for (const FixedPointSample& s : points.samples)
    if (!ref || s.points.size() > ref->points.size()) ref = &s;
  // The target frame: the reference sample's camera frame moved to the centroid of its points, so
  // that the fit's target spread is measured where the points are, not half a metre away.
  std::map<int, Eigen::Vector3d> ref_points;
  if (ref) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const PointObservation& p : ref->points) centroid += p.p_in_cam;
    centroid /= static_cast<double>(ref->points.size());
    for (const PointObservation& p : ref->points) ref_points[p.point_id] = p.p_in_cam - centroid;
  }
  std::map<std::string, const FixedPointSample*> by_id;
  for (const FixedPointSample& s : points.samples) by_id[s.id] = &s;
  int aligned = 0;
  for (const io::DatasetSample& s : dataset.samples) {
    CheckSample c;
    c.id = s.id;
    c.robot_values = s.robot_values;
    const auto it = by_id.find(s.id);
    if (it != by_id.end()) {
      std::vector<Eigen::Vector3d> src, dst;
      for (const PointObservation& p : it->second->points) {
        const auto r = ref_points.find(p.point_id);
        if (r == ref_points.end()) continue;
        src.push_back(r->second);
        dst.push_back(p.p_in_cam);
      }
      if (src.size() >= 3) {
        Eigen::Matrix3Xd a(3, src.size()), b(3, dst.size());
        for (std::size_t k = 0; k < src.size(); ++k) {
          a.col(static_cast<Eigen::Index>(k)) = src[k];
          b.col(static_cast<Eigen::Index>(k)) = dst[k];
        }
        const Eigen::Matrix3Xd centred = a.colwise() - a.rowwise().mean();
        const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
        // Collinear points leave the rotation about their line free.
        if (svd.singularValues()[1] > 1e-3 * svd.singularValues()[0]) {
          const Eigen::Matrix4d t = Eigen::umeyama(a, b, false);
          c.cam_from_target = MakePose(t.topLeftCorner<3, 3>(), t.topRightCorner<3, 1>());
          ++aligned;
        }
      }
    }
    in.samples.push_back(std::move(c));
  }
  if (aligned < 3 && why_not) {
    *why_not = "only " + std::to_string(aligned) +
               " samples share 3 or more non-collinear point ids with the reference sample: the camera motion cannot be "
               "rebuilt from the points, so the robot pose conventions cannot be checked on this dataset";
  }
  return in;
}

}  // namespace handeye::evaluation
