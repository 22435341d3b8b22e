// The planner's model from a method's result (planner.h: ReprojectionPlanModel, FixedPointPlanModel).
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "handeye/evaluation/planner.h"
#include "handeye/solvers/validate.h"

namespace handeye::evaluation {
namespace {

std::set<std::string> UsedIds(const HandEyeResult& r) {
  std::set<std::string> ids;
  for (const SampleResidual& s : r.residuals) ids.insert(s.id);
  return ids;
}

void RequireUsable(const HandEyeResult& r) {
  if (!r.usable()) throw std::invalid_argument(r.method + " has no usable result: " + r.message);
  if (!r.uncertainty.available)
    throw std::invalid_argument(r.method + " reports no uncertainty (" + r.uncertainty.message +
                                "): the plan needs the method's noise levels");
}

}  // namespace

PlanModel ReprojectionPlanModel(const HandEyeResult& result, const CornerDataset& data,
                                const ReprojectionOptions& options, std::vector<PlanStation>* stations) {
  RequireUsable(result);
  PlanModel m;
  m.kind = PlanModel::Kind::kReprojection;
  m.method = result.method;
  m.setup = result.setup;
  m.hand_from_cam = result.camera_mount();
  m.world_from_target = result.target_mount();
  m.camera = data.camera;
  m.points_in_target = data.points_in_target;
  m.pixel_sigma_px = result.uncertainty.noise_sigma;
  m.robot_noise_frame = options.robot_noise_frame;
  if (options.robot_noise) {
    // The robot's per-axis levels the method estimated (or was given).
    if (!result.reprojection.has_value() || !result.reprojection->robot_noise)
      throw std::invalid_argument(result.method + ": the result carries no robot noise levels (" +
                                  result.uncertainty.message + ")");
    m.robot_rotation_sigma_rad = result.reprojection->robot_rotation_sigma_rad;
    m.robot_translation_sigma_m = result.reprojection->robot_translation_sigma_m;
  }
  const std::set<std::string> used = UsedIds(result);
  stations->clear();
  for (const CornerSample& s : data.samples)
    if (used.count(s.id)) stations->push_back({s.base_from_flange, {}});
  return m;
}

PlanModel FixedPointPlanModel(const HandEyeResult& result, const std::vector<FixedPointSample>& samples,
                              const SolverOptions& options, const std::optional<CameraIntrinsics>& camera,
                              std::vector<PlanStation>* stations) {
  RequireUsable(result);
  PlanModel m;
  m.kind = PlanModel::Kind::kFixedPoints;
  m.method = result.method;
  m.setup = result.setup;
  m.hand_from_cam = result.camera_mount();
  if (camera) m.camera = *camera;
  m.point_noise = *options.fixed_point;
  const FixedPointDiagnostics& d = *result.fixed_point;
  if (d.noise_levels.estimated && d.weighting.weighting == NoiseWeighting::kFitted) {
    m.point_noise.depth_sigma_at_1m_m = d.noise_levels.depth_sigma_at_1m_m;
    m.point_noise.pixel_sigma_px = d.noise_levels.pixel_sigma_px;
    m.point_noise.sigma_floor_m = std::max(d.noise_levels.isotropic_sigma_m, m.point_noise.sigma_floor_m);
  } else if (d.noise_levels.estimated && d.weighting.weighting == NoiseWeighting::kIsotropic) {
    m.point_noise.depth_sigma_at_1m_m = 0.0;
    m.point_noise.pixel_sigma_px = 0.0;
    m.point_noise.sigma_floor_m = 1e-3;
  } else if (result.method != "closed-loop") {
    // yang2025 and method-b weigh every point equally (eq. 25).
    m.point_noise.depth_sigma_at_1m_m = 0.0;
    m.point_noise.pixel_sigma_px = 0.0;
    m.point_noise.sigma_floor_m = 1e-3;
  }
  // Every point id at the mean of its predictions over the samples used.
  const std::set<std::string> used = UsedIds(result);
  std::map<int, std::pair<Eigen::Vector3d, int>> sum;
  stations->clear();
  for (const FixedPointSample& s : samples) {
    if (!used.count(s.id)) continue;
    PlanStation station{s.base_from_flange, {}};
    const Pose world_from_cam = WorldFromHand(s, result.setup) * m.hand_from_cam;
    for (const PointObservation& p : s.points) {
      auto& [total, count] = sum.try_emplace(p.point_id, Eigen::Vector3d::Zero(), 0).first->second;
      total += world_from_cam * p.p_in_cam;
      ++count;
      station.point_ids.push_back(p.point_id);
    }
    stations->push_back(station);
  }
  for (const auto& [id, tc] : sum) m.points_in_world.push_back({id, tc.first / static_cast<double>(tc.second)});
  // The scale that makes the model's 1-sigma at the samples used the method's.
  m.noise_scale = 1.0;
  const PlanSigma unit = PredictedSigma(m, *stations);
  if (unit.observable && unit.rotation_deg > 0 && unit.translation_m > 0) {
    m.noise_scale = std::sqrt((result.uncertainty.rotation_sigma_deg / unit.rotation_deg) *
                              (result.uncertainty.translation_sigma_m / unit.translation_m));
  }
  if (!(m.noise_scale > 0.0) || !std::isfinite(m.noise_scale)) m.noise_scale = 1.0;
  return m;
}

}  // namespace handeye::evaluation
