// handeye compare: every method on every dataset (and/or a Monte Carlo scenario), one report
// folder out (docs/REPORT.md): index.html, report.md, summary.json, CSV tables, SVG plots and each
// method's result.json. Progress goes to stderr when it is a terminal.
#include <unistd.h>

#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>

#include "check.h"
#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/monte_carlo.h"
#include "handeye/evaluation/repeatability.h"
#include "handeye/io/file_util.h"
#include "handeye/report/compare_report.h"

namespace handeye::cli {
namespace {

namespace fs = std::filesystem;

struct CompareArgs {
  std::vector<std::string> datasets;
  std::string methods = "all";
  OutputFlags output;
  std::string board, square, target, setup;
  bool from_images = false, calibrate_intrinsics = false;
  int folds = 5;
  PointNoiseFlags noise;
  ReprojectionFlags reprojection;  // the reprojection method's options, as for calibrate
  // Monte Carlo.
  std::string scenario;
  int trials = 200;
  std::string noise_levels = "0.5,1,2";
  std::uint64_t seed = 1;
  int samples = 20;
  std::string points = "0";
  int outliers = 2;
  bool progress = false, no_progress = false;
  // Seed 002 repeatability (jia2024 scenario): runs, 0 for none.
  int repeatability_runs = 0;
  bool no_check = false;  // skip the convention check of each dataset (check.h)
};

std::vector<double> ParseList(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      values.push_back(v);
    } catch (const std::exception&) {
      throw InputError(flag + ": '" + item + "' is not a number (expected a comma-separated list such as 0.5,1,2)");
    }
  }
  if (values.empty()) throw InputError(flag + " is empty");
  return values;
}

// Rewrites a progress line in place on a terminal; says nothing otherwise.
evaluation::ProgressCallback ProgressPrinter(std::ostream& err, bool enabled, const std::string& stage) {
  if (!enabled) return {};
  return [&err, stage](const evaluation::Progress& p) {
    err << "\r\033[K" << stage << " [" << p.done << "/" << p.total << "] " << p.what << (p.done == p.total ? "\n" : "")
        << std::flush;
  };
}

// One --dataset value: DIR, or DIR,key=value,... with options for that dataset only (datasets
// with different boards in one report). A value that is an existing folder is always a plain DIR.
struct DatasetSpec {
  std::string dir;
  DatasetFlags flags;
  bool from_images = false, calibrate_intrinsics = false;
  std::map<std::string, std::string> skip;  // method -> reason
};

DatasetSpec ParseDatasetSpec(const std::string& text, const CompareArgs& a) {
  DatasetSpec spec;
  spec.flags.board = a.board;
  spec.flags.square = a.square;
  spec.flags.target = a.target;
  spec.flags.setup = a.setup;
  spec.from_images = a.from_images;
  spec.calibrate_intrinsics = a.calibrate_intrinsics;
  std::vector<std::string> items;
  if (fs::is_directory(text)) {
    items = {text};
  } else {
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) items.push_back(item);
  }
  spec.dir = items.empty() ? text : items.front();
  const std::string where = "--dataset '" + text + "': ";
  for (std::size_t k = 1; k < items.size(); ++k) {
    const std::string& item = items[k];
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    const bool has_value = eq != std::string::npos && !value.empty();
    if ((key == "board" || key == "square" || key == "setup" || key == "skip" || key == "target") && !has_value)
      throw InputError(where + "'" + key + "' needs a value (" + key + "=...)");
    // A dataset's own target replaces the command-line one, chessboard facts or one line.
    if (key == "board" || key == "square") {
      (key == "board" ? spec.flags.board : spec.flags.square) = value;
      spec.flags.target.clear();
    } else if (key == "target") {
      spec.flags.target = value;
      spec.flags.board.clear();
      spec.flags.square.clear();
    } else if (key == "setup") spec.flags.setup = value;
    else if (key == "calibrate-intrinsics" && eq == std::string::npos) spec.calibrate_intrinsics = true;
    else if (key == "from-images" && eq == std::string::npos) spec.from_images = true;
    else if (key == "skip") {
      if (!FindMethod(value)) throw InputError(where + "skip: unknown method '" + value + "' (handeye methods lists them)");
      spec.skip[value] = "skipped on this dataset by the command line (--dataset ...,skip=" + value + ")";
    } else {
      throw InputError(where + "unknown dataset option '" + item +
                       "' (known: board=COLSxROWS, square=LENGTH, target=TARGET, setup=eye-in-hand|eye-to-hand, calibrate-intrinsics, "
                       "from-images, skip=METHOD)");
    }
  }
  return spec;
}

std::string CommandLine(const CompareArgs& a) {
  std::ostringstream c;
  c << "handeye compare";
  for (const std::string& d : a.datasets) c << " --dataset " << d;
  if (!a.scenario.empty())
    c << " --scenario " << a.scenario << " --trials " << a.trials << " --noise " << a.noise_levels << " --seed " << a.seed;
  c << " --methods " << a.methods << a.reprojection.GivenText() << " --out " << a.output.out;
  return c.str();
}

int Run(const CompareArgs& args, std::ostream& out, std::ostream& err) {
  if (args.datasets.empty() && args.scenario.empty())
    throw InputError("give at least one --dataset DIR, or --scenario yang2025 for a Monte Carlo run");
  const std::vector<const MethodInfo*> methods = SelectMethods(args.methods);
  // Flags first: a bad value is reported before any file is read.
  const ReprojectionOptions reprojection_options = args.reprojection.Apply("--methods " + args.methods, methods);
  std::string why;
  if (!report::GnuplotAvailable(&why)) {
    err << "handeye compare: " << why << "\n";
    return kExitInternal;
  }
  const bool show = args.progress || (!args.no_progress && isatty(STDERR_FILENO));

  report::CompareReport rep;
  rep.tool_version = Version();
  rep.command = CommandLine(args);
  evaluation::CompareOptions options;
  options.observations.from_images = args.from_images;
  options.crossval.folds = args.folds;
  if (!options.crossval.IsValid(&why)) throw InputError("--folds: " + why);
  std::vector<DatasetSpec> specs;  // all parsed first: a bad option fails before any work
  std::vector<std::pair<std::string, nlohmann::json>> checks;  // per dataset: the convention check
  for (const std::string& text : args.datasets) specs.push_back(ParseDatasetSpec(text, args));
  RunInputs inputs;
  for (const DatasetSpec& spec : specs) inputs.AddFolder(spec.dir, "--dataset");
  CheckFolderOutput(args.output, inputs);
  for (const DatasetSpec& spec : specs) {
    DatasetFlags flags = spec.flags;
    flags.dataset = spec.dir;
    const io::Dataset dataset = io::LoadDataset(spec.dir, flags.ToLoadOptions());
    SolverOptions solver_options;
    args.noise.Apply(dataset.camera, &solver_options);
    solver_options.reprojection = reprojection_options;
    evaluation::CompareOptions one = options;
    one.observations.from_images = spec.from_images;
    one.observations.calibrate_intrinsics = spec.calibrate_intrinsics;
    one.skip = spec.skip;
    if (!args.no_check) {
      one.before_solving = [&checks](const io::Dataset& d, const evaluation::DatasetInputs& in) {
        const CheckOutcome c = RunConventionCheck(d, in);
        StopIfInconsistent(c, d, "compare", "--no-check");
        checks.emplace_back(std::filesystem::path(d.dir).lexically_normal().filename().string(), ConventionCheckJson(c, d));
      };
    }
    try {
      rep.datasets.push_back(evaluation::CompareOnDataset(dataset, methods, solver_options, one,
                                                          ProgressPrinter(err, show, "compare")));
    } catch (const evaluation::ObservationError& e) {
      throw InputError(e.what());
    }
  }
  if (!args.scenario.empty()) {
    evaluation::MonteCarloOptions mc;
    mc.scenario = args.scenario;
    mc.trials = args.trials;
    mc.seed = args.seed;
    mc.reprojection = reprojection_options;
    mc.noise_levels = ParseList(args.noise_levels, "--noise");
    mc.scene.train_samples = args.samples;
    mc.scene.outlier_count = args.outliers;
    if (args.points == "all") mc.scene.point_ids = sim::AllCornerIds(mc.scene.board);
    else mc.scene.point_ids = {static_cast<int>(ParseList(args.points, "--points").front())};
    if (!mc.IsValid(&why)) throw InputError("--scenario/--trials/--noise: " + why);
    try {
      sim::ValidateYang2025Options(mc.scene);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    rep.monte_carlo = evaluation::RunMonteCarlo(methods, mc, ProgressPrinter(err, show, "monte carlo"));
  }

  if (args.repeatability_runs < 0) throw InputError("--repeatability-runs must be >= 0, got " + std::to_string(args.repeatability_runs));
  if (args.repeatability_runs > 0) {
    evaluation::RepeatabilityOptions ro;
    ro.runs = args.repeatability_runs;
    ro.seed = args.seed;
    const std::string source = "handeye repeatability --scenario jia2024 --runs " + std::to_string(ro.runs) +
                               " --seed " + std::to_string(ro.seed) + " (the same run, inside compare)";
    const evaluation::RepeatabilityResult rr = evaluation::RunRepeatability(ro);
    rep.repeatability = report::RepeatabilityTables(rr, source);
    rep.touch_points = report::TouchPointErrorsOf(rr, source);
    out << "repeatability jia2024: " << ro.methods.size() << " methods x " << ro.runs << " runs\n";
  }

  OutputFolder staged(args.output, inputs);
  report::WriteCompareReport(rep, staged.path());
  if (!checks.empty()) {
    fs::create_directories(fs::path(staged.path()) / "checks");
    for (const auto& [name, j] : checks)
      io::WriteFileAtomic((fs::path(staged.path()) / "checks" / (name + ".json")).string(), j.dump(2) + "\n");
  }
  staged.Commit();

  // The short version on stdout: per dataset, which methods ran and the best of each column.
  for (const evaluation::DatasetComparison& d : rep.datasets) {
    int ran = 0, usable = 0;
    for (const evaluation::MethodRun& r : d.runs) {
      ran += r.ran;
      usable += r.ran && r.result.usable();
    }
    out << "dataset " << d.dataset_dir << ": " << usable << " of " << d.runs.size() << " methods usable";
    if (ran < static_cast<int>(d.runs.size())) out << ", " << d.runs.size() - ran << " not applicable";
    out << "\n";
  }
  if (rep.monte_carlo)
    out << "monte carlo " << rep.monte_carlo->options.scenario << ": " << rep.monte_carlo->methods.size() << " methods x "
        << rep.monte_carlo->levels.size() << " noise levels x " << rep.monte_carlo->options.trials << " trials in "
        << std::fixed << std::setprecision(1) << rep.monte_carlo->elapsed_s << " s\n";
  const fs::path index = fs::path(staged.target()) / "index.html";
  out << "report: " << index.string() << "\n";
  return kExitOk;
}

}  // namespace

Runner AddCompare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand("compare", "Compare every method on datasets and/or a Monte Carlo scenario: HTML report");
  sub->add_option("--dataset", args->datasets,
                  "Dataset folder (repeatable); DIR,board=9x6,square=26.2mm,target=...,setup=...,calibrate-intrinsics,from-images,"
                  "skip=METHOD sets options for that dataset only");
  args->output.Register(sub, "compare", "Report folder: index.html, report.md, summary.json, CSV, plots/");
  sub->add_option("--methods,--method", args->methods, "Comma-separated method names or 'all' (default)");
  sub->add_option("--board", args->board, "Chessboard inner corners COLSxROWS for every dataset, e.g. 9x6");
  sub->add_option("--square", args->square, "Chessboard square size for every dataset, metres or with unit");
  sub->add_option("--target", args->target, "Any target for every dataset, in one line (docs/DETECTION.md), instead of --board/--square");
  sub->add_option("--setup", args->setup, "eye-in-hand | eye-to-hand for every dataset");
  sub->add_flag("--from-images", args->from_images, "Detect the target in the images even where pose_cPo files exist");
  sub->add_flag("--calibrate-intrinsics", args->calibrate_intrinsics,
                "Calibrate the intrinsics from each dataset's images first (datasets without a camera file)");
  sub->add_option("--folds", args->folds, "Folds of the k-fold prediction error (default 5)");
  args->noise.Register(sub);
  args->reprojection.Register(sub);
  sub->add_option("--scenario", args->scenario, "Monte Carlo on a simulated scenario: yang2025 (seed 000)");
  sub->add_option("--trials", args->trials, "Monte Carlo trials per noise level (default 200)");
  sub->add_option("--noise", args->noise_levels,
                  "Monte Carlo noise levels, comma-separated multiples of the D405 noise (2.5 mm depth at 0.5 m, 0.3 px); default 0.5,1,2");
  sub->add_option("--seed", args->seed, "Monte Carlo seed (default 1)");
  sub->add_option("--samples", args->samples, "Monte Carlo training samples per trial (default 20)");
  sub->add_option("--points", args->points, "Monte Carlo corner ids measured per sample: one id (default 0, the paper's P) or 'all'");
  sub->add_option("--outliers", args->outliers, "Monte Carlo outlier samples per trial (default 2, as in the paper)");
  sub->add_option("--repeatability-runs", args->repeatability_runs,
                  "Seed 002 Tables 1-2: this many repeated calibrations of the jia2024 scenario (grid, "
                  "opencv-tsai, opencv-park; default 0: none)");
  sub->add_flag("--no-check", args->no_check, "Skip the convention check of each dataset (handeye check)");
  sub->add_flag("--progress", args->progress, "Show progress on stderr even when it is not a terminal");
  sub->add_flag("--no-progress", args->no_progress, "Never show progress");
  return [args](std::ostream& out, std::ostream& err) { return Run(*args, out, err); };
}

}  // namespace handeye::cli
