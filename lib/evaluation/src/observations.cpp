#include "handeye/evaluation/observations.h"

#include <map>

namespace handeye::evaluation {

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
    if (!dataset.board || !dataset.board->IsValid(&why)) {
      throw ObservationError(
          "the target size is unknown for " + dataset.dir +
          " (the images need it): pass --board COLSxROWS --square LENGTH (inner corners, e.g. "
          "--board 9x6 --square 0.0262) or add a dataset.yaml" +
          (dataset.board ? " (" + why + ", from " + dataset.board_source + ")" : std::string()));
    }
    if (options.camera && !options.calibrate_intrinsics) {
      obs.camera = options.camera;
      obs.camera_source = "--intrinsics";
    } else if (dataset.camera && !options.calibrate_intrinsics) {
      obs.camera = dataset.camera;
      obs.camera_source = dataset.camera_path;
    } else if (options.calibrate_intrinsics) {
      detection::IntrinsicsOptions io;
      io.detector = options.detector;
      detection::IntrinsicsResult intr = detection::CalibrateIntrinsics(to_detect, *dataset.board, io);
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
    obs.images = detection::DetectTargets(to_detect, *dataset.board, *obs.camera, options.detector);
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

namespace {

// ObservationError unless the board geometry is known and valid; `purpose` says who needs it.
void RequireBoard(const std::optional<BoardSpec>& board, const std::string& purpose) {
  std::string why;
  if (!board || !board->IsValid(&why)) {
    throw ObservationError(purpose + ": pass --board COLSxROWS --square LENGTH or add target: to "
                           "dataset.yaml" +
                           (board ? " (" + why + ")" : std::string()));
  }
}

}  // namespace

FixedPointObservations FixedPointsFromTargetPoses(const Observations& target,
                                                  const std::optional<BoardSpec>& board) {
  RequireBoard(board, "the board geometry is needed to turn target poses into corner points");
  const std::vector<Eigen::Vector3d> corners = board->CornersInTarget();
  FixedPointObservations fp;
  fp.point_source = "board corners from target poses (" + target.target_source + ")";
  fp.dropped = target.dropped;
  for (const PoseSample& s : target.samples) {
    FixedPointSample sample;
    sample.id = s.id;
    sample.base_from_flange = s.base_from_flange;
    sample.cam_from_target = s.cam_from_target;
    for (std::size_t k = 0; k < corners.size(); ++k)
      sample.points.push_back({static_cast<int>(k), s.cam_from_target * corners[k]});
    fp.samples.push_back(std::move(sample));
  }
  fp.all_have_target_pose = !fp.samples.empty();
  return fp;
}

FixedPointObservations BuildFixedPointObservations(const io::Dataset& dataset,
                                                   const ObservationOptions& options) {
  if (dataset.samples_with_points > 0) return FixedPointsFromFiles(dataset);
  return FixedPointsFromTargetPoses(BuildObservations(dataset, options), dataset.board);
}

CornerObservations CornersFromImages(const Observations& target,
                                     const std::optional<BoardSpec>& board) {
  RequireBoard(board, "the reprojection method needs the board geometry");
  if (!target.camera || target.images.empty()) {
    throw ObservationError(
        "the reprojection method needs the chessboard images and intrinsics (corner pixels); "
        "the target poses came from " + target.target_source +
        ": pass --from-images with --intrinsics, or a dataset with images and camera.xml");
  }
  CornerObservations out;
  out.data.camera = *target.camera;
  out.data.points_in_target = board->CornersInTarget();
  out.dropped = target.dropped;
  std::map<std::string, const detection::ImageResult*> by_id;
  for (const detection::ImageResult& r : target.images) by_id[r.id] = &r;
  for (const PoseSample& s : target.samples) {
    const auto it = by_id.find(s.id);
    if (it == by_id.end() || !it->second->usable()) {
      out.dropped.push_back({s.id, "no detected image corners (target pose from a pose_cPo file)"});
      continue;
    }
    out.data.samples.push_back({s.id, s.base_from_flange, s.cam_from_target,
                                it->second->corners.corners_px});
  }
  return out;
}

}  // namespace handeye::evaluation
