// summary.json and the comparison's additions to result.json.
#include "handeye/report/compare_report.h"
#include "handeye/report/result_json.h"
#include "handeye/solvers/registry.h"
#include "rows.h"

namespace handeye::report {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json StatsJson(const evaluation::ErrorStats& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

// One PointAccuracy; `true_p_in_world_m` is the reference point (the true point, or the mean of
// the predictions for point_fluctuation).
nlohmann::json PointJson(const evaluation::PointAccuracy& a) {
  nlohmann::json samples = nlohmann::json::array();
  for (const evaluation::PointPrediction& p : a.samples)
    samples.push_back({{"id", p.id}, {"p_in_world_m", Vec(p.p_in_world_m)}, {"distance_m", p.distance_m}});
  return {{"point_id", a.point_id}, {"true_p_in_world_m", Vec(a.true_p_in_world_m)},
          {"samples", samples}, {"mean_distance_m", a.mean_distance_m},
          {"variance_m2", a.variance_m2}, {"max_distance_m", a.max_distance_m},
          {"p_mean_m", Vec(a.mean_m)}, {"p_std_m", Vec(a.std_m)}, {"p_range_m", Vec(a.range_m)},
          {"all_points_mean_distance_m", a.all_points_mean_distance_m},
          {"all_points_count", a.all_points_count}};
}

}  // namespace

nlohmann::json RunToJson(const evaluation::MethodRun& run, const evaluation::DatasetComparison& d,
                         const std::string& tool_version) {
  if (!run.ran) {
    return {{"method", run.method}, {"setup", ToString(d.setup)}, {"status", "not-run"},
            {"usable", false}, {"message", "not run: " + run.not_run_reason}, {"input", run.input},
            {"dataset", d.dataset_dir}, {"tool_version", tool_version}};
  }
  RunContext context;
  context.dataset_dir = d.dataset_dir;
  context.tool_version = tool_version;
  context.dropped_before_solving = run.dropped_before_solving;
  context.truth = d.truth;
  nlohmann::json j = ResultToJson(run.result, context);
  j["input"] = run.input;
  j["wall_s"] = run.wall_s;
  if (run.reprojection_options) j["reprojection_options"] = ReprojectionOptionsToJson(*run.reprojection_options);
  if (run.point_spread) {
    const evaluation::SpreadSummary& s = *run.point_spread;
    nlohmann::json points = nlohmann::json::array();
    for (const evaluation::PointSpread& p : s.points)
      points.push_back({{"point_id", p.point_id}, {"samples", p.samples}, {"mean_m", Vec(p.mean_m)},
                        {"std_m", Vec(p.std_m)}, {"range_m", Vec(p.range_m)},
                        {"mean_distance_m", p.mean_distance_m}, {"max_distance_m", p.max_distance_m}});
    j["point_spread"] = {{"points", s.points.size()}, {"predictions", s.predictions},
                         {"mean_distance_m", s.mean_distance_m}, {"max_distance_m", s.max_distance_m},
                         {"rms_distance_m", s.rms_distance_m}, {"per_point", points}};
  }
  if (run.crossval) {
    const evaluation::CrossValidationResult& cv = *run.crossval;
    j["cross_validation"] = {{"ok", cv.ok}, {"message", cv.message}, {"folds", cv.folds},
                             {"failed_folds", cv.failed_folds}, {"predictions", cv.errors_m.size()},
                             {"mean_m", cv.mean_m}, {"rms_m", cv.rms_m}, {"max_m", cv.max_m}};
  }
  if (run.point_accuracy) {
    j["point_accuracy"] = PointJson(*run.point_accuracy);
    j["point_accuracy"]["true_points"] = d.truth_points_source;
    j["point_accuracy"]["test_samples"] = d.test_source;
  }
  // Without true points: P_B over the calibration samples against the mean of its predictions
  // (what the report's Table 2 and Fig. 8-9 show for such a dataset).
  if (run.point_fluctuation) j["point_fluctuation"] = PointJson(*run.point_fluctuation);
  return j;
}

nlohmann::json MonteCarloToJson(const evaluation::MonteCarloResult& mc) {
  nlohmann::json levels = nlohmann::json::array();
  for (const evaluation::MonteCarloLevel& l : mc.levels)
    levels.push_back({{"noise_level", l.noise_level}, {"depth_noise_fraction", l.depth_noise_fraction},
                      {"pixel_sigma_px", l.pixel_sigma_px}, {"crb_rotation_deg", l.crb_rotation_deg},
                      {"crb_translation_mm", l.crb_translation_mm}, {"crb_trials", l.crb_trials}});
  nlohmann::json cells = nlohmann::json::array();
  for (const evaluation::MonteCarloCell& c : mc.cells)
    cells.push_back({{"method", c.method}, {"noise_level", c.noise_level}, {"trials", c.trials},
                     {"failed", c.failed}, {"first_failure", c.first_failure},
                     {"rotation_deg", StatsJson(c.rotation_deg)}, {"translation_mm", StatsJson(c.translation_mm)},
                     {"mean_time_s", c.mean_time_s}});
  nlohmann::json not_run = nlohmann::json::array();
  for (const auto& [m, why] : mc.not_run) not_run.push_back({{"method", m}, {"reason", why}});
  const sim::Yang2025Options& s = mc.options.scene;
  nlohmann::json j = {{"scenario", mc.options.scenario}, {"trials", mc.options.trials}, {"seed", mc.options.seed},
                      {"train_samples", s.train_samples}, {"point_ids", s.point_ids}, {"outlier_count", s.outlier_count},
                      {"methods", mc.methods}, {"not_run", not_run}, {"levels", levels}, {"cells", cells},
                      {"elapsed_s", mc.elapsed_s}};
  // The options the corner-pixel method ran with, when one ran (as in its result.json).
  for (const std::string& name : mc.methods) {
    const MethodInfo* m = FindMethod(name);
    if (m && m->input == MethodInput::kCorners) j["reprojection_options"] = ReprojectionOptionsToJson(mc.options.reprojection);
  }
  return j;
}

nlohmann::json SummaryJson(const CompareReport& report) {
  nlohmann::json datasets = nlohmann::json::array();
  for (const evaluation::DatasetComparison& d : report.datasets) {
    nlohmann::json methods = nlohmann::json::array();
    for (const evaluation::MethodRun& run : d.runs) methods.push_back(RunToJson(run, d, report.tool_version));
    nlohmann::json agreement = nlohmann::json::array();
    for (const evaluation::Agreement& a : d.agreement)
      agreement.push_back({{"a", a.a}, {"b", a.b}, {"rotation_deg", a.rotation_deg}, {"translation_m", a.translation_m}});
    datasets.push_back({{"name", d.name}, {"dir", d.dataset_dir}, {"layout", d.layout},
                        {"setup", ToString(d.setup)}, {"samples", d.samples}, {"inputs", d.inputs_summary},
                        {"notes", d.notes}, {"truth", d.truth.has_value()},
                        {"true_points", d.truth_points_source}, {"test_samples", d.test_source},
                        {"methods", methods}, {"agreement", agreement}});
  }
  nlohmann::json j = {{"title", report.title}, {"tool_version", report.tool_version},
                      {"command", report.command}, {"datasets", datasets}};
  if (report.monte_carlo) j["monte_carlo"] = MonteCarloToJson(*report.monte_carlo);
  nlohmann::json rep = nlohmann::json::array();
  for (const RepeatabilityTable& t : report.repeatability) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : t.rows) rows.push_back({{"label", r.label}, {"values", r.values}});
    rep.push_back({{"title", t.title}, {"source", t.source}, {"columns", t.columns}, {"rows", rows}});
  }
  j["repeatability"] = rep;
  nlohmann::json touch = nlohmann::json::array();
  for (const TouchPointErrors& t : report.touch_points) {
    nlohmann::json one = {{"title", t.title}, {"method", t.method}, {"source", t.source},
                          {"errors_m", t.errors_m}, {"stats_mm", StatsJson(internal::TouchStatsMm(t))}};
    if (!t.runs.empty()) one["runs"] = t.runs;
    if (!t.points.empty()) one["points"] = t.points;
    touch.push_back(one);
  }
  j["touch_points"] = touch;
  return j;
}

}  // namespace handeye::report
