// Seed 002 (Jia et al.) commands: `handeye plan --method grid`, `handeye repeatability`, and the
// jia2024 branch of `handeye simulate`. docs/METHOD_JIA2024.md, docs/CLI.md.
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "plan_next.h"
#include "handeye/cli/cli.h"
#include "handeye/evaluation/repeatability.h"
#include "handeye/io/camera_files.h"
#include "handeye/io/file_util.h"
#include "handeye/io/manifest.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"
#include "handeye/sim/grid_plan.h"
#include "handeye/sim/jia2024.h"

namespace handeye::cli {
namespace fs = std::filesystem;

namespace {

std::string PlanCsv(const sim::GridPlan& plan) {
  std::ostringstream os;
  os.precision(17);
  os << "id,role,group,motion,in_view,min_margin_px,tx_m,ty_m,tz_m,tux_rad,tuy_rad,tuz_rad\n";
  for (const sim::PlannedPose& p : plan.poses) {
    const Eigen::Vector3d t = p.base_from_flange.translation();
    const Eigen::Vector3d w = LogSO3(p.base_from_flange.linear());
    os << p.id << "," << ToString(p.role) << "," << p.group << "," << p.motion << ","
       << (p.in_view ? 1 : 0) << "," << p.min_margin_px << "," << t.x() << "," << t.y() << ","
       << t.z() << "," << w.x() << "," << w.y() << "," << w.z() << "\n";
  }
  return os.str();
}

void WritePlan(const fs::path& dir, const sim::GridPlan& plan) {
  for (const sim::PlannedPose& p : plan.poses)
    io::WriteVispPoseYaml((dir / ("pose_fPe_" + p.id + ".yaml")).string(), p.base_from_flange);
  io::WriteFileAtomic((dir / "plan.csv").string(), PlanCsv(plan));
}

// ---- plan -------------------------------------------------------------------------------------

// Both modes of `handeye plan`: the grid method's motion set (--method grid --start), and the next
// poses of a recording (--next / --tolerance --dataset, plan_next.h).
struct PlanArgs {
  std::string method;
  std::string start, estimate, mount, start_target, intrinsics, board, square;
  OutputFlags output;
  std::string step = "20mm", step_x, step_y, step_z;
  int grid_half = 1;
  double beta_deg = 10.0;
  int rotation_steps = 1;
  double gamma_deg = 5.0;
  double border_px = 10.0;
  std::vector<CLI::Option*> grid_options;  // the flags of the grid mode only
  NextPlanArgs next;
};

// The names of the flags of `list` that were given, comma-separated.
std::string Given(const std::vector<CLI::Option*>& list) {
  std::string names;
  for (const CLI::Option* o : list)
    if (o->count() > 0) names += (names.empty() ? "" : ", ") + o->get_name();
  return names;
}

int RunGridPlan(const PlanArgs& a, std::ostream& out) {
  if (!a.method.empty() && a.method != "grid")
    throw InputError("--method " + a.method + ": without --next or --tolerance, plan writes the motion set of the grid "
                     "method (--method grid --start START.yaml); to plan the next poses of a recording for " + a.method +
                     ", give --next N --dataset DIR");
  const std::string next_only = Given(a.next.options);
  if (!next_only.empty())
    throw InputError(next_only + ": appl" + (next_only.find(',') == std::string::npos ? "ies" : "y") +
                     " to the next-pose plan of a recording (--next N or --tolerance, with --dataset)");
  if (a.start.empty())
    throw InputError("plan needs --next N --dataset DIR (the next poses of a recording) or --method grid --start "
                     "START.yaml (the grid method's motion set)");
  RunInputs inputs;
  for (const auto& [file, flag] : {std::pair{a.start, "--start"}, {a.estimate, "--estimate"}, {a.mount, "--mount"},
                                   {a.start_target, "--start-target"}, {a.intrinsics, "--intrinsics"}})
    if (!file.empty()) inputs.AddFile(file, flag);
  CheckFolderOutput(a.output, inputs);
  sim::GridPlanOptions o;
  o.base_from_flange_start = io::ReadVispPoseYaml(a.start, "start");
  const double step = ParseLengthFlag(a.step, "--step");
  o.step_x_m = a.step_x.empty() ? step : ParseLengthFlag(a.step_x, "--step-x");
  o.step_y_m = a.step_y.empty() ? step : ParseLengthFlag(a.step_y, "--step-y");
  o.step_z_m = a.step_z.empty() ? step : ParseLengthFlag(a.step_z, "--step-z");
  o.grid_half_count = a.grid_half;
  o.beta_deg = a.beta_deg;
  o.rotation_steps = a.rotation_steps;
  o.gamma_deg = a.gamma_deg;
  if (!a.estimate.empty()) o.estimate = io::ReadVispPoseYaml(a.estimate, "estimate");
  const bool any_view = !a.start_target.empty() || !a.intrinsics.empty() || !a.board.empty();
  if (any_view) {
    if (a.start_target.empty() || a.intrinsics.empty() || a.board.empty() || a.square.empty())
      throw InputError("the view check needs --start-target (pose_cPo at the start pose), --intrinsics, "
                       "--board and --square together");
    if (a.mount.empty() && !o.estimate)
      throw InputError("the view check needs a camera mount: --mount (nominal flange_from_cam) or --estimate");
    sim::GridViewCheck v;
    v.flange_from_cam = a.mount.empty() ? *o.estimate : io::ReadVispPoseYaml(a.mount, "mount");
    v.base_from_target = o.base_from_flange_start * v.flange_from_cam *
                         io::ReadVispPoseYaml(a.start_target, "start-target");
    v.camera = LoadIntrinsicsFile(a.intrinsics);
    ParseBoardFlag(a.board, &v.board.cols, &v.board.rows);
    v.board.square_m = ParseLengthFlag(a.square, "--square");
    v.border_px = a.border_px;
    o.view = v;
  }
  sim::GridPlan plan;
  try {
    plan = sim::MakeGridPlan(o);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  OutputFolder staged(a.output, inputs);
  WritePlan(staged.path(), plan);
  staged.Commit();
  out << "wrote " << plan.poses.size() << " planned poses (pose_fPe_<id>.yaml, plan.csv) to " << a.output.out << "\n";
  if (o.view) {
    out << plan.FlaggedCount() << " pose(s) would leave the board out of view";
    for (const auto& p : plan.poses)
      if (!p.in_view) out << " " << p.id << " (" << p.motion << ")";
    out << (plan.FlaggedCount() ? ": reduce --step / --beta-deg or move the start pose\n" : "\n");
  } else {
    out << "no view check (give --start-target, --intrinsics, --board, --square and --mount to flag poses)\n";
  }
  return kExitOk;
}

// ---- repeatability --------------------------------------------------------------------------

struct RepeatabilityArgs {
  std::string scenario = "jia2024", methods = "grid,opencv-tsai,opencv-park";
  OutputFlags output;
  int runs = 200;
  std::uint64_t seed = 1;
  double noise_px = -1.0;
};

int RunRepeatabilityCommand(const RepeatabilityArgs& a, std::ostream& out) {
  if (a.scenario != "jia2024") throw InputError("--scenario must be jia2024; got '" + a.scenario + "'");
  const RunInputs inputs;  // a simulation: no input files
  CheckFolderOutput(a.output, inputs);
  evaluation::RepeatabilityOptions o;
  o.runs = a.runs;
  o.seed = a.seed;
  o.methods.clear();
  std::stringstream ss(a.methods);
  for (std::string m; std::getline(ss, m, ',');)
    if (!m.empty()) o.methods.push_back(m);
  if (a.noise_px >= 0.0) o.scenario.pixel_sigma_px = a.noise_px;
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  const evaluation::RepeatabilityResult r = evaluation::RunRepeatability(o);
  OutputFolder staged(a.output, inputs);
  const fs::path dir(staged.path());
  std::ostringstream cmd;
  cmd << "handeye repeatability --scenario jia2024 --runs " << a.runs << " --seed " << a.seed
      << " --methods " << a.methods;
  if (a.noise_px >= 0.0) cmd << " --noise-px " << a.noise_px;
  const std::string md = "# Repeatability on jia2024\n\nmade by: `" + cmd.str() + "`\n\n" +
                         evaluation::RepeatabilityMarkdown(r);
  io::WriteFileAtomic((dir / "runs.csv").string(), evaluation::RepeatabilityRowsCsv(r));
  io::WriteFileAtomic((dir / "touch.csv").string(), evaluation::RepeatabilityTouchCsv(r));
  io::WriteFileAtomic((dir / "summary.csv").string(), evaluation::RepeatabilitySummaryCsv(r));
  io::WriteFileAtomic((dir / "summary.md").string(), md);
  staged.Commit();
  out << md;
  return kExitOk;
}

}  // namespace

int RunSimulateJia2024(const OutputFlags& output, std::uint64_t seed, double noise_px, std::ostream& out,
                       const Jia2024Images* images) {
  const std::string& out_dir = output.out;
  const RunInputs inputs;  // a simulation: no input files
  CheckFolderOutput(output, inputs);
  sim::Jia2024Options o;
  if (noise_px >= 0.0) o.pixel_sigma_px = noise_px;
  if (images) o.camera = images->scale_camera(o.camera);
  std::mt19937_64 rng(seed);
  sim::Jia2024Scene scene;
  try {
    scene = sim::SynthesizeJia2024(o, rng);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::ostringstream cmd;
  cmd << "handeye simulate --scenario jia2024 --out " << fs::path(out_dir).filename().string()
      << " --seed " << seed << " --noise-px " << o.pixel_sigma_px << (images ? images->flags : std::string());
  OutputFolder staged(output, inputs);
  const fs::path dir(staged.path());
  auto write_set = [&](const fs::path& d, const std::vector<sim::Jia2024Sample>& samples,
                       const std::string& what) {
    fs::create_directories(d);
    for (const auto& s : samples) {
      io::WriteVispPoseYaml((d / ("pose_fPe_" + s.id + ".yaml")).string(), s.base_from_flange);
      // With --images the target pose must come from the pixels: the image of the true view.
      if (images) images->render(d.string(), s.id, o.camera, o.board, s.cam_from_target_true);
      else io::WriteVispPoseYaml((d / ("pose_cPo_" + s.id + ".yaml")).string(), s.cam_from_target);
    }
    io::WriteVispCameraXml((d / "camera.xml").string(), o.camera);
    io::Manifest manifest;
    manifest.name = fs::path(out_dir).filename().string() + what;
    manifest.description = "made by: " + cmd.str();
    manifest.board = o.board;
    manifest.setup = Setup::kEyeInHand;
    manifest.camera_file = "camera.xml";
    io::WriteFileAtomic((d / "dataset.yaml").string(), io::FormatManifest(manifest));
    io::Truth truth;
    truth.setup = Setup::kEyeInHand;
    truth.flange_from_cam = scene.flange_from_cam;
    truth.base_from_target = scene.base_from_target;
    truth.description = manifest.description;
    io::WriteTruthYaml((d / "truth.yaml").string(), truth);
  };
  write_set(dir, scene.grid, "");
  write_set(dir / "spread", scene.baseline, "/spread");
  io::WriteFileAtomic((dir / "plan.csv").string(), PlanCsv(scene.plan));
  staged.Commit();
  out << "wrote " << scene.grid.size() << " grid-plan samples (" << scene.plan.FlaggedCount()
      << " planned poses out of view, not visited) and " << scene.baseline.size()
      << " spread samples (spread/) of jia2024 (seed " << seed << ") to " << out_dir << "\n";
  return kExitOk;
}

Runner AddPlan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Poses to record: the next N that most reduce the expected error of a recording (--next N --dataset DIR), "
              "or the grid method's motion set (--method grid --start START.yaml)");
  sub->add_option("--method", args->method,
                  "grid: the grid method's motion set; with --next: the method whose uncertainty the plan reduces "
                  "(default: reprojection with images, else closed-loop)");
  args->output.Register(sub, "plan", "Output folder: the planned poses (pose_fPe_<id>.yaml, plan.csv; with --next also next_poses.txt, plan.json)");
  sub->add_option("--intrinsics", args->intrinsics, "camera.xml or OpenCV YAML (grid: for the view check)");
  sub->add_option("--board", args->board, "Inner corners, e.g. 9x6");
  sub->add_option("--square", args->square, "Square size, e.g. 25mm");
  sub->add_option("--border-px", args->border_px, "Target points must stay this far inside the image (default 10)");
  args->grid_options = {
      sub->add_option("--start", args->start, "grid: start flange pose near the view centre (pose_fPe YAML)"),
      sub->add_option("--step", args->step, "grid: step along every flange axis (default 20mm)"),
      sub->add_option("--step-x", args->step_x, "grid: step along flange X (default --step)"),
      sub->add_option("--step-y", args->step_y, "grid: step along flange Y (default --step)"),
      sub->add_option("--step-z", args->step_z, "grid: step along flange Z (default --step)"),
      sub->add_option("--grid-half", args->grid_half, "grid: positions per side of each axis: (2n+1)^3 poses (default 1)"),
      sub->add_option("--beta-deg", args->beta_deg, "grid: largest rotation about each flange axis [deg] (default 10)"),
      sub->add_option("--rotation-steps", args->rotation_steps, "grid: angles per side and axis (default 1: +-beta)"),
      sub->add_option("--estimate", args->estimate, "grid: first flange_from_cam estimate (eMc YAML): adds the compensation poses"),
      sub->add_option("--gamma-deg", args->gamma_deg, "grid: compensation rotation about the estimated camera [deg] (default 5)"),
      sub->add_option("--mount", args->mount, "grid: nominal flange_from_cam for the view check (eMc YAML)"),
      sub->add_option("--start-target", args->start_target, "grid: target pose seen at the start pose (pose_cPo YAML)")};
  args->next.Register(sub);
  return [args](std::ostream& out, std::ostream&) {
    const PlanArgs& a = *args;
    if (!a.next.Selected()) return RunGridPlan(a, out);
    const std::string grid_only = Given(a.grid_options);
    if (!grid_only.empty())
      throw InputError(grid_only + ": appl" + (grid_only.find(',') == std::string::npos ? "ies" : "y") +
                       " to the grid method's motion set (--method grid), not to --next / --tolerance");
    if (a.method == "grid")
      throw InputError("--method grid: the grid method has its own motion set (plan --method grid --start START.yaml); "
                       "--next plans for a method that reports an uncertainty");
    NextPlanArgs next = a.next;
    next.data.board = a.board;
    next.data.square = a.square;
    return RunNextPlan(next, a.method, a.intrinsics, a.output, a.border_px, out);
  };
}

Runner AddRepeatability(CLI::App& app) {
  auto args = std::make_shared<RepeatabilityArgs>();
  CLI::App* sub = app.add_subcommand("repeatability", "Repeated calibrations on a simulated scenario (seed 002 Tables 1-2)");
  sub->add_option("--scenario", args->scenario, "jia2024");
  sub->add_option("--runs", args->runs, "Number of calibrations (default 200)")->check(CLI::Range(2, 100000));
  sub->add_option("--methods", args->methods, "Comma-separated registry names (default grid,opencv-tsai,opencv-park)");
  sub->add_option("--seed", args->seed, "Run k uses seed + k (default 1)");
  sub->add_option("--noise-px", args->noise_px, "Corner pixel noise sigma [px] (default 0.1)");
  args->output.Register(sub, "repeatability", "Output folder: runs.csv, touch.csv, summary.csv, summary.md");
  return [args](std::ostream& out, std::ostream&) { return RunRepeatabilityCommand(*args, out); };
}

}  // namespace handeye::cli
