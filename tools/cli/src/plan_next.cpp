// handeye plan --next N --dataset DIR (and --tolerance), and the tolerance report of calibrate
// and check. docs/PLANNING.md, docs/CLI.md.
#include "plan_next.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <regex>
#include <sstream>

#include "check.h"
#include "commands.h"
#include "handeye/cli/cli.h"
#include "handeye/io/file_util.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/solvers/registry.h"

namespace handeye::cli {
namespace fs = std::filesystem;

namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string SigmaText(const evaluation::PlanSigma& s) {
  if (!s.observable) return "not observable";
  return Fixed(s.rotation_deg, 4) + " deg, " + Fixed(1000.0 * s.translation_m, 3) + " mm";
}

nlohmann::json SigmaJson(const evaluation::PlanSigma& s) {
  if (!s.observable) return {{"observable", false}};
  return {{"observable", true}, {"rotation_deg", s.rotation_deg}, {"translation_mm", 1000.0 * s.translation_m}};
}

// "0.2,-0.3,0.1,0.6,0.3,0.5" (metres) or the same with a unit after each number or at the end.
evaluation::PositionBox ParseBoxFlag(const std::string& text) {
  static const std::regex number(R"(^\s*([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(m|mm|cm)?\s*$)");
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) {
    std::smatch m;
    if (!std::regex_match(part, m, number)) break;
    const double scale = m[2] == "mm" ? 1e-3 : m[2] == "cm" ? 1e-2 : 1.0;
    v.push_back(std::stod(m[1]) * scale);
  }
  if (v.size() != 6)
    throw InputError("--box must be six lengths xmin,ymin,zmin,xmax,ymax,zmax of flange positions in the base frame "
                     "(metres, or with mm / cm), e.g. 0.3,-0.2,0.2,0.7,0.2,0.6; got '" + text + "'");
  evaluation::PositionBox box;
  box.min = Eigen::Vector3d(v[0], v[1], v[2]);
  box.max = Eigen::Vector3d(v[3], v[4], v[5]);
  if (!(box.min.array() < box.max.array()).all())
    throw InputError("--box: each minimum must be below its maximum; got '" + text + "'");
  return box;
}

// Ids for the planned poses: after the recording's largest numeric id, in its width ("09" after "08").
std::vector<std::string> NextIds(const io::Dataset& ds, std::size_t count) {
  long long last = 0;
  std::size_t width = 1;
  for (const io::DatasetSample& s : ds.samples) {
    if (s.id.empty() || !std::all_of(s.id.begin(), s.id.end(), ::isdigit)) continue;
    last = std::max(last, std::stoll(s.id));
    if (s.id.size() > 1 && s.id[0] == '0') width = std::max(width, s.id.size());
  }
  std::vector<std::string> ids;
  for (std::size_t k = 0; k < count; ++k) {
    std::string id = std::to_string(last + 1 + static_cast<long long>(k));
    if (id.size() < width) id = std::string(width - id.size(), '0') + id;
    ids.push_back(id);
  }
  return ids;
}

std::string ValuesLine(const std::vector<double>& values, const char* separator = " ") {
  std::string line;
  for (double v : values) line += (line.empty() ? "" : separator) + io::FormatDouble(v);
  return line;
}

}  // namespace

std::string Tolerance::Text() const {
  return Fixed(rotation_deg, 4) + " deg, " + Fixed(1000.0 * translation_m, 3) + " mm";
}

Tolerance ParseToleranceFlag(const std::string& text) {
  static const std::regex part(R"(^\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(deg|rad|mm|cm|m)\s*$)");
  std::optional<double> rot, trans;
  std::stringstream ss(text);
  int parts = 0;
  for (std::string p; std::getline(ss, p, ',');) {
    ++parts;
    std::smatch m;
    if (!std::regex_match(p, m, part)) {
      parts = -100;
      break;
    }
    const double v = std::stod(m[1]);
    const std::string unit = m[2];
    if (unit == "deg" || unit == "rad") {
      if (rot) parts = -100;
      rot = unit == "deg" ? v : v * kDegPerRad;
    } else {
      if (trans) parts = -100;
      trans = unit == "mm" ? v * 1e-3 : unit == "cm" ? v * 1e-2 : v;
    }
  }
  if (parts != 2 || !rot || !trans || !(*rot > 0) || !(*trans > 0) || !std::isfinite(*rot) || !std::isfinite(*trans))
    throw InputError("--tolerance must be a rotation and a translation 1-sigma, e.g. 0.1deg,0.5mm (units deg or rad, "
                     "mm, cm or m; both positive); got '" + text + "'");
  return {*rot, *trans};
}

const MethodInfo* DefaultPlanMethod(const evaluation::DatasetInputs& inputs, std::string* why) {
  if (inputs.corners && inputs.corners->data.samples.size() >= 3) return FindMethod("reprojection");
  if (inputs.points && inputs.points->samples.size() >= 3) return FindMethod("closed-loop");
  *why = "the plan needs a method that reports an uncertainty: reprojection (images with the target detected, "
         "intrinsics, the board: " + (inputs.no_corners.empty() ? std::string("too few images") : inputs.no_corners) +
         ") or the fixed-point methods (point files, or target poses and the board: " +
         (inputs.no_points.empty() ? std::string("too few samples") : inputs.no_points) + ")";
  return nullptr;
}

std::optional<PlanOnData> ModelOfResult(const MethodInfo& method, const HandEyeResult& result,
                                        const evaluation::DatasetInputs& inputs, const SolverOptions& options,
                                        std::string* why) {
  if (method.uncertainty.empty()) {
    *why = method.name + " computes no uncertainty (handeye methods)";
    return std::nullopt;
  }
  PlanOnData p;
  p.method = &method;
  p.result = result;
  try {
    if (method.input == MethodInput::kCorners) {
      p.model = evaluation::ReprojectionPlanModel(result, inputs.corners->data, *options.reprojection, &p.stations);
    } else if (method.input == MethodInput::kFixedPoints) {
      std::optional<CameraIntrinsics> camera;
      if (inputs.poses && inputs.poses->camera) camera = inputs.poses->camera;
      p.model = evaluation::FixedPointPlanModel(result, inputs.points->samples, options, camera, &p.stations);
    } else {
      *why = method.name + ": the planner has no model of its input";
      return std::nullopt;
    }
  } catch (const std::invalid_argument& e) {
    *why = e.what();
    return std::nullopt;
  }
  return p;
}

std::vector<Pose> ReachablePoses(const io::Dataset& dataset) {
  std::vector<Pose> poses;
  for (const io::DatasetSample& s : dataset.samples) poses.push_back(s.base_from_flange);
  return poses;
}

ToleranceVerdict JudgeTolerance(const PlanOnData& p, const std::vector<Pose>& reachable, const Tolerance& tol,
                                const std::string& dataset_dir) {
  ToleranceVerdict v;
  const MountUncertainty& u = p.result.uncertainty;
  const bool met = u.rotation_sigma_deg <= tol.rotation_deg && u.translation_sigma_m <= tol.translation_m;
  std::ostringstream line;
  line << "tolerance " << tol.Text() << " (" << p.method->name << ", 1-sigma " << Fixed(u.rotation_sigma_deg, 4)
       << " deg, " << Fixed(1000.0 * u.translation_sigma_m, 3) << " mm): " << (met ? "met" : "not met");
  v.json = {{"method", p.method->name},
            {"rotation_deg", tol.rotation_deg},
            {"translation_mm", 1000.0 * tol.translation_m},
            {"sigma_rotation_deg", u.rotation_sigma_deg},
            {"sigma_translation_mm", 1000.0 * u.translation_sigma_m},
            {"met", met}};
  if (!met) {
    evaluation::PlanOptions o;
    o.next = 0;
    o.tolerance_rotation_deg = tol.rotation_deg;
    o.tolerance_translation_m = tol.translation_m;
    try {
      const evaluation::PlanResult plan = evaluation::PlanNextPoses(p.model, p.stations, reachable, o);
      // The model's path starts from its own 1-sigma of the recording; the method's may differ a
      // little (reprojection: evaluated at the corrected robot poses; fixed points: equal by the
      // scale): the count is the model's.
      if (plan.poses_to_meet_tolerance) {
        line << "; " << *plan.poses_to_meet_tolerance << " planned pose(s) would meet it (handeye plan --next "
             << *plan.poses_to_meet_tolerance << " --dataset " << dataset_dir << ")";
        v.json["planned_poses_to_meet"] = *plan.poses_to_meet_tolerance;
      } else {
        line << "; " << o.max_poses_for_tolerance << " planned poses in the recorded workspace would not meet it (after "
             << o.max_poses_for_tolerance << ": " << SigmaText(plan.tolerance_path.back())
             << "): widen the workspace (plan --box) or the tolerance";
        v.json["planned_poses_to_meet"] = nullptr;
      }
      v.json["model_sigma_now"] = SigmaJson(plan.now);
    } catch (const std::exception& e) {
      line << "; no planned count: " << e.what();
      v.json["planned_poses_to_meet"] = nullptr;
      v.json["no_plan"] = e.what();
    }
  }
  v.line = line.str();
  return v;
}

std::vector<nlohmann::json> JudgeTolerances(const Tolerance& tolerance, const std::vector<const MethodInfo*>& methods,
                                            const std::vector<HandEyeResult>& results,
                                            const evaluation::DatasetInputs& inputs, const SolverOptions& options,
                                            const io::Dataset& dataset, std::ostream& table) {
  std::vector<nlohmann::json> records(results.size());
  int judged = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].usable() || !results[i].uncertainty.available) continue;
    std::string why;
    const std::optional<PlanOnData> p = ModelOfResult(*methods[i], results[i], inputs, options, &why);
    if (!p) {
      table << "tolerance " << tolerance.Text() << " (" << results[i].method << "): " << why << "\n";
      continue;
    }
    const ToleranceVerdict v = JudgeTolerance(*p, ReachablePoses(dataset), tolerance, dataset.dir);
    table << v.line << "\n";
    records[i] = v.json;
    ++judged;
  }
  if (judged == 0)
    table << "tolerance " << tolerance.Text() << ": no method run reports a 1-sigma (reprojection, yang2025, "
             "method-b and closed-loop do; handeye methods)\n";
  return records;
}

void NextPlanArgs::Register(CLI::App* sub) {
  next_option = sub->add_option("--next", next, "Propose the N poses that most reduce the expected error (needs --dataset)");
  tolerance_option = sub->add_option("--tolerance", tolerance,
                                     "With --dataset: plan until the 1-sigma meets it, e.g. 0.1deg,0.5mm (alone or with --next)");
  options = {
      next_option,
      tolerance_option,
      sub->add_option("--dataset", data.dataset, "The recording so far (any layout of docs/FORMATS.md)"),
      sub->add_option("--setup", data.setup, "eye-in-hand | eye-to-hand (default: dataset.yaml)"),
      sub->add_option("--criterion", criterion, "d (D-optimal, the default) | a (A-optimal, the default with --tolerance) | random (the baseline)"),
      sub->add_option("--candidates", candidates, "Candidate poses that pass the checks, to choose from (default 2000)"),
      sub->add_option("--box", box, "Flange positions inside this box instead of the recorded convex hull: "
                                    "xmin,ymin,zmin,xmax,ymax,zmax (base frame; metres or with mm)"),
      sub->add_option("--seed", seed, "Seed of the candidate draws (default 1)"),
      sub->add_flag("--calibrate-intrinsics", calibrate_intrinsics, "Calibrate the intrinsics from the dataset's images first"),
      sub->add_flag("--from-images", from_images, "Detect the target in the images even where pose_cPo files exist"),
      sub->add_flag("--no-check", no_check, "Skip the convention check before the calibration the plan starts from")};
  reprojection.Register(sub);
  noise.Register(sub);
  options.insert(options.end(), reprojection.options.begin(), reprojection.options.end());
}

bool NextPlanArgs::Selected() const { return next_option->count() > 0 || tolerance_option->count() > 0; }

namespace {

// The checked flags of a next-pose plan: nothing is read before they are.
struct PlanFlags {
  evaluation::PlanOptions options;
  std::optional<Tolerance> tolerance;
  const MethodInfo* method = nullptr;  // nullptr: the default of the dataset (DefaultPlanMethod)
  ReprojectionOptions reprojection;
};

PlanFlags CheckPlanFlags(const NextPlanArgs& a, const std::string& method_name, double border_px) {
  if (a.data.dataset.empty()) throw InputError("--next / --tolerance plan from a recording: give --dataset DIR");
  if (a.next < 0) throw InputError("--next must be >= 0");
  PlanFlags f;
  if (!a.tolerance.empty()) f.tolerance = ParseToleranceFlag(a.tolerance);
  if (a.next == 0 && !f.tolerance) throw InputError("--next 0 plans nothing: give N > 0 or --tolerance");
  evaluation::PlanOptions& po = f.options;
  po.next = a.next;
  // D needs no weighting of rotation against translation; with a tolerance, A weighs them by it.
  const std::string criterion = !a.criterion.empty() ? a.criterion : f.tolerance ? "a" : "d";
  if (!evaluation::ParseCriterion(criterion, &po.criterion))
    throw InputError("--criterion " + a.criterion + ": expected d, a or random");
  if (a.candidates < 1) throw InputError("--candidates must be >= 1");
  po.candidates = a.candidates;
  po.max_draws = std::max(po.max_draws, 200 * a.candidates);
  if (!a.box.empty()) po.box = ParseBoxFlag(a.box);
  if (!(border_px >= 0.0) || !std::isfinite(border_px)) throw InputError("--border-px must be a number >= 0");
  po.border_px = border_px;
  po.seed = a.seed;
  if (f.tolerance) {
    po.tolerance_rotation_deg = f.tolerance->rotation_deg;
    po.tolerance_translation_m = f.tolerance->translation_m;
  }
  if (!method_name.empty()) {
    f.method = FindMethod(method_name);
    if (!f.method) throw InputError("--method " + method_name + ": unknown method (handeye methods)");
    if (f.method->uncertainty.empty())
      throw InputError("--method " + method_name + ": computes no uncertainty, which the plan optimises; use reprojection "
                       "or a fixed-point method (yang2025, method-b, closed-loop)");
  }
  f.reprojection = a.reprojection.Apply(
      "--method " + (method_name.empty() ? std::string("(default)") : method_name),
      f.method ? std::vector<const MethodInfo*>{f.method} : std::vector<const MethodInfo*>{FindMethod("reprojection")});
  return f;
}

// The calibration the plan starts from, and its model.
PlanOnData CalibrateForPlan(const NextPlanArgs& a, const PlanFlags& f, const std::string& intrinsics,
                           const io::Dataset& dataset) {
  evaluation::ObservationOptions obs;
  obs.from_images = a.from_images;
  obs.calibrate_intrinsics = a.calibrate_intrinsics;
  if (!intrinsics.empty()) obs.camera = LoadIntrinsicsFile(intrinsics);
  const bool corners = !f.method || f.method->input == MethodInput::kCorners;
  const bool points = !f.method || f.method->input == MethodInput::kFixedPoints;
  evaluation::DatasetInputs inputs;
  try {
    inputs = evaluation::PrepareInputs(dataset, obs, corners, points);
  } catch (const evaluation::ObservationError& e) {
    throw InputError(e.what());
  }
  const MethodInfo* method = f.method;
  if (!method) {
    std::string why;
    method = DefaultPlanMethod(inputs, &why);
    if (!method) throw InputError(why);
    if (method->input != MethodInput::kCorners && !a.reprojection.GivenText().empty())
      throw InputError(a.reprojection.GivenText().substr(1) + ": the plan of this dataset uses " + method->name +
                       " (no corner pixels for reprojection), which these flags do not apply to");
  }
  if (!a.no_check) StopIfInconsistent(RunConventionCheck(dataset, inputs), dataset, "plan", "--no-check");
  SolverOptions so;
  so.setup = dataset.setup;
  so.reprojection = f.reprojection;
  a.noise.Apply(inputs.poses && inputs.poses->camera ? inputs.poses->camera : dataset.camera, &so);
  const std::string not_run = evaluation::WhyNotRun(*method, inputs, so);
  if (!not_run.empty()) throw InputError(method->name + " cannot run on this dataset: " + not_run);
  const HandEyeResult result = evaluation::RunMethod(*method, inputs, so);
  std::string why;
  std::optional<PlanOnData> p = ModelOfResult(*method, result, inputs, so, &why);
  if (!p) throw InputError(why);
  return std::move(*p);
}

std::string PlanHead(const io::Dataset& dataset, const PlanOnData& s, const evaluation::PlanResult& plan,
                     const evaluation::PlanOptions& po) {
  std::ostringstream head;
  head << "dataset " << dataset.dir << " (" << dataset.layout << ", " << ToString(dataset.setup) << "): "
       << dataset.samples.size() << " robot poses, " << s.stations.size() << " used by " << s.method->name << "\n"
       << "model: " << s.model.Describe() << "\n"
       << "1-sigma now: " << s.method->name << " " << Fixed(s.result.uncertainty.rotation_sigma_deg, 4) << " deg, "
       << Fixed(1000.0 * s.result.uncertainty.translation_sigma_m, 3) << " mm; the model " << SigmaText(plan.now) << "\n"
       << "workspace: " << plan.workspace << "\n"
       << "in view: " << plan.view << "\n"
       << "candidates: " << plan.candidates << " of " << plan.draws << " draws; criterion " << ToString(po.criterion) << "\n";
  return head.str();
}

std::string PlanTable(const evaluation::PlanResult& plan, const std::vector<std::string>& ids) {
  if (plan.poses.empty()) return "";
  std::ostringstream table;
  table << "id      1-sigma after [deg]  [mm]     distance [m]  tilt [deg]  margin [px]  base_from_flange t [mm], rotation vector [deg]\n";
  for (std::size_t k = 0; k < plan.poses.size(); ++k) {
    const evaluation::PlannedPose& q = plan.poses[k];
    const Eigen::Vector3d t = 1000.0 * q.base_from_flange.translation();
    const Eigen::Vector3d w = kDegPerRad * LogSO3(q.base_from_flange.linear());
    table << std::left << std::setw(8) << ids[k] << std::right << std::setw(12)
          << (q.after.observable ? Fixed(q.after.rotation_deg, 4) : "-") << std::setw(13)
          << (q.after.observable ? Fixed(1000.0 * q.after.translation_m, 3) : "-") << std::setw(12)
          << Fixed(q.distance_m, 3) << std::setw(12) << Fixed(q.tilt_deg, 1) << std::setw(13)
          << Fixed(q.min_margin_px, 1) << "   " << Fixed(t.x(), 1) << " " << Fixed(t.y(), 1) << " " << Fixed(t.z(), 1)
          << ", " << Fixed(w.x(), 2) << " " << Fixed(w.y(), 2) << " " << Fixed(w.z(), 2) << "\n";
  }
  return table.str();
}

// The tolerance line of the plan, and its JSON record (null without a tolerance).
std::string PlanToleranceLine(const std::optional<Tolerance>& tolerance, const evaluation::PlanResult& plan,
                              const evaluation::PlanOptions& po, nlohmann::json* json) {
  *json = nullptr;
  if (!tolerance) return "";
  std::ostringstream t;
  t << "tolerance " << tolerance->Text() << ": ";
  if (!plan.poses_to_meet_tolerance) {
    t << "not met by " << po.max_poses_for_tolerance << " planned poses in this workspace (after them: "
      << SigmaText(plan.tolerance_path.empty() ? plan.now : plan.tolerance_path.back()) << ")";
  } else if (*plan.poses_to_meet_tolerance == 0) {
    t << "met by the recording (the model's 1-sigma " << SigmaText(plan.now) << ")";
  } else {
    t << *plan.poses_to_meet_tolerance << " planned pose(s) meet it (the model's 1-sigma then "
      << SigmaText(plan.tolerance_path.back()) << ")";
  }
  *json = {{"rotation_deg", tolerance->rotation_deg},
           {"translation_mm", 1000.0 * tolerance->translation_m},
           {"planned_poses_to_meet", plan.poses_to_meet_tolerance ? nlohmann::json(*plan.poses_to_meet_tolerance)
                                                                  : nlohmann::json(nullptr)}};
  return t.str() + "\n";
}

nlohmann::json MatrixJson(const Pose& pose) {
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) m.push_back({pose.matrix()(r, 0), pose.matrix()(r, 1), pose.matrix()(r, 2), pose.matrix()(r, 3)});
  return m;
}

// next_poses.txt (the dataset's own reading), the ViSP pose files and plan.csv into `dir`; the
// poses' JSON records.
nlohmann::json WritePoseFiles(const fs::path& dir, const io::Dataset& dataset, const evaluation::PlanResult& plan,
                              const std::vector<std::string>& ids) {
  std::ostringstream values, csv;
  values << "# " << plan.poses.size() << " planned robot poses (handeye plan), one per line, ids ";
  for (std::size_t k = 0; k < ids.size(); ++k) values << (k ? " " : "") << ids[k];
  values << "\n# read as the dataset's robot poses: " << dataset.robot_reading.Describe() << " ("
         << dataset.robot_reading_source << ")\n";
  csv << "id,rotation_sigma_deg,translation_sigma_mm,distance_m,tilt_deg,min_margin_px,tx_m,ty_m,tz_m,tux_rad,tuy_rad,tuz_rad\n";
  nlohmann::json poses = nlohmann::json::array();
  for (std::size_t k = 0; k < plan.poses.size(); ++k) {
    const evaluation::PlannedPose& q = plan.poses[k];
    const std::vector<double> v = PoseToValues(dataset.robot_reading, q.base_from_flange);
    values << ValuesLine(v) << "\n";
    io::WriteVispPoseYaml((dir / ("pose_fPe_" + ids[k] + ".yaml")).string(), q.base_from_flange);
    const Eigen::Vector3d t = q.base_from_flange.translation();
    const Eigen::Vector3d w = LogSO3(q.base_from_flange.linear());
    csv << ids[k] << "," << io::FormatDouble(q.after.rotation_deg) << "," << io::FormatDouble(1000.0 * q.after.translation_m)
        << "," << io::FormatDouble(q.distance_m) << "," << io::FormatDouble(q.tilt_deg) << ","
        << io::FormatDouble(q.min_margin_px) << "," << ValuesLine({t.x(), t.y(), t.z(), w.x(), w.y(), w.z()}, ",") << "\n";
    poses.push_back({{"id", ids[k]}, {"base_from_flange", MatrixJson(q.base_from_flange)}, {"values", v},
                     {"sigma_after", SigmaJson(q.after)}, {"distance_m", q.distance_m}, {"tilt_deg", q.tilt_deg},
                     {"min_margin_px", q.min_margin_px}});
  }
  io::WriteFileAtomic((dir / "next_poses.txt").string(), values.str());
  io::WriteFileAtomic((dir / "plan.csv").string(), csv.str());
  return poses;
}

nlohmann::json PlanJson(const io::Dataset& dataset, const PlanOnData& s, const evaluation::PlanResult& plan,
                        const evaluation::PlanOptions& po, nlohmann::json poses, nlohmann::json tolerance) {
  const evaluation::PlanModel& model = s.model;
  nlohmann::json j = {{"dataset", dataset.dir},
                      {"setup", ToString(dataset.setup)},
                      {"method", s.method->name},
                      {"model", model.Describe()},
                      {"criterion", ToString(po.criterion)},
                      {"seed", po.seed},
                      {"sigma_now_method", {{"rotation_deg", s.result.uncertainty.rotation_sigma_deg},
                                            {"translation_mm", 1000.0 * s.result.uncertainty.translation_sigma_m}}},
                      {"sigma_now_model", SigmaJson(plan.now)},
                      {"workspace", plan.workspace},
                      {"view", plan.view},
                      {"candidates", plan.candidates},
                      {"draws", plan.draws},
                      {"refine", {{"tries", po.refine}, {"angle_deg", po.refine_angle_deg}}},
                      {"robot_reading", dataset.robot_reading.Describe()},
                      {"poses", std::move(poses)},
                      {"tolerance", std::move(tolerance)},
                      {"tool_version", Version()}};
  // What the checks were evaluated at: the estimate and the target's points in the world frame.
  j["estimate"] = {{"hand_from_cam", MatrixJson(model.hand_from_cam)}};
  nlohmann::json target_points = nlohmann::json::array();
  if (model.kind == evaluation::PlanModel::Kind::kReprojection) {
    j["estimate"]["world_from_target"] = MatrixJson(model.world_from_target);
    for (const Eigen::Vector3d& q : model.points_in_target) {
      const Eigen::Vector3d w = model.world_from_target * q;
      target_points.push_back({w.x(), w.y(), w.z()});
    }
  } else {
    for (const auto& [id, w] : model.points_in_world) target_points.push_back({w.x(), w.y(), w.z()});
  }
  j["target_points_in_world"] = target_points;
  return j;
}

}  // namespace

int RunNextPlan(const NextPlanArgs& a, const std::string& method_name, const std::string& intrinsics,
                const OutputFlags& output, double border_px, std::ostream& out) {
  const PlanFlags f = CheckPlanFlags(a, method_name, border_px);
  RunInputs inputs_read;
  inputs_read.AddFolder(a.data.dataset, "--dataset");
  if (!intrinsics.empty()) inputs_read.AddFile(intrinsics, "--intrinsics");
  CheckFolderOutput(output, inputs_read);
  const io::Dataset dataset = io::LoadDataset(a.data.dataset, a.data.ToLoadOptions());
  const PlanOnData s = CalibrateForPlan(a, f, intrinsics, dataset);
  evaluation::PlanResult plan;
  try {
    plan = evaluation::PlanNextPoses(s.model, s.stations, ReachablePoses(dataset), f.options);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const std::vector<std::string> ids = NextIds(dataset, plan.poses.size());
  nlohmann::json tolerance_json;
  const std::string tolerance_line = PlanToleranceLine(f.tolerance, plan, f.options, &tolerance_json);

  OutputFolder staged(output, inputs_read);
  const fs::path dir(staged.path());
  nlohmann::json poses = WritePoseFiles(dir, dataset, plan, ids);
  const nlohmann::json j = PlanJson(dataset, s, plan, f.options, std::move(poses), std::move(tolerance_json));
  io::WriteFileAtomic((dir / "plan.json").string(), j.dump(2) + "\n");
  staged.Commit();
  out << PlanHead(dataset, s, plan, f.options) << PlanTable(plan, ids) << tolerance_line << "wrote " << plan.poses.size()
      << " planned poses (next_poses.txt in the dataset's reading, pose_fPe_<id>.yaml, plan.csv, plan.json) to "
      << staged.target() << "\n";
  return kExitOk;
}

}  // namespace handeye::cli
