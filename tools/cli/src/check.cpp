// handeye check: is the data what it says it is? (evaluation/convention_check.h, docs/CLI.md)
#include "check.h"

#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/evaluation/convention_input.h"
#include "handeye/io/file_util.h"
#include "handeye/io/pose_source.h"
#include "handeye/solvers/registry.h"
#include "plan_next.h"

namespace handeye::cli {
namespace {

std::string Fixed(double v, int precision) {
  if (v < 0) return "-";
  std::ostringstream os;
  os << std::fixed << std::setprecision(precision) << v;
  return os.str();
}

std::string Score(double v) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  if (v >= 1e4) os << std::scientific << std::setprecision(1) << v;
  else os << std::fixed << std::setprecision(1) << v;
  return os.str();
}

// The manifest lines that make the best reading the declared one, or why none can.
std::string FixText(const evaluation::ConventionCheckResult& r, const io::Dataset& ds) {
  const evaluation::CandidateScore& best = *r.best();
  std::ostringstream os;
  if (best.shift != 0) {
    os << "the robot pose of each sample fits the target pose of the sample " << std::abs(best.shift) << " "
       << (best.shift > 0 ? "after" : "before")
       << " it: the files are paired by id, so an image, a pose file or a table row is misnumbered (e.g. a row or an "
          "image left out after a failed capture); renumber them, no manifest key can re-pair them\n";
    if (best.robot == ds.robot_reading || best.robot.inverted != ds.robot_reading.inverted) return os.str();
  }
  const PoseReading& declared = ds.robot_reading;
  PoseReading same_direction = best.robot;
  same_direction.inverted = declared.inverted;
  const bool only_direction = same_direction == declared;
  os << "write in dataset.yaml (docs/FORMATS.md section 3.1):\n" << io::FormatReadingLines(best.robot, io::PoseRole::kRobot);
  if (best.robot.inverted != declared.inverted) {
    // Target poses from files (pose_cPo, target_poses:) may be the inverted ones; from images not.
    const bool target_files = std::any_of(ds.samples.begin(), ds.samples.end(),
                                          [](const io::DatasetSample& s) { return s.cam_from_target.has_value(); });
    if (target_files && only_direction)
      os << "or, if the robot poses are right and the target poses are inverted:\ntarget_poses:\n  direction: "
         << io::DirectionName(io::PoseRole::kTarget, true) << "\n";
    os << "or, if the camera is fixed and the robot carries the target: setup: "
       << (ds.setup == Setup::kEyeInHand ? "eye-to-hand" : "eye-in-hand") << " (inverted robot poses are the other setup's data)\n";
  }
  return os.str();
}

}  // namespace

CheckOutcome RunConventionCheck(const io::Dataset& dataset, const evaluation::DatasetInputs& inputs) {
  CheckOutcome out;
  evaluation::ConventionCheckInput in;
  if (inputs.poses && inputs.poses->samples.size() >= 3) {
    in = evaluation::CheckInputFromTargets(dataset, *inputs.poses);
  } else if (inputs.points) {
    std::string why;
    in = evaluation::CheckInputFromPoints(dataset, *inputs.points, &why);
    if (!why.empty()) {
      out.not_run = why;
      return out;
    }
  } else {
    out.not_run = inputs.no_poses.empty() ? "no target poses and no points" : inputs.no_poses;
    return out;
  }
  out.result = evaluation::CheckConventions(in);
  out.ran = out.result.verdict != evaluation::CheckVerdict::kNotCheckable || !out.result.ranked.empty();
  if (!out.ran) out.not_run = out.result.message;
  return out;
}

std::string ConventionCheckSummary(const CheckOutcome& c) {
  if (!c.ran) return "convention check: not run: " + c.not_run;
  std::ostringstream os;
  os << "convention check: " << ToString(c.result.verdict) << ": " << c.result.message;
  return os.str();
}

std::string FormatConventionCheck(const CheckOutcome& c, const io::Dataset& ds, int rows) {
  std::ostringstream os;
  os << ConventionCheckSummary(c) << "\n";
  if (!c.ran) return os.str();
  const evaluation::ConventionCheckResult& r = c.result;
  os << "declared: " << ds.robot_reading.Describe() << " (" << ds.robot_reading_source << "), " << ToString(ds.setup)
     << "; " << r.samples << " samples with a target pose\n";
  os << "measured noise (smallest residual of any reading): angle " << Fixed(r.angle_noise_deg, 4) << " deg, pitch "
     << Fixed(1000 * r.pitch_noise_m, 3) << " mm, fit " << Fixed(1000 * r.fit_translation_noise_m, 3) << " mm / "
     << Fixed(r.fit_rotation_noise_deg, 4) << " deg; consistent: score <= " << r.options.consistent_ratio
     << ", clearly inconsistent: > " << r.options.inconsistent_ratio << "\n";
  os << "rank  candidate                                                angle[deg]  pitch[mm]  fit[mm]  fit[deg]  pairs     score\n";
  auto row = [&](std::size_t k) {
    const evaluation::CandidateScore& s = r.ranked[k];
    std::ostringstream line;
    line << std::setw(4) << k + 1 << "  " << (s.declared ? "* " : "  ") << std::left << std::setw(55) << s.label.substr(0, 55)
         << std::right;
    if (!s.readable) {
      line << "  cannot read the values: " << s.unreadable;
    } else {
      line << std::setw(11) << Fixed(s.angle_residual_deg, 3) << std::setw(11) << Fixed(s.pitch_residual_m < 0 ? -1 : 1000 * s.pitch_residual_m, 2)
           << std::setw(9) << Fixed(s.fitted ? 1000 * s.fit_translation_m : -1, 2) << std::setw(10) << Fixed(s.fitted ? s.fit_rotation_deg : -1, 3)
           << std::setw(5) << s.consistent_pairs << "/" << std::left << std::setw(4) << s.pairs << std::right << std::setw(9) << Score(s.score);
    }
    os << line.str() << "\n";
  };
  const std::size_t shown = std::min<std::size_t>(r.ranked.size(), static_cast<std::size_t>(rows));
  for (std::size_t k = 0; k < shown; ++k) row(k);
  if (r.declared_index >= static_cast<int>(shown)) {
    os << "   ...\n";
    row(static_cast<std::size_t>(r.declared_index));
  }
  os << "(* = declared; " << r.ranked.size() << " candidates; margin runner-up/best " << Score(r.margin) << ")\n";
  os << "excitation: " << r.excitation.advice << "\n";
  for (const std::string& t : r.cannot_tell) os << "cannot tell: " << t << "\n";
  if (r.verdict == evaluation::CheckVerdict::kInconsistent) os << FixText(r, ds);
  return os.str();
}

nlohmann::json ConventionCheckJson(const CheckOutcome& c, const io::Dataset& ds) {
  nlohmann::json j = {{"ran", c.ran}};
  if (!c.ran) {
    j["not_run"] = c.not_run;
    return j;
  }
  const evaluation::ConventionCheckResult& r = c.result;
  j["verdict"] = ToString(r.verdict);
  j["message"] = r.message;
  j["declared"] = {{"reading", ds.robot_reading.Describe()}, {"source", ds.robot_reading_source}, {"setup", ToString(ds.setup)}};
  j["samples"] = r.samples;
  j["margin"] = r.margin;
  j["noise"] = {{"angle_deg", r.angle_noise_deg}, {"pitch_m", r.pitch_noise_m}, {"fit_translation_m", r.fit_translation_noise_m},
                {"fit_rotation_deg", r.fit_rotation_noise_deg}};
  j["thresholds"] = {{"consistent_ratio", r.options.consistent_ratio}, {"inconsistent_ratio", r.options.inconsistent_ratio}};
  nlohmann::json cands = nlohmann::json::array();
  for (const evaluation::CandidateScore& s : r.ranked) {
    nlohmann::json e = {{"candidate", s.label}, {"shift", s.shift}, {"declared", s.declared}, {"readable", s.readable}};
    if (!s.readable) {
      e["unreadable"] = s.unreadable;
    } else {
      e["angle_residual_deg"] = s.angle_residual_deg;
      e["pitch_residual_m"] = s.pitch_residual_m;
      e["pairs"] = s.pairs;
      e["pitch_pairs"] = s.pitch_pairs;
      e["consistent_pairs"] = s.consistent_pairs;
      e["fitted"] = s.fitted;
      if (s.fitted) {
        e["fit_translation_m"] = s.fit_translation_m;
        e["fit_rotation_deg"] = s.fit_rotation_deg;
      } else {
        e["fit_message"] = s.fit_message;
      }
      e["score"] = std::isfinite(s.score) ? nlohmann::json(s.score) : nlohmann::json(nullptr);
    }
    cands.push_back(e);
  }
  j["candidates"] = cands;
  const evaluation::Excitation& x = r.excitation;
  j["excitation"] = {{"pairs", x.pairs}, {"median_angle_deg", x.median_angle_deg}, {"max_angle_deg", x.max_angle_deg},
                     {"rms_about_camera_axes_deg", {x.rms_about_axis_deg.x(), x.rms_about_axis_deg.y(), x.rms_about_axis_deg.z()}},
                     {"principal_rms_deg", {x.principal_rms_deg.x(), x.principal_rms_deg.y(), x.principal_rms_deg.z()}},
                     {"every_axis", x.every_axis}, {"advice", x.advice}};
  j["cannot_tell"] = r.cannot_tell;
  if (r.verdict == evaluation::CheckVerdict::kInconsistent) j["fix"] = FixText(r, ds);
  return j;
}

void StopIfInconsistent(const CheckOutcome& c, const io::Dataset& ds, const std::string& command, const std::string& override_flag) {
  if (!c.ran || c.result.verdict != evaluation::CheckVerdict::kInconsistent) return;
  throw InputError("the robot poses do not fit their declared reading, " + ds.robot_reading.Describe() + " (" +
                   ds.robot_reading_source + "); " + command +
                   " stopped before solving (" + override_flag + " skips the check):\n" + FormatConventionCheck(c, ds));
}

namespace {

struct CheckArgs {
  DatasetFlags data;
  OutputFlags output;  // optional: check.json
  std::string intrinsics;
  bool calibrate_intrinsics = false;
  bool from_images = false;
  int rows = 10;
  std::string tolerance;  // "0.1deg,0.5mm" (plan_next.h)
};

// The 1-sigma a calibration of the recording would have (the planner's default method, run with
// its defaults), and the tolerance verdict when one is given.
std::string PredictedSigmaText(const io::Dataset& dataset, const evaluation::ObservationOptions& options,
                               const evaluation::DatasetInputs& inputs, const std::optional<Tolerance>& tolerance,
                               nlohmann::json* json) {
  std::string why;
  const MethodInfo* m = DefaultPlanMethod(inputs, &why);
  // Without corner pixels the fixed points may come from the target poses and the board (which
  // the check itself does not need).
  evaluation::DatasetInputs with_points;
  if (m == nullptr || (m->input == MethodInput::kFixedPoints && !inputs.points)) {
    try {
      with_points = evaluation::PrepareInputs(dataset, options, inputs.poses.has_value(), true);
      m = DefaultPlanMethod(with_points, &why);
    } catch (const evaluation::ObservationError& e) {
      why += std::string(" (") + e.what() + ")";
    }
  }
  const evaluation::DatasetInputs& in = with_points.points ? with_points : inputs;
  if (!m) {
    (*json)["not_available"] = why;
    return "1-sigma: not available: " + why + "\n";
  }
  SolverOptions so;
  so.setup = dataset.setup;
  // As calibrate's defaults (PointNoiseFlags): the focal length of the intrinsics used.
  PointNoiseFlags{}.Apply(in.poses && in.poses->camera ? in.poses->camera : dataset.camera, &so);
  const std::string not_run = evaluation::WhyNotRun(*m, in, so);
  if (!not_run.empty()) {
    (*json)["not_available"] = m->name + ": " + not_run;
    return "1-sigma: not available: " + m->name + ": " + not_run + "\n";
  }
  const HandEyeResult r = evaluation::RunMethod(*m, in, so);
  std::ostringstream os;
  if (!r.usable() || !r.uncertainty.available) {
    const std::string text = m->name + ": " + (r.usable() ? r.uncertainty.message : r.message);
    (*json)["not_available"] = text;
    return "1-sigma: not available: " + text + "\n";
  }
  os << "1-sigma (" << m->name << " with its defaults, if calibrated now): rotation " << Fixed(r.uncertainty.rotation_sigma_deg, 4)
     << " deg, translation " << Fixed(1000.0 * r.uncertainty.translation_sigma_m, 3) << " mm\n";
  (*json)["method"] = m->name;
  (*json)["rotation_sigma_deg"] = r.uncertainty.rotation_sigma_deg;
  (*json)["translation_sigma_mm"] = 1000.0 * r.uncertainty.translation_sigma_m;
  if (tolerance) {
    const std::optional<PlanOnData> p = ModelOfResult(*m, r, in, so, &why);
    if (!p) {
      os << "tolerance " << tolerance->Text() << ": " << why << "\n";
    } else {
      const ToleranceVerdict v = JudgeTolerance(*p, ReachablePoses(dataset), *tolerance, dataset.dir);
      os << v.line << "\n";
      (*json)["tolerance"] = v.json;
    }
  }
  return os.str();
}

int Run(const CheckArgs& args, std::ostream& out) {
  if (args.rows < 1) throw InputError("--rows must be at least 1");
  std::optional<Tolerance> tolerance;
  if (!args.tolerance.empty()) tolerance = ParseToleranceFlag(args.tolerance);
  RunInputs inputs_read;
  inputs_read.AddFolder(args.data.dataset, "--dataset");
  if (!args.intrinsics.empty()) inputs_read.AddFile(args.intrinsics, "--intrinsics");
  if (args.output.given()) CheckFolderOutput(args.output, inputs_read);
  const io::Dataset dataset = io::LoadDataset(args.data.dataset, args.data.ToLoadOptions());
  evaluation::ObservationOptions o;
  o.from_images = args.from_images;
  o.calibrate_intrinsics = args.calibrate_intrinsics;
  if (!args.intrinsics.empty()) o.camera = LoadIntrinsicsFile(args.intrinsics);
  const bool any_target = std::any_of(dataset.samples.begin(), dataset.samples.end(),
                                      [](const io::DatasetSample& s) { return s.cam_from_target || !s.image_path.empty(); });
  evaluation::DatasetInputs inputs;
  try {
    inputs = evaluation::PrepareInputs(dataset, o, any_target, dataset.samples_with_points > 0);
  } catch (const evaluation::ObservationError& e) {
    throw InputError(e.what());
  }
  const CheckOutcome check = RunConventionCheck(dataset, inputs);
  out << "dataset " << dataset.dir << " (" << dataset.layout << ", " << ToString(dataset.setup) << "): " << dataset.samples.size()
      << " samples\n";
  for (const std::string& note : dataset.notes) out << "note: " << note << "\n";
  out << FormatConventionCheck(check, dataset, args.rows);
  nlohmann::json sigma_json = nlohmann::json::object();
  // A recording whose convention is wrong would only give a wrong 1-sigma.
  if (!(check.ran && check.result.verdict == evaluation::CheckVerdict::kInconsistent))
    out << PredictedSigmaText(dataset, o, inputs, tolerance, &sigma_json);
  if (args.output.given()) {
    OutputFolder staged(args.output, inputs_read);
    nlohmann::json j = ConventionCheckJson(check, dataset);
    j["predicted_sigma"] = sigma_json;
    io::WriteFileAtomic((std::filesystem::path(staged.path()) / "check.json").string(), j.dump(2) + "\n");
    staged.Commit();
    out << "check written to " << staged.target() << "/check.json\n";
  }
  return check.ran && check.result.verdict == evaluation::CheckVerdict::kInconsistent ? kExitBadInput : kExitOk;
}

}  // namespace

Runner AddCheck(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand(
      "check", "Check the robot pose conventions and the pairing against the target poses, before calibrating");
  sub->add_option("--dataset", args->data.dataset, "Dataset folder (any layout, or a dataset.yaml robot_poses block)")->required();
  args->data.Register(sub);
  args->output.Register(sub, "check", "Output folder for check.json", /*required=*/false);
  sub->add_option("--intrinsics", args->intrinsics, "Camera intrinsics file (camera.xml or OpenCV YAML)");
  sub->add_flag("--calibrate-intrinsics", args->calibrate_intrinsics, "Calibrate the intrinsics from the dataset's images first");
  sub->add_flag("--from-images", args->from_images, "Detect the target in the images even where pose_cPo files exist");
  sub->add_option("--rows", args->rows, "Candidates shown in the table (default 10)");
  sub->add_option("--tolerance", args->tolerance,
                  "Is the data enough: the 1-sigma against this (e.g. 0.1deg,0.5mm), and how many planned poses would meet it");
  return [args](std::ostream& out, std::ostream&) { return Run(*args, out); };
}

}  // namespace handeye::cli
