// handeye calibrate: dataset in, one result folder per method out, a summary table on stdout.
#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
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
  std::string out;
  std::string intrinsics;
  bool calibrate_intrinsics = false;
  bool from_images = false;
  std::string detector = "auto";
};

std::vector<const MethodInfo*> SelectMethods(const std::string& list) {
  std::vector<const MethodInfo*> methods;
  if (list == "all") {
    for (const MethodInfo& m : Methods()) methods.push_back(&m);
    return methods;
  }
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const MethodInfo* m = FindMethod(name);
    if (!m) {
      std::string known;
      for (const MethodInfo& k : Methods()) known += " " + k.name;
      throw InputError("unknown method '" + name + "'; known methods:" + known + " (or 'all')");
    }
    methods.push_back(m);
  }
  if (methods.empty()) throw InputError("--method is empty");
  return methods;
}

detection::Detector ParseDetector(const std::string& name) {
  if (name == "auto") return detection::Detector::kAuto;
  if (name == "classic") return detection::Detector::kClassic;
  if (name == "sb") return detection::Detector::kSectorBased;
  throw InputError("--detector must be auto, classic or sb; got '" + name + "'");
}

nlohmann::json DetectionsJson(const evaluation::Observations& obs) {
  nlohmann::json images = nlohmann::json::array();
  for (const detection::ImageResult& r : obs.images) {
    nlohmann::json j = {{"id", r.id}, {"image", r.path}, {"found", r.corners.found},
                        {"detector", r.corners.detector}, {"pose_ok", r.pose.ok}};
    if (!r.corners.found) j["reason"] = r.corners.reason;
    else if (!r.pose.ok) j["reason"] = r.pose.reason;
    else j["reprojection_rms_px"] = r.pose.reprojection_rms_px;
    images.push_back(j);
  }
  nlohmann::json j = {{"target_source", obs.target_source}, {"images", images}};
  if (obs.camera) {
    const CameraIntrinsics& c = *obs.camera;
    j["camera"] = {{"source", obs.camera_source}, {"width_px", c.width_px},
                   {"height_px", c.height_px}, {"fx_px", c.fx_px}, {"fy_px", c.fy_px},
                   {"cx_px", c.cx_px}, {"cy_px", c.cy_px}, {"distortion", c.distortion}};
  }
  if (obs.intrinsics) j["intrinsics_calibration_rms_px"] = obs.intrinsics->rms_px;
  return j;
}

int Run(const CalibrateArgs& args, std::ostream& out, std::ostream& /*err*/) {
  const std::vector<const MethodInfo*> methods = SelectMethods(args.method);
  const io::Dataset dataset = io::LoadDataset(args.data.dataset, args.data.ToLoadOptions());

  evaluation::ObservationOptions obs_options;
  obs_options.from_images = args.from_images;
  obs_options.calibrate_intrinsics = args.calibrate_intrinsics;
  obs_options.detector.detector = ParseDetector(args.detector);
  if (!args.intrinsics.empty()) obs_options.camera = LoadIntrinsicsFile(args.intrinsics);
  evaluation::Observations obs;
  try {
    obs = evaluation::BuildObservations(dataset, obs_options);
  } catch (const evaluation::ObservationError& e) {
    throw InputError(e.what());
  }

  std::ostringstream head;
  head << "dataset " << dataset.dir << " (" << dataset.layout << ", " << ToString(dataset.setup)
       << "): " << dataset.samples.size() << " samples, " << obs.samples.size()
       << " with a target pose (" << obs.target_source << ")\n";
  if (obs.camera) head << "intrinsics: " << obs.camera_source << "\n";
  for (const std::string& note : dataset.notes) head << "note: " << note << "\n";
  for (const RejectedSample& d : obs.dropped) head << "dropped sample " << d.id << ": " << d.reason << "\n";

  SolverOptions solver_options;
  solver_options.setup = dataset.setup;
  if (static_cast<int>(obs.samples.size()) < solver_options.min_samples) {
    throw InputError(head.str() + "only " + std::to_string(obs.samples.size()) +
                     " samples have a target pose; at least " +
                     std::to_string(solver_options.min_samples) + " are needed");
  }

  std::vector<HandEyeResult> results;
  for (const MethodInfo* m : methods) {
    results.push_back(m->solve(obs.samples, solver_options));
    results.back().method = m->name;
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
  context.dropped_before_solving = obs.dropped;
  context.truth = dataset.truth;
  const std::string table = report::FormatSummaryTable(results, dataset.truth);

  StagedDir staged(args.out);
  namespace fs = std::filesystem;
  const char* pose_file = dataset.setup == Setup::kEyeInHand ? "eMc.yaml" : "rMc.yaml";
  for (const HandEyeResult& r : results) {
    const fs::path dir = fs::path(staged.path()) / r.method;
    fs::create_directories(dir);
    io::WriteFileAtomic((dir / "result.json").string(),
                        report::ResultToJson(r, context).dump(2) + "\n");
    if (r.usable()) io::WriteFileAtomic((dir / pose_file).string(), io::FormatVispPoseYaml(r.camera_mount()));
  }
  if (!obs.images.empty())
    io::WriteFileAtomic((fs::path(staged.path()) / "detections.json").string(),
                        DetectionsJson(obs).dump(2) + "\n");
  io::WriteFileAtomic((fs::path(staged.path()) / "summary.txt").string(), head.str() + table);
  staged.Commit();

  out << head.str() << table;
  out << "results written to " << fs::absolute(args.out).lexically_normal().string() << "\n";
  return kExitOk;
}

}  // namespace

Runner AddCalibrate(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* sub = app.add_subcommand("calibrate", "Estimate the hand-eye transform with one or all methods");
  sub->add_option("--dataset", args->data.dataset, "Dataset folder (ViSP, ViSP 2025 or RWHE layout)")->required();
  sub->add_option("--out", args->out, "Output folder: OUT/<method>/result.json and eMc.yaml")->required();
  sub->add_option("--method", args->method, "Method name, comma-separated list, or 'all' (see 'handeye methods')");
  sub->add_option("--setup", args->data.setup, "eye-in-hand | eye-to-hand (default: dataset.yaml, else eye-in-hand)");
  sub->add_option("--board", args->data.board, "Chessboard inner corners COLSxROWS, e.g. 9x6");
  sub->add_option("--square", args->data.square, "Chessboard square size, metres (0.0262) or with unit (26.2mm)");
  sub->add_option("--intrinsics", args->intrinsics, "Camera intrinsics file (camera.xml or OpenCV YAML)");
  sub->add_flag("--calibrate-intrinsics", args->calibrate_intrinsics, "Calibrate the intrinsics from the dataset's images first");
  sub->add_flag("--from-images", args->from_images, "Detect the target in the images even where pose_cPo files exist");
  sub->add_option("--detector", args->detector, "Chessboard detector: auto (classic, then SB) | classic | sb");
  return [args](std::ostream& out, std::ostream& err) { return Run(*args, out, err); };
}

}  // namespace handeye::cli
