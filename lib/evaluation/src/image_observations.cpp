#include "handeye/evaluation/image_observations.h"

#include <cmath>
#include <map>
#include <sstream>

#include "handeye/detection/image.h"
#include "handeye/detection/intrinsics.h"
#include "handeye/detection/target_points.h"
#include "handeye/detection/targets.h"
#include "handeye/io/error.h"

namespace handeye::evaluation {
namespace {

cv::Mat ReadImageFile(const std::string& path, const std::string& id) {
  try {
    return detection::LoadImage(path);
  } catch (const io::IoError& e) {
    throw io::IoError(path, id, e.reason());
  }
}

std::string SizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h) + " px"; }

// Metres per value of one depth frame: the depth scale of 16-bit images, the unit of float depth
// maps and XYZ clouds, as dataset.yaml declares them. IoError naming the file when the type is not
// a depth image or its unit is not declared.
double DepthFrameScale(const cv::Mat& f, const std::string& path, const std::string& id, const std::string& dir,
                       const DatasetDetection& det) {
  if (!detection::IsDepthImageType(f.type()))
    throw io::IoError(path, id,
                      "depth image must be 16-bit single-channel (aligned RealSense depth), 32-bit float single-channel "
                      "(depth map) or 32-bit float 3-channel (organized XYZ cloud), found " +
                          std::to_string(f.channels()) + " channel(s) of " +
                          (f.depth() == CV_8U ? "8-bit" : f.depth() == CV_16U ? "16-bit" : f.depth() == CV_32F ? "float" : "other") +
                          " values");
  if (f.type() == CV_16UC1) {
    if (!(det.depth_scale_m_per_unit > 0))
      throw io::IoError(path, id,
                        "16-bit depth image without a depth scale: add 'depth: {scale_m_per_unit: 0.001}' to " + dir +
                            "/dataset.yaml (RealSense D415/D435: 0.001, D405: 0.0001)");
    return det.depth_scale_m_per_unit;
  }
  if (!(det.depth_float_unit_m > 0))
    throw io::IoError(path, id,
                      std::string(f.channels() == 3 ? "XYZ image" : "float depth image") +
                          " without a unit: add 'depth: {unit: m}' (or mm) to " + dir + "/dataset.yaml");
  return det.depth_float_unit_m;
}

}  // namespace

std::string ResolveSymmetricBoard(const io::Dataset& dataset, const TargetSpec& target,
                                  const CameraIntrinsics& camera, const detection::PoseOptions& pose_options,
                                  std::vector<SampleDetection>* samples) {
  std::vector<std::string> ids;
  std::vector<std::optional<Pose>> poses;
  for (const SampleDetection& s : *samples) {
    ids.push_back(s.id);
    poses.push_back(s.usable() ? std::optional<Pose>(s.pose.cam_from_target) : std::nullopt);
  }
  std::string reference;
  const std::vector<HalfTurnDecision> decisions = DecideHalfTurns(dataset, target, ids, poses, &reference);
  int turned = 0, ambiguous = 0;
  for (std::size_t j = 0; j < samples->size(); ++j) {
    SampleDetection& s = (*samples)[j];
    if (decisions[j].action == HalfTurnDecision::kAmbiguous) {
      std::ostringstream os;
      os << "symmetric " << (target.type == TargetType::kChessboard ? "board" : "target")
         << ": the corner order cannot be told from the robot motion relative to sample " << reference
         << " (rotation-angle mismatch " << decisions[j].keep_mismatch_deg << " deg as detected, "
         << decisions[j].turn_mismatch_deg << " deg turned by 180 deg)";
      s.reason = os.str();
      ++ambiguous;
    } else if (decisions[j].action == HalfTurnDecision::kTurn) {
      std::reverse(s.corners.corners_px.begin(), s.corners.corners_px.end());
      s.pose = detection::EstimateTargetPose(s.corners.corners_px, s.corners.point_ids, target, camera, pose_options);
      s.flipped = true;
      ++turned;
      if (!s.pose.ok) s.reason = "image " + s.image_path + ": " + s.pose.reason;
    }
  }
  std::ostringstream os;
  if (target.type == TargetType::kChessboard) os << "board " << target.cols << "x" << target.rows;
  else os << "target " << target.ToText();
  os << " is symmetric under a 180-degree turn: corner order resolved from the robot motion (reference sample "
     << reference << "); " << turned << " samples turned, " << ambiguous << " ambiguous (dropped)";
  return os.str();
}

DatasetDetection DetectDataset(const io::Dataset& dataset, const ImageDetectionOptions& o) {
  DatasetDetection out;
  std::string why;
  if (!dataset.Target()) {
    throw ObservationError("the target size is unknown for " + dataset.dir +
                           ": pass --board COLSxROWS --square LENGTH (inner corners), --target (e.g. "
                           "circles-asym:4x11:0.02) or add a dataset.yaml" +
                           (dataset.board && !dataset.board->IsValid(&why) ? " (" + why + ")" : std::string()));
  }
  out.target = *dataset.Target();
  std::vector<detection::ImageInput> images;
  for (const io::DatasetSample& s : dataset.samples)
    if (!s.image_path.empty()) images.push_back({s.id, s.image_path});
  if (images.empty()) throw ObservationError("no images in " + dataset.dir + ": nothing to detect");
  // Every image must be readable before anything is detected: a broken file is an error.
  std::map<std::string, cv::Mat> loaded;
  for (const detection::ImageInput& in : images) loaded[in.id] = ReadImageFile(in.path, in.id);

  if (o.camera && !o.calibrate_intrinsics) {
    out.camera = *o.camera;
    out.camera_source = "--intrinsics";
  } else if (dataset.camera && !o.calibrate_intrinsics) {
    out.camera = *dataset.camera;
    out.camera_source = dataset.camera_path;
  } else if (o.calibrate_intrinsics) {
    detection::IntrinsicsOptions io;
    io.detector = o.detector;
    const detection::IntrinsicsResult intr = detection::CalibrateIntrinsics(images, out.target, io);
    if (!intr.ok) throw ObservationError("intrinsics calibration from the images of " + dataset.dir + " failed: " + intr.message);
    out.camera = intr.camera;
    out.camera_source = "calibrated from " + std::to_string(intr.used_ids.size()) + " images";
  } else {
    throw ObservationError("no camera intrinsics for the images of " + dataset.dir +
                           ": pass --intrinsics FILE or --calibrate-intrinsics");
  }
  for (const detection::ImageInput& in : images) {
    const cv::Mat& m = loaded[in.id];
    if (out.camera.width_px > 0 && (m.cols != out.camera.width_px || m.rows != out.camera.height_px))
      throw io::IoError(in.path, in.id,
                        "image is " + SizeText(m.cols, m.rows) + ", the intrinsics (" + out.camera_source +
                            ") are for " + SizeText(out.camera.width_px, out.camera.height_px));
  }
  out.has_depth = dataset.samples_with_depth > 0;
  if (out.has_depth) {
    out.depth_scale_m_per_unit = dataset.depth_scale_m_per_unit.value_or(0.0);
    out.depth_float_unit_m = dataset.depth_float_unit_m.value_or(0.0);
  }
  std::vector<int> ids = o.point_ids;
  if (ids.empty())
    for (int k = 0; k < out.target.PointCount(); ++k) ids.push_back(k);
  for (int id : ids)
    if (id < 0 || id >= out.target.PointCount())
      throw ObservationError("point id " + std::to_string(id) + " is not a " +
                             (out.target.type == TargetType::kChessboard
                                  ? "corner of the " + std::to_string(out.target.cols) + "x" + std::to_string(out.target.rows) + " board"
                                  : "point of the " + out.target.ToText() + " target"));

  for (const io::DatasetSample& s : dataset.samples) {
    SampleDetection d;
    d.id = s.id;
    d.image_path = s.image_path;
    d.depth_paths = s.depth_paths;
    if (s.image_path.empty()) {
      d.reason = "no image";
      out.samples.push_back(std::move(d));
      continue;
    }
    const cv::Mat& image = loaded[s.id];
    // The Harris path is the chessboard's (saddle points); other targets keep their detector's points.
    d.corners = o.harris && out.target.type == TargetType::kChessboard
                    ? detection::DetectChessboardHarris(image, out.target.AsBoard(), o.detector, o.harris_options)
                    : detection::DetectTargetPoints(image, out.target, o.detector);
    if (!d.corners.found) {
      d.reason = "image " + s.image_path + ": " + d.corners.reason;
      out.samples.push_back(std::move(d));
      continue;
    }
    d.pose = detection::EstimateTargetPose(d.corners.corners_px, d.corners.point_ids, out.target, out.camera, o.pose);
    if (!d.pose.ok) d.reason = "image " + s.image_path + ": " + d.pose.reason;
    out.samples.push_back(std::move(d));
  }
  if (out.target.HalfTurnSymmetric())
    out.orientation_note = ResolveSymmetricBoard(dataset, out.target, out.camera, o.pose, &out.samples);

  // Depth: after the corner order is final.
  for (std::size_t i = 0; i < out.samples.size(); ++i) {
    SampleDetection& d = out.samples[i];
    if (d.depth_paths.empty() || !d.corners.found) continue;
    std::vector<cv::Mat> frames;
    const cv::Mat& image = loaded[d.id];
    double scale = 0;
    for (const std::string& path : d.depth_paths) {
      cv::Mat f = ReadImageFile(path, d.id);
      scale = DepthFrameScale(f, path, d.id, dataset.dir, out);
      if (!frames.empty() && f.type() != frames.front().type())
        throw io::IoError(path, d.id, "depth frames of one sample mix 16-bit images, float depth maps and XYZ images");
      if (f.cols != image.cols || f.rows != image.rows)
        throw io::IoError(path, d.id,
                          "depth image is " + SizeText(f.cols, f.rows) + ", the colour image " + d.image_path +
                              " is " + SizeText(image.cols, image.rows) + ": depth must be aligned to colour");
      frames.push_back(std::move(f));
    }
    double std_sum = 0;
    std::map<int, std::size_t> seen;  // point id -> index of its pixel
    for (std::size_t k = 0; k < d.corners.point_ids.size(); ++k) seen[d.corners.point_ids[k]] = k;
    for (int id : ids) {
      const auto at = seen.find(id);
      if (at == seen.end()) continue;  // not in this view (partial views)
      const Eigen::Vector2d& c = detection::PointPixels(d.corners, d.pose)[at->second];
      const detection::AveragedDepth z =
          detection::AverageDepthAt(frames, scale, c, o.min_depth_frames, o.depth);
      if (!z.ok) {
        d.invalid_points.emplace_back(id, z.reason);
        continue;
      }
      d.points.push_back({id, detection::DeprojectPixel(out.camera, c, z.z_m)});
      std_sum += z.frame_std_m;
    }
    if (!d.points.empty()) d.mean_frame_std_m = std_sum / static_cast<double>(d.points.size());
  }
  return out;
}

std::vector<PoseSample> PoseSamples(const io::Dataset& dataset, const DatasetDetection& det) {
  std::map<std::string, const io::DatasetSample*> by_id;
  for (const io::DatasetSample& s : dataset.samples) by_id[s.id] = &s;
  std::vector<PoseSample> out;
  for (const SampleDetection& d : det.samples)
    if (d.usable()) out.push_back({d.id, by_id.at(d.id)->base_from_flange, d.pose.cam_from_target});
  return out;
}

std::vector<FixedPointSample> FixedPointSamples(const io::Dataset& dataset, const DatasetDetection& det) {
  std::map<std::string, const io::DatasetSample*> by_id;
  for (const io::DatasetSample& s : dataset.samples) by_id[s.id] = &s;
  std::vector<FixedPointSample> out;
  for (const SampleDetection& d : det.samples) {
    if (!d.usable() || d.points.empty()) continue;
    FixedPointSample f;
    f.id = d.id;
    f.base_from_flange = by_id.at(d.id)->base_from_flange;
    f.points = d.points;
    f.cam_from_target = d.pose.cam_from_target;
    out.push_back(std::move(f));
  }
  return out;
}

Observations ObservationsFromDetection(const io::Dataset& dataset, const DatasetDetection& det) {
  Observations obs;
  obs.samples = PoseSamples(dataset, det);
  obs.target_source = "images";
  obs.camera = det.camera;
  obs.camera_source = det.camera_source;
  for (const SampleDetection& d : det.samples) {
    if (d.image_path.empty()) {
      obs.dropped.push_back({d.id, "no target pose: the sample has no image"});
      continue;
    }
    obs.images.push_back({d.id, d.image_path, d.corners, d.pose});
    if (!d.usable()) obs.dropped.push_back({d.id, "image " + d.image_path + ": " + d.reason});
  }
  return obs;
}

FixedPointObservations FixedPointsFromDetection(const io::Dataset& dataset, const DatasetDetection& det) {
  FixedPointObservations fp;
  fp.samples = FixedPointSamples(dataset, det);
  fp.point_source = "depth images (" + std::to_string(dataset.samples_with_depth) + " samples)";
  fp.all_have_target_pose = true;
  for (const SampleDetection& d : det.samples) {
    if (!d.usable()) fp.dropped.push_back({d.id, d.image_path.empty() ? "no image" : "image " + d.image_path + ": " + d.reason});
    else if (d.points.empty()) fp.dropped.push_back({d.id, d.depth_paths.empty() ? "no depth image" : "no corner has a valid depth reading"});
  }
  return fp;
}

}  // namespace handeye::evaluation
