// handeye calibrate: dataset in, one result folder per method out, a summary table on stdout.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include "check.h"
#include "commands.h"
#include "common.h"
#include "export.h"
#include "plan_next.h"
#include "handeye/cli/cli.h"
#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/crossval.h"
#include "handeye/evaluation/observations.h"
#include "handeye/io/file_util.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/report/result_json.h"
#include "handeye/report/summary_table.h"
#include "handeye/solvers/registry.h"

namespace handeye::cli {
namespace {

struct CalibrateArgs {
  DatasetFlags data;
  std::string method = "all";
  OutputFlags output;
  std::string intrinsics;
  bool calibrate_intrinsics = false;
  bool from_images = false;
  bool harris = false;
  std::string detector = "auto";
  PointNoiseFlags noise;
  std::string pairs = "auto";   // tsai, park: MotionPairOptions::pairs
  ReprojectionFlags reprojection;
  bool no_check = false;  // skip the convention check (check.h)
  ExportFlags exports;    // --export and the frame names (export.h)
  std::string tolerance;  // "0.1deg,0.5mm": is the data enough? (plan_next.h)
};

nlohmann::json DetectionsJson(const evaluation::Observations& obs, const std::optional<TargetSpec>& target) {
  nlohmann::json images = nlohmann::json::array();
  for (const detection::ImageResult& r : obs.images) {
    nlohmann::json j = {{"id", r.id}, {"image", r.path}, {"found", r.corners.found},
                        {"detector", r.corners.detector}, {"pose_ok", r.pose.ok}};
    if (r.corners.found) j["point_ids"] = r.corners.point_ids;
    if (!r.corners.found) j["reason"] = r.corners.reason;
    else if (!r.pose.ok) j["reason"] = r.pose.reason;
    else j["reprojection_rms_px"] = r.pose.reprojection_rms_px;
    images.push_back(j);
  }
  nlohmann::json j = {{"target_source", obs.target_source}, {"images", images}};
  if (target) j["target"] = target->ToText();
  if (obs.camera) {
    const CameraIntrinsics& c = *obs.camera;
    j["camera"] = {{"source", obs.camera_source}, {"width_px", c.width_px},
                   {"height_px", c.height_px}, {"fx_px", c.fx_px}, {"fy_px", c.fy_px},
                   {"cx_px", c.cx_px}, {"cy_px", c.cy_px}, {"distortion", c.distortion}};
  }
  if (obs.intrinsics) j["intrinsics_calibration_rms_px"] = obs.intrinsics->rms_px;
  return j;
}

// A method that cannot run on this dataset, and why (reported, not an error, unless no method runs).
struct NotRun {
  const MethodInfo* method;
  std::string reason;
};

// Summary only: per-point positions are what `handeye evaluate` reports.
nlohmann::json PointSpreadJson(const evaluation::SpreadSummary& s) {
  return {{"points", s.points.size()}, {"predictions", s.predictions},
          {"mean_distance_m", s.mean_distance_m}, {"max_distance_m", s.max_distance_m},
          {"rms_distance_m", s.rms_distance_m}};
}

int Run(const CalibrateArgs& args, std::ostream& out, std::ostream& /*err*/) {
  const std::vector<const MethodInfo*> methods = SelectMethods(args.method);
  // Flags first: a bad value is reported before any file is read.
  const ReprojectionOptions reprojection_options = args.reprojection.Apply("--method " + args.method, methods);
  const std::vector<report::ExportFormat> export_formats = args.exports.Formats();
  std::optional<Tolerance> tolerance;
  if (!args.tolerance.empty()) tolerance = ParseToleranceFlag(args.tolerance);
  RunInputs inputs_read;
  inputs_read.AddFolder(args.data.dataset, "--dataset");
  if (!args.intrinsics.empty()) inputs_read.AddFile(args.intrinsics, "--intrinsics");
  CheckFolderOutput(args.output, inputs_read);
  const io::Dataset dataset = io::LoadDataset(args.data.dataset, args.data.ToLoadOptions());
  const report::ExportFrames export_frames = args.exports.Frames(dataset.setup);
  bool need_poses = false, need_points = false;
  for (const MethodInfo* m : methods) (m->input == MethodInput::kFixedPoints ? need_points : need_poses) = true;
  const bool point_files = dataset.samples_with_points > 0;

  evaluation::ObservationOptions obs_options;
  obs_options.from_images = args.from_images || args.harris;
  obs_options.harris = args.harris;
  obs_options.calibrate_intrinsics = args.calibrate_intrinsics;
  obs_options.detector.detector = ParseDetectorFlag(args.detector);
  if (!args.intrinsics.empty()) obs_options.camera = LoadIntrinsicsFile(args.intrinsics);

  // Target poses: for the AX = XB methods, and as the source of corner points when the dataset
  // has no point files. A point dataset without pose_cPo files or images has none (not an error).
  evaluation::DatasetInputs inputs;
  try {
    inputs = evaluation::PrepareInputs(dataset, obs_options, need_poses, need_points);
  } catch (const evaluation::ObservationError& e) {
    throw InputError(e.what());
  }
  // The convention check, before any solve: a declared reading the data contradicts stops here.
  CheckOutcome check;
  if (args.no_check) {
    check.not_run = "skipped (--no-check)";
  } else {
    check = RunConventionCheck(dataset, inputs);
    StopIfInconsistent(check, dataset, "calibrate", "--no-check");
  }
  const std::optional<evaluation::Observations>& obs = inputs.poses;
  const std::optional<evaluation::FixedPointObservations>& fp = inputs.points;

  SolverOptions solver_options;
  solver_options.setup = dataset.setup;
  if (!ParseMotionPairs(args.pairs, &solver_options.motion_pairs->pairs))
    throw InputError("--pairs " + args.pairs + ": expected auto, consecutive, star, star+consecutive or all");
  solver_options.reprojection = reprojection_options;
  args.noise.Apply(obs && obs->camera ? obs->camera : dataset.camera, &solver_options);

  std::ostringstream head;
  head << "dataset " << dataset.dir << " (" << dataset.layout << ", " << ToString(dataset.setup)
       << "): " << dataset.samples.size() << " samples";
  if (obs) head << ", " << obs->samples.size() << " with a target pose (" << obs->target_source << ")";
  if (fp) head << ", " << fp->samples.size() << " with fixed points (" << fp->point_source << ")";
  head << "\n";
  if (obs && obs->camera) head << "intrinsics: " << obs->camera_source << "\n";
  if (dataset.Target() && dataset.Target()->type != TargetType::kChessboard)
    head << "target: " << dataset.Target()->ToText() << " (" << dataset.target_source << ")\n";
  for (const std::string& note : dataset.notes) head << "note: " << note << "\n";
  if (!inputs.target_geometry.empty()) head << inputs.target_geometry << "\n";
  head << ConventionCheckSummary(check) << "\n";
  const std::vector<RejectedSample>& dropped = obs ? obs->dropped : fp ? fp->dropped : std::vector<RejectedSample>{};
  for (const RejectedSample& d : dropped) head << "dropped sample " << d.id << ": " << d.reason << "\n";
  if (obs && fp && point_files)
    for (const RejectedSample& d : fp->dropped) head << "dropped sample " << d.id << " (point methods): " << d.reason << "\n";

  const std::optional<evaluation::CornerObservations>& corners = inputs.corners;

  std::vector<HandEyeResult> results;
  std::vector<const MethodInfo*> ran;
  std::vector<NotRun> not_run;
  for (const MethodInfo* m : methods) {
    const std::string why = evaluation::WhyNotRun(*m, inputs, solver_options);
    if (!why.empty()) {
      not_run.push_back({m, why});
      continue;
    }
    results.push_back(evaluation::RunMethod(*m, inputs, solver_options));
    ran.push_back(m);
  }
  if (results.empty()) {
    std::string reasons;
    for (const NotRun& n : not_run) reasons += "\n  " + n.method->name + ": " + n.reason;
    if (not_run.size() == 1 || std::all_of(not_run.begin(), not_run.end(), [&](const NotRun& n) { return n.reason == not_run.front().reason; }))
      reasons = not_run.front().reason;
    throw InputError(head.str() + "no method can run on this dataset: " + reasons);
  }
  bool any_usable = false;
  for (const HandEyeResult& r : results) any_usable = any_usable || r.usable();
  if (!any_usable) {
    // Input checks are shared, so every method fails for the same reason on bad input.
    throw InputError(head.str() + "no method produced a calibration: " + results.front().message);
  }

  report::RunContext context;
  context.dataset_dir = dataset.dir;
  context.tool_version = Version();
  context.truth = dataset.truth;
  std::ostringstream table;
  table << report::FormatSummaryTable(results, dataset.truth);
  // The spread of the fixed points in the world frame, for every method that ran on points.
  std::vector<std::optional<evaluation::SpreadSummary>> spreads(results.size());
  bool any_spread = false;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!fp || !results[i].usable()) continue;
    spreads[i] = evaluation::FixedPointSpread(fp->samples, results[i].camera_mount(), dataset.setup);
    any_spread = true;
  }
  if (any_spread) {
    table << "fixed-point spread in the " << (dataset.setup == Setup::kEyeInHand ? "base" : "flange")
          << " frame (" << fp->samples.size() << " samples, every point id; distance to each point's mean):\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (!spreads[i]) continue;
      std::ostringstream row;
      row << std::fixed << std::setprecision(3) << "  " << results[i].method << ": mean "
          << 1000.0 * spreads[i]->mean_distance_m << " mm, max " << 1000.0 * spreads[i]->max_distance_m << " mm\n";
      table << row.str();
    }
  }
  for (const NotRun& n : not_run) table << "not run: " << n.method->name << ": " << n.reason << "\n";
  // Is the data enough: every method with a 1-sigma against the tolerance.
  const std::vector<nlohmann::json> tolerance_json =
      tolerance ? JudgeTolerances(*tolerance, ran, results, inputs, solver_options, dataset, table)
                : std::vector<nlohmann::json>(results.size());

  OutputFolder staged(args.output, inputs_read);
  namespace fs = std::filesystem;
  const char* pose_file = dataset.setup == Setup::kEyeInHand ? "eMc.yaml" : "rMc.yaml";
  // The target mount of the methods that estimate it (AX = ZB): base_from_target or flange_from_target.
  const char* target_file = dataset.setup == Setup::kEyeInHand ? "fMo.yaml" : "eMo.yaml";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const HandEyeResult& r = results[i];
    const fs::path dir = fs::path(staged.path()) / r.method;
    fs::create_directories(dir);
    context.dropped_before_solving = ran[i]->input == MethodInput::kTargetPoses ? obs->dropped
                                     : ran[i]->input == MethodInput::kCorners   ? corners->dropped
                                                                                : fp->dropped;
    nlohmann::json j = report::ResultToJson(r, context);
    j["input"] = ran[i]->input == MethodInput::kTargetPoses ? "target poses"
                 : ran[i]->input == MethodInput::kCorners   ? "corner pixels"
                                                            : "fixed points";
    if (spreads[i]) j["point_spread"] = PointSpreadJson(*spreads[i]);
    if (!tolerance_json[i].is_null()) j["tolerance"] = tolerance_json[i];
    if (ran[i]->input == MethodInput::kCorners)
      j["reprojection_options"] = report::ReprojectionOptionsToJson(*solver_options.reprojection);
    io::WriteFileAtomic((dir / "result.json").string(), j.dump(2) + "\n");
    if (r.usable()) io::WriteFileAtomic((dir / pose_file).string(), io::FormatVispPoseYaml(r.camera_mount()));
    if (r.usable() && ran[i]->estimates_target_mount)
      io::WriteFileAtomic((dir / target_file).string(), io::FormatVispPoseYaml(r.target_mount()));
    WriteResultExports(dir.string(), r, dataset.setup, ran[i]->input == MethodInput::kFixedPoints, dataset.dir,
                       export_formats, export_frames);
  }
  for (const NotRun& n : not_run) {
    const fs::path dir = fs::path(staged.path()) / n.method->name;
    fs::create_directories(dir);
    const nlohmann::json j = {{"method", n.method->name}, {"setup", ToString(dataset.setup)},
                              {"status", "not-run"}, {"usable", false},
                              {"message", "not run: " + n.reason}, {"dataset", dataset.dir},
                              {"tool_version", Version()}};
    io::WriteFileAtomic((dir / "result.json").string(), j.dump(2) + "\n");
  }
  if (obs && !obs->images.empty())
    io::WriteFileAtomic((fs::path(staged.path()) / "detections.json").string(),
                        DetectionsJson(*obs, dataset.Target()).dump(2) + "\n");
  io::WriteFileAtomic((fs::path(staged.path()) / "summary.txt").string(), head.str() + table.str());
  io::WriteFileAtomic((fs::path(staged.path()) / "check.json").string(), ConventionCheckJson(check, dataset).dump(2) + "\n");
  staged.Commit();

  out << head.str() << table.str();
  out << "results written to " << staged.target() << "\n";
  out << ExportSummaryLine(export_formats, export_frames, results);
  return kExitOk;
}

}  // namespace

Runner AddCalibrate(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* sub = app.add_subcommand("calibrate", "Estimate the hand-eye transform with one or all methods");
  sub->add_option("--dataset", args->data.dataset, "Dataset folder (ViSP, ViSP 2025, RWHE, point files or jin3d layout)")->required();
  args->output.Register(sub, "calibrate", "Output folder: OUT/<method>/result.json and eMc.yaml");
  sub->add_option("--method", args->method, "Method name, comma-separated list, or 'all' (see 'handeye methods')");
  args->data.Register(sub);
  sub->add_option("--intrinsics", args->intrinsics, "Camera intrinsics file (camera.xml or OpenCV YAML)");
  sub->add_flag("--calibrate-intrinsics", args->calibrate_intrinsics, "Calibrate the intrinsics from the dataset's images first");
  sub->add_flag("--from-images", args->from_images, "Detect the target in the images even where pose_cPo files exist");
  sub->add_flag("--harris", args->harris, "Seed 000's corner path (Harris + saddle-point refinement, as handeye detect) instead of cornerSubPix; implies --from-images");
  sub->add_option("--detector", args->detector, "Chessboard detector: auto (classic, then SB) | classic | sb");
  sub->add_option("--pairs", args->pairs, "tsai, park: motion pairs auto | consecutive | star | star+consecutive | all (auto: all up to 200 samples)");
  args->reprojection.Register(sub);
  args->noise.Register(sub);
  args->exports.Register(sub, "Also write each usable result as urdf,ros2,json,matrix (any of them, or all) into "
                              "OUT/<method>/ (docs/EXPORTS.md)");
  sub->add_option("--tolerance", args->tolerance,
                  "Is the data enough: compare each method's 1-sigma with this (e.g. 0.1deg,0.5mm) and say how many "
                  "planned poses would meet it (handeye plan --next)");
  sub->add_flag("--no-check", args->no_check,
                "Skip the convention check (robot pose reading and pairing against the target poses; handeye check)");
  return [args](std::ostream& out, std::ostream& err) { return Run(*args, out, err); };
}

}  // namespace handeye::cli
