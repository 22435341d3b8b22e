// handeye detect: images (and aligned depth images) in, observations out, in a dataset folder that
// `handeye calibrate` reads back (docs/IMAGES_AND_DEPTH.md, docs/CLI.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/detection/image.h"
#include "handeye/detection/targets.h"
#include "handeye/evaluation/image_observations.h"
#include "handeye/evaluation/target_geometry.h"
#include "handeye/io/camera_files.h"
#include "handeye/io/file_util.h"
#include "handeye/io/manifest.h"
#include "handeye/io/points.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"

namespace handeye::cli {
namespace {

struct DetectArgs {
  DatasetFlags data;
  OutputFlags output;
  std::string intrinsics;
  bool calibrate_intrinsics = false;
  std::string detector = "auto";
  bool no_harris = false;
  std::string points = "all";
  int min_depth_frames = 1;
  int depth_window = 3;
  bool annotate = false;
  bool strict = false;
};

std::string CornersText(const evaluation::SampleDetection& d) {
  std::ostringstream os;
  const std::vector<Eigen::Vector2d>& px = detection::PointPixels(d.corners, d.pose);
  os << "# id u v [px], OpenCV pixel convention (centre of the top-left pixel = (0, 0)); detector "
     << d.corners.detector << (d.pose.points_px.empty() ? "" : ", circle centres corrected for perspective") << "\n";
  for (std::size_t k = 0; k < px.size(); ++k)
    os << d.corners.point_ids[k] << " " << io::FormatDouble(px[k].x()) << " " << io::FormatDouble(px[k].y()) << "\n";
  return os.str();
}

// `asked`: the point ids read from depth (empty: every point the view saw).
nlohmann::json SampleJson(const evaluation::SampleDetection& d, bool has_depth, const std::vector<int>& asked) {
  std::size_t points_asked = asked.empty() ? d.corners.point_ids.size() : 0;
  for (int id : asked)
    points_asked += std::count(d.corners.point_ids.begin(), d.corners.point_ids.end(), id) > 0 ? 1 : 0;
  nlohmann::json j = {{"id", d.id}, {"image", d.image_path}, {"usable", d.usable()},
                      {"corners_found", d.corners.found}};
  if (d.corners.found) {
    j["detector"] = d.corners.detector;
    j["point_ids"] = d.corners.point_ids;
    j["grid_irregularity"] = d.corners.grid_irregularity;
    if (d.flipped) j["corner_order_turned_180_deg"] = true;
  }
  if (d.pose.ok) j["reprojection_rms_px"] = d.pose.reprojection_rms_px;
  if (!d.usable()) j["reason"] = d.reason;
  if (has_depth) {
    nlohmann::json invalid = nlohmann::json::array();
    for (const auto& [id, why] : d.invalid_points) invalid.push_back({{"point_id", id}, {"reason", why}});
    j["depth"] = {{"frames", d.depth_paths.size()}, {"points_valid", d.points.size()},
                  {"points_asked", d.corners.found ? points_asked : 0},
                  {"invalid_points", invalid},
                  {"mean_frame_std_m", d.mean_frame_std_m}};
  }
  return j;
}

// The image with the detected corners (OpenCV's coloured grid), corner 0 (seed 000's P) circled,
// and the sample's status written on it.
cv::Mat Annotate(const cv::Mat& image, const evaluation::SampleDetection& d, const TargetSpec& target) {
  cv::Mat out;
  if (image.channels() == 1) cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4) cv::cvtColor(image, out, cv::COLOR_BGRA2BGR);
  else out = image.clone();
  if (out.depth() != CV_8U) out.convertTo(out, CV_8U, 255.0 / 65535.0);
  std::string status = "sample " + d.id + ": ";
  if (d.corners.found) {
    std::vector<cv::Point2f> pts;
    for (const Eigen::Vector2d& p : d.corners.corners_px) pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    if (target.FullGridOnly() && target.type != TargetType::kCirclesAsymmetric) {
      cv::drawChessboardCorners(out, cv::Size(target.cols, target.rows), pts, true);
    } else {
      for (std::size_t k = 0; k < pts.size(); ++k) {
        cv::circle(out, pts[k], 3, cv::Scalar(0, 160, 255), 1);
        cv::putText(out, std::to_string(d.corners.point_ids[k]), pts[k] + cv::Point2f(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.3,
                    cv::Scalar(0, 160, 255), 1);
      }
    }
    // The first point seen (corner 0, seed 000's P, on a full grid).
    cv::circle(out, pts.front(), 8, cv::Scalar(0, 0, 255), 2);
    cv::putText(out, "P (" + std::to_string(d.corners.point_ids.front()) + ")", pts.front() + cv::Point2f(10, -10),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 255), 1);
  }
  if (d.usable()) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(3) << "RMS " << d.pose.reprojection_rms_px << " px";
    if (!d.depth_paths.empty()) os << ", depth points " << d.points.size();
    status += os.str();
  } else {
    status += d.reason.substr(0, 90);
  }
  cv::putText(out, status, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3);
  cv::putText(out, status, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              d.usable() ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255), 1);
  return out;
}

// detections.json "target_geometry": the image against the depth of every view with both.
nlohmann::json GeometryJson(const evaluation::TargetGeometryReport& g) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  nlohmann::json views = nlohmann::json::array();
  for (const evaluation::ViewGeometry& v : g.views)
    views.push_back({{"id", v.id}, {"points", v.points}, {"tilt_rad", vec(v.tilt_rad)}, {"tilt_deg", v.tilt_rad.norm() * 180.0 / M_PI},
                     {"offset_m", v.offset_m}, {"scale", v.scale}, {"residual_rms_m", v.residual_rms_m}});
  return {{"summary", g.summary}, {"compared", g.enough}, {"disagrees", g.Disagrees()},
          {"tilt_rad", vec(g.mean_tilt_rad)}, {"tilt_se_rad", vec(g.tilt_se_rad)},
          {"offset_m", g.mean_offset_m}, {"offset_se_m", g.offset_se_m}, {"scale", g.mean_scale}, {"scale_se", g.scale_se},
          {"tilt_differs", g.tilt_differs}, {"offset_differs", g.offset_differs}, {"scale_differs", g.scale_differs},
          {"views_skipped", g.views_skipped}, {"views", views}};
}

int Run(const DetectArgs& args, std::ostream& out) {
  namespace fs = std::filesystem;
  RunInputs inputs;
  inputs.AddFolder(args.data.dataset, "--dataset");
  if (!args.intrinsics.empty()) inputs.AddFile(args.intrinsics, "--intrinsics");
  CheckFolderOutput(args.output, inputs);
  const io::Dataset dataset = io::LoadDataset(args.data.dataset, args.data.ToLoadOptions());
  evaluation::ImageDetectionOptions o;
  o.detector.detector = ParseDetectorFlag(args.detector);
  o.harris = !args.no_harris;
  o.min_depth_frames = args.min_depth_frames;
  o.depth.half_window_px = args.depth_window;
  if (args.points == "single" || args.points == "0") o.point_ids = {0};
  else if (args.points != "all") throw InputError("--points must be 'all' or 'single' (corner 0); got '" + args.points + "'");
  if (!args.intrinsics.empty()) o.camera = LoadIntrinsicsFile(args.intrinsics);
  o.calibrate_intrinsics = args.calibrate_intrinsics;
  evaluation::DatasetDetection det;
  try {
    det = evaluation::DetectDataset(dataset, o);
  } catch (const evaluation::ObservationError& e) {
    throw InputError(e.what());
  }
  const std::size_t point_count = o.point_ids.empty() ? static_cast<std::size_t>(det.target.PointCount()) : o.point_ids.size();

  std::ostringstream report;
  report << "dataset " << dataset.dir << " (" << dataset.layout << "): " << dataset.samples.size()
         << " samples, intrinsics " << det.camera_source;
  if (det.depth_scale_m_per_unit > 0) report << ", depth scale " << det.depth_scale_m_per_unit << " m/unit";
  if (det.depth_float_unit_m > 0) report << ", float depth in " << (det.depth_float_unit_m == 1.0 ? "m" : "mm");
  report << "\n";
  for (const std::string& note : dataset.notes) report << "note: " << note << "\n";
  if (!det.orientation_note.empty()) report << "note: " << det.orientation_note << "\n";
  int usable = 0, with_points = 0, images = 0;
  std::vector<std::string> problems;
  for (const evaluation::SampleDetection& d : det.samples) {
    if (!d.image_path.empty()) ++images;
    std::ostringstream row;
    row << "  " << std::setw(4) << d.id << "  ";
    if (d.usable()) {
      ++usable;
      row << std::fixed << std::setprecision(3) << "ok   " << d.corners.detector << ", RMS "
          << d.pose.reprojection_rms_px << " px";
      if (det.has_depth) {
        row << ", depth " << d.points.size() << "/" << point_count << " points";
        if (!d.invalid_points.empty()) {
          row << " (point " << d.invalid_points.front().first << ": " << d.invalid_points.front().second << ")";
          if (!d.depth_paths.empty())
            problems.push_back(d.depth_paths.front() + " (sample " + d.id + "): point " +
                               std::to_string(d.invalid_points.front().first) + ": " + d.invalid_points.front().second);
        }
      }
      if (!d.points.empty()) ++with_points;
    } else {
      row << "drop " << d.reason;
      if (!d.image_path.empty()) problems.push_back(d.reason + " (sample " + d.id + ")");
    }
    report << row.str() << "\n";
  }
  report << usable << " of " << images << " images give a target pose";
  if (det.has_depth) report << ", " << with_points << " give fixed points from depth";
  report << "\n";
  const evaluation::TargetGeometryReport geometry = evaluation::CompareTargetGeometry(det);
  if (with_points > 0) report << (geometry.Disagrees() ? "warning: " : "") << geometry.summary << "\n";
  if (args.strict && !problems.empty()) {
    std::string list;
    for (const std::string& p : problems) list += "\n  " + p;
    throw InputError(report.str() + "--strict: " + std::to_string(problems.size()) + " problem(s):" + list);
  }
  if (usable < 3) {
    std::string list;
    for (const std::string& p : problems) list += "\n  " + p;
    throw InputError(report.str() + "at least 3 images with a target pose are needed; got " +
                     std::to_string(usable) + (list.empty() ? "" : ":" + list));
  }

  OutputFolder staged(args.output, inputs);
  const fs::path dir(staged.path());
  std::map<std::string, const io::DatasetSample*> by_id;
  for (const io::DatasetSample& s : dataset.samples) by_id[s.id] = &s;
  nlohmann::json samples = nlohmann::json::array();
  if (args.annotate) fs::create_directories(dir / "annotated");
  for (const evaluation::SampleDetection& d : det.samples) {
    samples.push_back(SampleJson(d, det.has_depth, o.point_ids));
    if (args.annotate && !d.image_path.empty()) {
      const cv::Mat image = detection::LoadImage(d.image_path);
      if (!cv::imwrite((dir / "annotated" / ("image-" + d.id + ".png")).string(), Annotate(image, d, det.target)))
        throw std::runtime_error("cannot write the annotated image of sample " + d.id);
    }
    if (!d.usable()) continue;
    io::WriteVispPoseYaml((dir / ("pose_fPe_" + d.id + ".yaml")).string(), by_id.at(d.id)->base_from_flange);
    io::WriteVispPoseYaml((dir / ("pose_cPo_" + d.id + ".yaml")).string(), d.pose.cam_from_target);
    io::WriteFileAtomic((dir / ("corners_" + d.id + ".txt")).string(), CornersText(d));
    if (!d.points.empty())
      io::WriteFileAtomic((dir / ("points_" + d.id + ".txt")).string(),
                          io::FormatPointsTxt(d.points, "id X Y Z [m], camera frame, from " +
                                                            std::to_string(d.depth_paths.size()) + " depth frames (handeye detect)"));
  }
  const std::string command = "handeye detect --dataset " + args.data.dataset + " --points " + args.points +
                              (args.no_harris ? " --no-harris" : "") + " --detector " + args.detector;
  io::Manifest manifest;
  manifest.name = fs::path(staged.target()).filename().string();
  manifest.description = "observations made by: " + command;
  if (det.target.type == TargetType::kChessboard) manifest.board = det.target.AsBoard();
  else manifest.target = det.target;
  manifest.setup = dataset.setup;
  const bool k1_only = det.camera.distortion[1] == 0 && det.camera.distortion[2] == 0 &&
                       det.camera.distortion[3] == 0 && det.camera.distortion[4] == 0;
  manifest.camera_file = k1_only ? "camera.xml" : "intrinsics.yaml";
  if (k1_only) io::WriteVispCameraXml((dir / "camera.xml").string(), det.camera);
  else io::WriteOpenCvCameraYaml((dir / "intrinsics.yaml").string(), det.camera);
  if (with_points > 0) manifest.points_scale_to_m = 1.0;
  io::WriteFileAtomic((dir / "dataset.yaml").string(), io::FormatManifest(manifest));
  if (dataset.truth) io::WriteTruthYaml((dir / "truth.yaml").string(), *dataset.truth);
  nlohmann::json summary = {
      {"dataset", dataset.dir}, {"layout", dataset.layout}, {"command", command},
      {"camera_source", det.camera_source}, {"target", det.target.ToText()},
      {"board", det.target.type == TargetType::kChessboard
                    ? nlohmann::json{{"cols", det.target.cols}, {"rows", det.target.rows}, {"square_m", det.target.pitch_m}}
                    : nlohmann::json()},
      {"has_depth", det.has_depth}, {"depth_scale_m_per_unit", det.depth_scale_m_per_unit},
      {"orientation", det.orientation_note}, {"images", images}, {"usable", usable},
      {"with_points", with_points}, {"samples", samples}, {"tool_version", Version()}};
  if (with_points > 0) summary["target_geometry"] = GeometryJson(geometry);
  if (det.depth_float_unit_m > 0) summary["depth_float_unit_m"] = det.depth_float_unit_m;
  io::WriteFileAtomic((dir / "detections.json").string(), summary.dump(2) + "\n");
  staged.Commit();
  out << report.str() << "observations written to " << staged.target()
      << " (calibrate with: handeye calibrate --dataset " << args.output.out << " --out RESULTS)\n";
  return kExitOk;
}

}  // namespace

Runner AddDetect(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* sub = app.add_subcommand("detect", "Detect the target (and read depth) in every image; write observations");
  sub->add_option("--dataset", args->data.dataset, "Dataset folder with images (and depth-<i>[_<k>].png depth images)")->required();
  args->output.Register(sub, "detect", "Output folder: pose_fPe/pose_cPo/corners/points files, detections.json, camera, dataset.yaml");
  args->data.Register(sub);
  sub->add_option("--intrinsics", args->intrinsics, "Camera intrinsics file (camera.xml or OpenCV YAML)");
  sub->add_flag("--calibrate-intrinsics", args->calibrate_intrinsics, "Calibrate the intrinsics from the dataset's images first");
  sub->add_option("--detector", args->detector, "Chessboard detector for the corner ids: auto | classic | sb");
  sub->add_flag("--no-harris", args->no_harris, "Use the detector's own subpixel corners instead of seed 000's Harris + saddle refinement");
  sub->add_option("--points", args->points, "Corners read from depth: 'all' (default) or 'single' (corner 0, seed 000's P)");
  sub->add_option("--min-depth-frames", args->min_depth_frames, "A corner needs a depth reading in at least this many frames (default 1)")->check(CLI::Range(1, 100));
  sub->add_option("--depth-window", args->depth_window, "Half-size of the depth window around a corner, px (default 3: 7x7)")->check(CLI::Range(1, 20));
  sub->add_flag("--annotate", args->annotate, "Write annotated/image-<i>.png with the detections drawn");
  sub->add_flag("--strict", args->strict, "Exit 2 when any image or depth point is dropped");
  return [args](std::ostream& out, std::ostream&) { return Run(*args, out); };
}

}  // namespace handeye::cli
