#include "handeye/evaluation/observations.h"

#include <cmath>
#include <map>
#include <sstream>

namespace handeye::evaluation {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// ObservationError unless the target is known; `purpose` says who needs it.
void RequireTarget(const std::optional<TargetSpec>& target, const std::string& purpose) {
  std::string why;
  if (!target || !target->IsValid(&why)) {
    throw ObservationError(purpose + ": pass --target (e.g. --target circles-asym:4x11:0.02) or --board COLSxROWS "
                           "--square LENGTH, or add target: to dataset.yaml" +
                           (target ? " (" + why + ")" : std::string()));
  }
}

double MotionAngleMismatchRad(Setup setup, const Pose& c0, const Pose& cj, const Pose& f0, const Pose& fj) {
  const Pose a = setup == Setup::kEyeInHand ? Pose(c0 * cj.inverse()) : Pose(c0.inverse() * cj);
  const Pose b = f0.inverse() * fj;
  return std::abs(RotationDistanceRad(a.linear(), Eigen::Matrix3d::Identity()) -
                  RotationDistanceRad(b.linear(), Eigen::Matrix3d::Identity()));
}

// Every usable image of a half-turn-symmetric target in the order of the first one: the points
// re-read in turned order (point k is point N-1-k) and the pose solved again; ambiguous samples
// are rejected in pose.reason.
void ResolveHalfTurns(const io::Dataset& dataset, const TargetSpec& target, const CameraIntrinsics& camera,
                      std::vector<detection::ImageResult>* images) {
  std::vector<std::string> ids;
  std::vector<std::optional<Pose>> poses;
  for (const detection::ImageResult& r : *images) {
    ids.push_back(r.id);
    poses.push_back(r.usable() ? std::optional<Pose>(r.pose.cam_from_target) : std::nullopt);
  }
  std::string reference;
  const std::vector<HalfTurnDecision> d = DecideHalfTurns(dataset, target, ids, poses, &reference);
  for (std::size_t i = 0; i < images->size(); ++i) {
    detection::ImageResult& r = (*images)[i];
    if (d[i].action == HalfTurnDecision::kTurn) {
      std::reverse(r.corners.corners_px.begin(), r.corners.corners_px.end());
      r.pose = detection::EstimateTargetPose(r.corners.corners_px, r.corners.point_ids, target, camera);
    } else if (d[i].action == HalfTurnDecision::kAmbiguous) {
      std::ostringstream os;
      os << ToString(target.type) << " target symmetric under a half turn: the point order cannot be told from the robot "
         << "motion relative to sample " << reference << " (rotation-angle mismatch " << d[i].keep_mismatch_deg
         << " deg as detected, " << d[i].turn_mismatch_deg << " deg turned by 180 deg)";
      r.pose.ok = false;
      r.pose.reason = os.str();
    }
  }
}

}  // namespace

std::vector<HalfTurnDecision> DecideHalfTurns(const io::Dataset& dataset, const TargetSpec& target,
                                              const std::vector<std::string>& ids,
                                              const std::vector<std::optional<Pose>>& cam_from_target,
                                              std::string* reference_id) {
  std::map<std::string, const io::DatasetSample*> by_id;
  for (const io::DatasetSample& s : dataset.samples) by_id[s.id] = &s;
  const Pose flip = target.HalfTurn();
  std::vector<HalfTurnDecision> out(ids.size());
  int ref = -1;
  for (std::size_t j = 0; j < ids.size(); ++j) {
    if (!cam_from_target[j]) continue;
    if (ref < 0) {
      ref = static_cast<int>(j);
      out[j].action = HalfTurnDecision::kReference;
      if (reference_id) *reference_id = ids[j];
      continue;
    }
    const Pose& c0 = *cam_from_target[static_cast<std::size_t>(ref)];
    const Pose& f0 = by_id.at(ids[static_cast<std::size_t>(ref)])->base_from_flange;
    const Pose& fj = by_id.at(ids[j])->base_from_flange;
    const double keep = MotionAngleMismatchRad(dataset.setup, c0, *cam_from_target[j], f0, fj);
    const double turn = MotionAngleMismatchRad(dataset.setup, c0, *cam_from_target[j] * flip, f0, fj);
    out[j].keep_mismatch_deg = keep * kDegPerRad;
    out[j].turn_mismatch_deg = turn * kDegPerRad;
    out[j].action = std::abs(keep - turn) < 1.0 / kDegPerRad ? HalfTurnDecision::kAmbiguous
                    : turn < keep                           ? HalfTurnDecision::kTurn
                                                            : HalfTurnDecision::kKeep;
  }
  if (reference_id && ref < 0) *reference_id = "none";
  return out;
}

Observations BuildObservations(const io::Dataset& dataset, const ObservationOptions& options) {
  Observations obs;
  std::vector<detection::ImageInput> to_detect;
  bool used_cpo = false;
  for (const io::DatasetSample& s : dataset.samples) {
    if (s.cam_from_target && !options.from_images) {
      used_cpo = true;
    } else if (!s.image_path.empty()) {
      to_detect.push_back({s.id, s.image_path});
    }
  }
  if (!to_detect.empty()) {
    std::string why;
    if (!dataset.Target()) {
      throw ObservationError(
          "the target is unknown for " + dataset.dir +
          " (the images need it): pass --board COLSxROWS --square LENGTH (inner corners, e.g. "
          "--board 9x6 --square 0.0262), --target (e.g. circles-asym:4x11:0.02) or add a dataset.yaml" +
          (dataset.board && !dataset.board->IsValid(&why) ? " (" + why + ", from " + dataset.board_source + ")" : std::string()));
    }
    const TargetSpec target = *dataset.Target();
    if (options.camera && !options.calibrate_intrinsics) {
      obs.camera = options.camera;
      obs.camera_source = "--intrinsics";
    } else if (dataset.camera && !options.calibrate_intrinsics) {
      obs.camera = dataset.camera;
      obs.camera_source = dataset.camera_path;
    } else if (options.calibrate_intrinsics) {
      detection::IntrinsicsOptions io;
      io.detector = options.detector;
      detection::IntrinsicsResult intr = detection::CalibrateIntrinsics(to_detect, target, io);
      if (!intr.ok)
        throw ObservationError("intrinsics calibration from the images of " + dataset.dir +
                               " failed: " + intr.message);
      obs.camera = intr.camera;
      obs.camera_source = "calibrated from " + std::to_string(intr.used_ids.size()) + " images";
      obs.intrinsics = std::move(intr);
    } else {
      throw ObservationError("no camera intrinsics for the images of " + dataset.dir +
                             ": pass --intrinsics FILE (camera.xml or OpenCV YAML), or "
                             "--calibrate-intrinsics to calibrate them from the same images "
                             "(or run 'handeye intrinsics' first)");
    }
    obs.images = detection::DetectTargets(to_detect, target, *obs.camera, options.detector);
    if (target.HalfTurnSymmetric() && target.type != TargetType::kChessboard)
      ResolveHalfTurns(dataset, target, *obs.camera, &obs.images);
  }
  std::map<std::string, const detection::ImageResult*> by_id;
  for (const detection::ImageResult& r : obs.images) by_id[r.id] = &r;
  for (const io::DatasetSample& s : dataset.samples) {
    if (s.cam_from_target && !options.from_images) {
      obs.samples.push_back({s.id, s.base_from_flange, *s.cam_from_target});
      continue;
    }
    const auto it = by_id.find(s.id);
    if (it == by_id.end()) {
      obs.dropped.push_back({s.id, "no target pose: neither a pose_cPo file nor an image"});
    } else if (!it->second->corners.found) {
      obs.dropped.push_back({s.id, "image " + s.image_path + ": " + it->second->corners.reason});
    } else if (!it->second->pose.ok) {
      obs.dropped.push_back({s.id, "image " + s.image_path + ": " + it->second->pose.reason});
    } else {
      obs.samples.push_back({s.id, s.base_from_flange, it->second->pose.cam_from_target});
    }
  }
  obs.target_source = used_cpo && !obs.images.empty() ? "pose_cPo files + images"
                      : used_cpo                      ? "pose_cPo files"
                                                      : "images";
  return obs;
}

FixedPointObservations FixedPointsFromFiles(const io::Dataset& dataset) {
  FixedPointObservations fp;
  fp.point_source = "point files";
  fp.all_have_target_pose = true;
  for (const io::DatasetSample& s : dataset.samples) {
    if (s.points.empty()) {
      fp.dropped.push_back({s.id, "no points: the sample has no point file"});
      continue;
    }
    FixedPointSample sample;
    sample.id = s.id;
    sample.base_from_flange = s.base_from_flange;
    for (const io::PointRecord& p : s.points) sample.points.push_back({p.point_id, p.p_in_cam_m});
    sample.cam_from_target = s.cam_from_target;
    fp.all_have_target_pose = fp.all_have_target_pose && s.cam_from_target.has_value();
    fp.samples.push_back(std::move(sample));
  }
  fp.all_have_target_pose = fp.all_have_target_pose && !fp.samples.empty();
  return fp;
}

FixedPointObservations FixedPointsFromTargetPoses(const Observations& target, const std::optional<TargetSpec>& spec) {
  RequireTarget(spec, "the target geometry is needed to turn target poses into target points");
  const std::vector<Eigen::Vector3d> points = spec->PointsInTarget();
  std::map<std::string, const detection::ImageResult*> by_id;
  for (const detection::ImageResult& r : target.images)
    if (r.usable()) by_id[r.id] = &r;
  FixedPointObservations fp;
  fp.point_source = std::string(spec->type == TargetType::kChessboard ? "board corners" : "target points") +
                    " from target poses (" + target.target_source + ")";
  fp.dropped = target.dropped;
  for (const PoseSample& s : target.samples) {
    FixedPointSample sample;
    sample.id = s.id;
    sample.base_from_flange = s.base_from_flange;
    sample.cam_from_target = s.cam_from_target;
    const auto it = by_id.find(s.id);
    if (it != by_id.end() && !it->second->corners.point_ids.empty()) {
      for (int id : it->second->corners.point_ids)
        sample.points.push_back({id, s.cam_from_target * points[static_cast<std::size_t>(id)]});
    } else {
      for (std::size_t k = 0; k < points.size(); ++k)
        sample.points.push_back({static_cast<int>(k), s.cam_from_target * points[k]});
    }
    fp.samples.push_back(std::move(sample));
  }
  fp.all_have_target_pose = !fp.samples.empty();
  return fp;
}

FixedPointObservations BuildFixedPointObservations(const io::Dataset& dataset,
                                                   const ObservationOptions& options) {
  if (dataset.samples_with_points > 0) return FixedPointsFromFiles(dataset);
  return FixedPointsFromTargetPoses(BuildObservations(dataset, options), dataset.Target());
}

CornerObservations CornersFromImages(const Observations& target, const std::optional<TargetSpec>& spec) {
  RequireTarget(spec, "the reprojection method needs the target geometry");
  if (!target.camera || target.images.empty()) {
    throw ObservationError(
        "the reprojection method needs the target images and intrinsics (point pixels); "
        "the target poses came from " + target.target_source +
        ": pass --from-images with --intrinsics, or a dataset with images and camera.xml");
  }
  CornerObservations out;
  out.data.camera = *target.camera;
  out.data.points_in_target = spec->PointsInTarget();
  out.dropped = target.dropped;
  std::map<std::string, const detection::ImageResult*> by_id;
  for (const detection::ImageResult& r : target.images) by_id[r.id] = &r;
  for (const PoseSample& s : target.samples) {
    const auto it = by_id.find(s.id);
    if (it == by_id.end() || !it->second->usable()) {
      out.dropped.push_back({s.id, "no detected image corners (target pose from a pose_cPo file)"});
      continue;
    }
    CornerSample c{s.id, s.base_from_flange, s.cam_from_target, detection::PointPixels(it->second->corners, it->second->pose), {}};
    // Every point in model order needs no ids (CornerSample); a partial view names its points.
    const std::vector<int>& ids = it->second->corners.point_ids;
    bool all = ids.size() == out.data.points_in_target.size();
    for (std::size_t k = 0; all && k < ids.size(); ++k) all = ids[k] == static_cast<int>(k);
    if (!all) c.point_ids = ids;
    out.data.samples.push_back(std::move(c));
  }
  return out;
}

}  // namespace handeye::evaluation
