#include "handeye/evaluation/planner.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "plan_information.h"
#include "plan_space.h"

namespace handeye::evaluation {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// The target's points in the world frame (eye-in-hand: base; eye-to-hand: flange).
std::vector<Eigen::Vector3d> TargetPointsInWorld(const PlanModel& m) {
  std::vector<Eigen::Vector3d> points;
  if (m.kind == PlanModel::Kind::kReprojection) {
    for (const Eigen::Vector3d& q : m.points_in_target) points.push_back(m.world_from_target * q);
  } else {
    for (const auto& [id, p] : m.points_in_world) points.push_back(p);
  }
  return points;
}

std::optional<CameraIntrinsics> ViewCamera(const PlanModel& m) {
  if (m.camera.width_px > 0 && m.camera.height_px > 0 && m.camera.fx_px > 0 && m.camera.fy_px > 0) return m.camera;
  return std::nullopt;
}

std::vector<plan::StationInfo> StationInfos(const plan::Information& info, const std::vector<PlanStation>& stations) {
  std::vector<plan::StationInfo> out;
  out.reserve(stations.size());
  for (const PlanStation& s : stations) out.push_back(info.Station(s.base_from_flange, s.point_ids));
  return out;
}

bool Meets(const PlanSigma& s, const PlanOptions& o) {
  return s.observable && s.rotation_deg <= o.tolerance_rotation_deg.value_or(1e300) &&
         s.translation_m <= o.tolerance_translation_m.value_or(1e300);
}

plan::GreedyWeights WeightsOf(const PlanOptions& o, const PlanSigma& now) {
  plan::GreedyWeights w;
  w.criterion = o.criterion;
  // A-optimal: each 1-sigma relative to the tolerance, else to the current value.
  const double sr = o.tolerance_rotation_deg ? *o.tolerance_rotation_deg / kDegPerRad
                    : now.observable          ? now.rotation_deg / kDegPerRad
                                              : 1.0;
  const double st = o.tolerance_translation_m ? *o.tolerance_translation_m : now.observable ? now.translation_m : 1.0;
  w.rotation = 1.0 / (sr * sr);
  w.translation = 1.0 / (st * st);
  return w;
}

// The local search around a chosen candidate (PlanOptions::refine).
struct Refinement {
  const plan::Information& info;
  const plan::PositionRegion& region;
  const plan::OrientationRange& range;
  const plan::ViewModel& view;
  const PlanModel& model;
  const PlanOptions& options;

  // The best of `start` and the checked poses tried near it, with its information in `station`.
  plan::Candidate Improve(const plan::Greedy& greedy, const plan::Candidate& start, plan::StationInfo* station,
                          std::mt19937_64& rng) const {
    plan::Candidate best = start;
    double best_score = greedy.Score(*station);
    for (int i = 0; i < options.refine; ++i) {
      // The step shrinks linearly to a tenth of its start over the tries.
      const double scale = 1.0 - 0.9 * i / std::max(options.refine, 1);
      const Pose t = plan::NearbyPose(best.base_from_flange, model.hand_from_cam, model.setup, view.centroid(),
                                      scale * options.refine_angle_deg / kDegPerRad, scale * 0.1 * view.extent_m(), rng);
      if (!region.Contains(t.translation()) || !range.Contains(t.linear())) continue;
      const plan::ViewCheck check = view.Check(plan::WorldFromCam(t, model.hand_from_cam, model.setup));
      if (!check.ok) continue;
      plan::StationInfo s = info.Station(t, {});
      const double score = greedy.Score(s);
      if (score < best_score) {
        best_score = score;
        best = {t, check};
        *station = std::move(s);
      }
    }
    return best;
  }
};

}  // namespace

const char* ToString(PlanOptions::Criterion c) {
  switch (c) {
    case PlanOptions::Criterion::kD: return "d-optimal";
    case PlanOptions::Criterion::kA: return "a-optimal";
    case PlanOptions::Criterion::kRandom: return "random";
  }
  return "unknown";
}

bool ParseCriterion(const std::string& name, PlanOptions::Criterion* c) {
  if (name == "d" || name == "d-optimal") *c = PlanOptions::Criterion::kD;
  else if (name == "a" || name == "a-optimal") *c = PlanOptions::Criterion::kA;
  else if (name == "random") *c = PlanOptions::Criterion::kRandom;
  else return false;
  return true;
}

std::string PlanModel::Describe() const {
  std::ostringstream os;
  if (kind == Kind::kReprojection) {
    os << method << "'s information: every target point's pixel (" << points_in_target.size() << " points, "
       << pixel_sigma_px << " px per coordinate)";
    if (robot_rotation_sigma_rad > 0.0 || robot_translation_sigma_m > 0.0)
      os << ", the robot's pose error eliminated per station (" << robot_rotation_sigma_rad * kDegPerRad << " deg, "
         << 1000.0 * robot_translation_sigma_m << " mm per axis, " << ToString(robot_noise_frame) << " frame)";
    else
      os << ", robot poses exact";
  } else {
    os << method << "'s information: every fixed point (" << points_in_world.size()
       << " ids) under the point noise model (depth " << point_noise.depth_sigma_at_1m_m << " m at 1 m, pixel "
       << point_noise.pixel_sigma_px << " px at f = " << point_noise.focal_px << " px, floor " << point_noise.sigma_floor_m
       << " m) times " << noise_scale << ", the points eliminated";
  }
  return os.str();
}

bool PlanOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (next < 0) os << "next must be >= 0, got " << next;
  else if (candidates < 1) os << "candidates must be >= 1, got " << candidates;
  else if (max_draws < candidates) os << "max_draws must be >= candidates";
  else if (refine < 0) os << "refine must be >= 0, got " << refine;
  else if (!(refine_angle_deg > 0.0) || !std::isfinite(refine_angle_deg)) os << "refine_angle_deg must be finite and > 0";
  else if (!(border_px >= 0.0) || !std::isfinite(border_px)) os << "border_px must be finite and >= 0";
  else if (tolerance_rotation_deg && !(*tolerance_rotation_deg > 0.0)) os << "the rotation tolerance must be > 0";
  else if (tolerance_translation_m && !(*tolerance_translation_m > 0.0)) os << "the translation tolerance must be > 0";
  else if (max_poses_for_tolerance < 0) os << "max_poses_for_tolerance must be >= 0";
  else if (box && !(box->min.array() <= box->max.array()).all()) os << "the box's minimum must not exceed its maximum";
  else if (next == 0 && !tolerance_rotation_deg && !tolerance_translation_m) os << "nothing to plan: next is 0 and no tolerance";
  else
    return true;
  if (why) *why = os.str();
  return false;
}

PlanSigma PredictedSigma(const PlanModel& model, const std::vector<PlanStation>& stations) {
  const plan::Information info(model);
  return plan::Greedy(info, StationInfos(info, stations), {}).Sigma();
}

PlanResult PlanNextPoses(const PlanModel& model, const std::vector<PlanStation>& recorded,
                         const std::vector<Pose>& reachable, const PlanOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("plan options: " + why);
  if (recorded.empty()) throw std::invalid_argument("the plan needs at least one recorded station");
  const plan::Information info(model);
  PlanResult result;
  const std::vector<plan::StationInfo> recorded_info = StationInfos(info, recorded);
  result.now = plan::Greedy(info, recorded_info, {}).Sigma();

  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Matrix3d> rotations;
  for (const Pose& t : reachable) {
    positions.push_back(t.translation());
    rotations.push_back(t.linear());
  }
  const plan::PositionRegion region =
      options.box ? plan::PositionRegion::Box(*options.box) : plan::PositionRegion::Hull(positions);
  const plan::OrientationRange range = plan::OrientationRange::Of(rotations);
  std::vector<Pose> recorded_cams;
  for (const PlanStation& s : recorded)
    recorded_cams.push_back(plan::WorldFromCam(s.base_from_flange, model.hand_from_cam, model.setup));
  const plan::ViewModel view =
      plan::ViewModel::FromRecording(TargetPointsInWorld(model), recorded_cams, ViewCamera(model), options.border_px);
  result.workspace = "positions: " + region.Describe() + "; orientations: " + range.Describe();
  result.view = view.Describe();

  std::mt19937_64 rng(options.seed);
  const plan::CandidateDraws draws = plan::DrawCandidates(region, range, view, reachable, model.hand_from_cam,
                                                          model.setup, options.candidates, options.max_draws, rng);
  result.candidates = static_cast<int>(draws.candidates.size());
  result.draws = draws.draws;
  if (draws.candidates.empty()) {
    std::ostringstream os;
    os << "no candidate pose passed the checks in " << draws.draws << " draws (" << draws.outside_workspace
       << " outside the workspace, " << draws.out_of_view << " with the target out of view"
       << (draws.last_view_problem.empty() ? "" : ", last: " + draws.last_view_problem) << "); workspace: "
       << result.workspace << "; in view: " << result.view;
    throw std::runtime_error(os.str());
  }
  std::vector<plan::StationInfo> factors;
  factors.reserve(draws.candidates.size());
  for (const plan::Candidate& c : draws.candidates) factors.push_back(info.Station(c.base_from_flange, {}));

  plan::Greedy greedy(info, recorded_info, WeightsOf(options, result.now));
  std::vector<bool> taken(factors.size(), false);
  const bool tolerance = options.tolerance_rotation_deg || options.tolerance_translation_m;
  if (tolerance && Meets(result.now, options)) result.poses_to_meet_tolerance = 0;
  const int steps = std::max(options.next, tolerance && !result.poses_to_meet_tolerance ? options.max_poses_for_tolerance : 0);
  std::vector<int> random_order(factors.size());
  for (std::size_t k = 0; k < factors.size(); ++k) random_order[k] = static_cast<int>(k);
  std::shuffle(random_order.begin(), random_order.end(), rng);
  const Refinement refinement{info, region, range, view, model, options};
  for (int k = 0; k < steps; ++k) {
    int best = -1;
    plan::Candidate c;
    if (options.criterion == PlanOptions::Criterion::kRandom) {
      if (k < static_cast<int>(random_order.size())) {
        best = random_order[static_cast<std::size_t>(k)];
        taken[static_cast<std::size_t>(best)] = true;
        greedy.Add(factors[static_cast<std::size_t>(best)]);
        c = draws.candidates[static_cast<std::size_t>(best)];
      }
    } else {
      best = greedy.BestOf(factors, taken);
      if (best >= 0) {
        taken[static_cast<std::size_t>(best)] = true;
        plan::StationInfo station = factors[static_cast<std::size_t>(best)];
        c = refinement.Improve(greedy, draws.candidates[static_cast<std::size_t>(best)], &station, rng);
        greedy.Add(station);
      }
    }
    if (best < 0) break;
    const PlanSigma after = greedy.Sigma();
    result.poses.push_back({c.base_from_flange, after, c.view.distance_m, c.view.tilt_deg, c.view.min_margin_px});
    if (tolerance && !result.poses_to_meet_tolerance) {
      result.tolerance_path.push_back(after);
      if (Meets(after, options)) result.poses_to_meet_tolerance = k + 1;
    }
    if (k + 1 >= options.next && (!tolerance || result.poses_to_meet_tolerance)) break;
  }
  // The poses: `next` of them, or up to the tolerance count when that is more.
  const std::size_t keep = static_cast<std::size_t>(std::max(options.next, result.poses_to_meet_tolerance.value_or(0)));
  if (result.poses.size() > keep) result.poses.resize(keep);
  return result;
}

}  // namespace handeye::evaluation
