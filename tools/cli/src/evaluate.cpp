// handeye evaluate: the accuracy of calibration results at the fixed points (seed 000 section 5.3,
// Table 2 and Fig. 8), against a true point (truth.yaml or a `handeye tcp` result), plus the
// ground-truth-free spread and k-fold prediction error (DESIGN.md section 7).
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/evaluation/crossval.h"
#include "handeye/evaluation/observations.h"
#include "handeye/evaluation/point_accuracy.h"
#include "handeye/io/file_util.h"
#include "handeye/io/points.h"
#include "handeye/report/result_read.h"
#include "handeye/solvers/registry.h"

namespace handeye::cli {
namespace {

namespace fs = std::filesystem;
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

struct EvaluateArgs {
  DatasetFlags data;
  std::string result;
  std::string tcp;
  int point_id = 0;
  OutputFlags output;  // evaluation.json; default RESULT/evaluation.json
  int folds = 5;
  bool ground_truth_free = false;
  PointNoiseFlags noise;
};

struct LoadedResult {
  std::string method, dir, status, message;
  bool usable = false;
  Pose mount = Pose::Identity();
};

// The one reader of result.json (lib/report): it rejects a non-finite or non-rigid mount.
LoadedResult ReadResult(const fs::path& file, Setup setup) {
  const report::ResultRecord rec =
      report::ReadResultJson(file.string(), setup, file.parent_path().filename().string());
  LoadedResult r;
  r.dir = file.parent_path().string();
  r.method = rec.method;
  r.status = rec.status;
  r.message = rec.message;
  r.usable = rec.usable;
  r.mount = rec.camera_mount;
  return r;
}

std::vector<LoadedResult> ReadResults(const std::string& dir, Setup setup) {
  if (!fs::is_directory(dir)) throw InputError("--result " + dir + " is not a folder");
  std::vector<LoadedResult> results;
  if (fs::is_regular_file(fs::path(dir) / "result.json")) {
    results.push_back(ReadResult(fs::path(dir) / "result.json", setup));
    return results;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::is_regular_file(e.path() / "result.json")) files.push_back(e.path() / "result.json");
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) results.push_back(ReadResult(f, setup));
  if (results.empty()) throw InputError("--result " + dir + " holds no result.json (run handeye calibrate first)");
  return results;
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

int Run(const EvaluateArgs& args_in, std::ostream& out) {
  EvaluateArgs args = args_in;
  if (!args.output.given()) args.output.out = (fs::path(args.result) / "evaluation.json").string();
  RunInputs inputs;
  inputs.AddFolder(args.data.dataset, "--dataset");
  inputs.AddResultFolder(args.result, "--result");
  if (!args.tcp.empty()) inputs.AddFile(args.tcp, "--tcp");
  CheckFileOutput(args.output, inputs);
  const io::Dataset dataset = io::LoadDataset(args.data.dataset, args.data.ToLoadOptions());
  evaluation::FixedPointObservations train;
  try {
    train = evaluation::BuildFixedPointObservations(dataset);
  } catch (const evaluation::ObservationError& e) {
    throw InputError(e.what());
  }
  // Test samples: DIR/test (written by simulate --scenario yang2025), else the calibration samples.
  const fs::path test_dir = fs::path(dataset.dir) / "test";
  std::string test_source = "the calibration samples (no test/ folder)";
  evaluation::FixedPointObservations test = train;
  if (fs::is_directory(test_dir)) {
    const io::Dataset test_ds = io::LoadDataset(test_dir.string(), args.data.ToLoadOptions());
    try {
      test = evaluation::BuildFixedPointObservations(test_ds);
    } catch (const evaluation::ObservationError& e) {
      throw InputError(e.what());
    }
    test_source = test_dir.string();
  }

  // True points, world frame (base for eye-in-hand, flange for eye-to-hand).
  std::map<int, Eigen::Vector3d> truth_points;
  std::string truth_source;
  if (!args.tcp.empty()) {
    if (dataset.setup != Setup::kEyeInHand) throw InputError("--tcp gives a point in the base frame: eye-in-hand datasets only");
    truth_points[args.point_id] = io::ReadTcpYaml(args.tcp).p_in_base_m;
    truth_source = args.tcp + " (point " + std::to_string(args.point_id) + ")";
  } else {
    truth_points = evaluation::TruePointsOf(dataset, train.point_source == "point files", &truth_source);
  }
  if (truth_points.empty() && args.tcp.empty() && !args.ground_truth_free) {
    throw InputError("no true point for " + dataset.dir +
                     ": give --tcp FILE (the output of handeye tcp) or a dataset with truth.yaml "
                     "(points_in_base, or base_from_target and the board), or pass --ground-truth-free "
                     "for the spread and cross-validation only");
  }
  const int ref_id = truth_points.count(args.point_id) || truth_points.empty() ? args.point_id : truth_points.begin()->first;
  if (!args.tcp.empty() || !truth_points.empty()) {
    bool seen = false;
    for (const FixedPointSample& s : test.samples)
      for (const PointObservation& p : s.points) seen = seen || p.point_id == ref_id;
    if (!seen) throw InputError("no test sample sees point " + std::to_string(ref_id) + " (" + test_source + ")");
  }

  const std::vector<LoadedResult> results = ReadResults(args.result, dataset.setup);
  evaluation::CrossValidationOptions cv_options;
  cv_options.folds = args.folds;
  std::string why;
  if (!cv_options.IsValid(&why)) throw InputError("--folds: " + why);
  SolverOptions solver_options;
  solver_options.setup = dataset.setup;
  args.noise.Apply(dataset.camera, &solver_options);

  nlohmann::json methods = nlohmann::json::array();
  std::ostringstream table;
  table << std::fixed << std::setprecision(3);
  table << "evaluation of " << args.result << " on " << dataset.dir << "\n";
  if (!truth_points.empty()) table << "true point: " << truth_source << "; test samples: " << test_source << "\n";
  table << std::left << std::setw(20) << "method" << std::right << std::setw(7) << "n" << std::setw(11)
        << "mean [mm]" << std::setw(12) << "var [mm2]" << std::setw(10) << "max [mm]" << std::setw(28)
        << "P_B range x/y/z [mm]" << std::setw(10) << "R [deg]" << std::setw(9) << "t [mm]" << std::setw(13)
        << "spread [mm]" << std::setw(10) << "cv [mm]" << "\n";
  for (const LoadedResult& r : results) {
    nlohmann::json j = {{"method", r.method}, {"result", r.dir}, {"status", r.status}, {"usable", r.usable}};
    table << std::left << std::setw(20) << r.method << std::right;
    if (!r.usable) {
      j["message"] = r.message;
      methods.push_back(j);
      table << "  not usable: " << r.message << "\n";
      continue;
    }
    std::ostringstream row;
    row << std::fixed << std::setprecision(3);
    if (!truth_points.empty()) {
      const evaluation::PointAccuracy acc =
          evaluation::PointAccuracyOf(test.samples, truth_points, ref_id, r.mount, dataset.setup);
      nlohmann::json per_sample = nlohmann::json::array();
      for (const evaluation::PointPrediction& p : acc.samples)
        per_sample.push_back({{"id", p.id}, {"p_in_base_m", Vec(p.p_in_world_m)}, {"distance_m", p.distance_m}});
      const double mean = acc.mean_distance_m, var = acc.variance_m2, max = acc.max_distance_m;
      const Eigen::Vector3d m = acc.mean_m, sd = acc.std_m;
      const std::size_t n_seen = acc.samples.size();
      const Eigen::Vector3d range = acc.range_m;
      j["point_accuracy"] = {{"point_id", ref_id}, {"true_p_in_base_m", Vec(truth_points.at(ref_id))},
                             {"test_samples", test_source}, {"samples", per_sample},
                             {"mean_distance_m", mean}, {"variance_mm2", var * 1e6},
                             {"max_distance_m", max},
                             {"p_in_base_mean_m", Vec(m)}, {"p_in_base_std_m", Vec(sd)},
                             {"p_in_base_range_m", Vec(range)},
                             {"all_points_mean_distance_m", acc.all_points_mean_distance_m},
                             {"all_points_count", acc.all_points_count}};
      row << std::setw(7) << n_seen << std::setw(11) << 1000.0 * mean << std::setw(12) << var * 1e6
          << std::setw(10) << 1000.0 * max << std::setw(28)
          << [&] {
               std::ostringstream os;
               os << std::fixed << std::setprecision(2) << 1000.0 * range.x() << "/" << 1000.0 * range.y()
                  << "/" << 1000.0 * range.z();
               return os.str();
             }();
    } else {
      row << std::setw(7) << "-" << std::setw(11) << "-" << std::setw(12) << "-" << std::setw(10) << "-"
          << std::setw(28) << "-";
    }
    if (dataset.truth) {
      const Pose& x = dataset.setup == Setup::kEyeInHand ? dataset.truth->flange_from_cam : dataset.truth->base_from_cam;
      const double rot = RotationDistanceRad(r.mount, x) * kDegPerRad;
      const double trans = TranslationDistanceM(r.mount, x);
      j["error_vs_truth"] = {{"rotation_deg", rot}, {"translation_m", trans}};
      row << std::setw(10) << rot << std::setw(9) << 1000.0 * trans;
    } else {
      row << std::setw(10) << "-" << std::setw(9) << "-";
    }
    const evaluation::SpreadSummary spread = evaluation::FixedPointSpread(train.samples, r.mount, dataset.setup);
    j["point_spread"] = {{"samples", train.samples.size()}, {"mean_distance_m", spread.mean_distance_m},
                         {"max_distance_m", spread.max_distance_m}, {"rms_distance_m", spread.rms_distance_m}};
    row << std::setw(13) << 1000.0 * spread.mean_distance_m;
    const MethodInfo* info = FindMethod(r.method);
    if (info && info->input == MethodInput::kFixedPoints) {
      const evaluation::CrossValidationResult cv =
          evaluation::CrossValidate(train.samples, info->solve_points, solver_options, cv_options);
      j["cross_validation"] = {{"ok", cv.ok}, {"message", cv.message}, {"folds", cv.folds},
                               {"failed_folds", cv.failed_folds}, {"predictions", cv.errors_m.size()},
                               {"mean_m", cv.mean_m}, {"rms_m", cv.rms_m}, {"max_m", cv.max_m}};
      if (cv.ok) row << std::setw(10) << 1000.0 * cv.mean_m;
      else row << std::setw(10) << "failed";
    } else {
      j["cross_validation"] = {{"ok", false}, {"message", info ? "target-pose method: not cross-validated on points" : "unknown method"}};
      row << std::setw(10) << "-";
    }
    methods.push_back(j);
    table << row.str() << "\n";
  }
  table << "n: test samples seeing the point; mean/var/max: distance of each predicted P_B to the true "
           "point (Table 2); range: max - min of P_B per axis (Fig. 8); R, t: error of X against "
           "truth.yaml; spread: mean distance of the calibration samples' predictions to their mean; cv: "
        << cv_options.folds << "-fold prediction error\n";

  const nlohmann::json doc = {{kOutputSignature, "handeye evaluate"}, {"dataset", dataset.dir}, {"result", args.result},
                              {"truth", truth_source}, {"tool_version", Version()},
                              {"folds", cv_options.folds}, {"methods", methods}};
  OutputFile out_file(args.output, inputs);
  out_file.Write(doc.dump(2) + "\n");
  out << table.str() << "written to " << args.output.out << "\n";
  return kExitOk;
}

}  // namespace

Runner AddEvaluate(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* sub = app.add_subcommand("evaluate", "Accuracy of calibration results at the fixed points (Table 2 of seed 000)");
  sub->add_option("--dataset", args->data.dataset, "Dataset folder the results were calibrated on")->required();
  sub->add_option("--result", args->result, "Output folder of handeye calibrate (or one method's folder)")->required();
  sub->add_option("--tcp", args->tcp, "True point in the base frame: the tcp.yaml of handeye tcp");
  sub->add_option("--point-id", args->point_id, "Point id the true point belongs to (default 0, seed 000's P)");
  args->output.Register(sub, "evaluate", "evaluation.json to write (default RESULT/evaluation.json)", /*required=*/false);
  sub->add_option("--folds", args->folds, "Folds of the cross-validation (default 5)");
  sub->add_flag("--ground-truth-free", args->ground_truth_free, "Without a true point: spread and cross-validation only");
  args->data.Register(sub);
  args->noise.Register(sub);
  return [args](std::ostream& out, std::ostream&) { return Run(*args, out); };
}

}  // namespace handeye::cli
