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

}  // namespace handeye::evaluation
