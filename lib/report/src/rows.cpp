#include "rows.h"

#include <cctype>
#include <cstdio>
#include <algorithm>
#include <map>

namespace handeye::report::internal {

namespace {
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
}

std::string Num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string Opt(const std::optional<double>& v, int digits) { return v ? Num(*v, digits) : "-"; }

std::string Stem(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return s.empty() ? "dataset" : s;
}

std::vector<std::string> DatasetStems(const CompareReport& report) {
  std::vector<std::string> stems;
  std::map<std::string, int> used;
  for (const evaluation::DatasetComparison& d : report.datasets) {
    std::string stem = Stem(d.name);
    if (stem == "mc" || stem == "touch") stem += "-data";
    if (used[stem]++) stem += "-" + std::to_string(used[stem]);
    stems.push_back(stem);
  }
  return stems;
}

const char* WorldFrame(Setup setup) { return setup == Setup::kEyeInHand ? "base" : "flange"; }
const char* MountName(Setup setup) { return setup == Setup::kEyeInHand ? "flange_from_cam" : "base_from_cam"; }

std::string NoUncertaintyNote(const HandEyeResult& result) {
  return "n/a: " + result.uncertainty.message;
}

std::vector<MethodRow> MethodRows(const evaluation::DatasetComparison& d) {
  std::vector<MethodRow> rows;
  for (const evaluation::MethodRun& run : d.runs) {
    MethodRow row;
    row.dataset = d.name;
    row.method = run.method;
    row.input = run.input;
    row.fixed_points = run.input == "fixed points";
    row.ran = run.ran;
    if (!run.ran) {
      row.status = "not-run";
      row.message = run.not_run_reason;
      rows.push_back(row);
      continue;
    }
    const HandEyeResult& r = run.result;
    row.status = ToString(r.status);
    row.message = r.message;
    row.usable = r.usable();
    row.rejected = static_cast<int>(run.dropped_before_solving.size() + r.rejected.size());
    row.rejected_observations = static_cast<int>(r.rejected_points.size());
    row.screening_iterations = static_cast<int>(r.fixed_point->screening.size());
    row.solver_ms = 1000.0 * r.elapsed_s;
    row.wall_ms = 1000.0 * run.wall_s;
    row.warnings = r.warnings;
    if (row.usable) {
      const Pose& x = r.camera_mount();
      const Eigen::Vector3d w = LogSO3(x.linear()) * kDegPerRad;
      for (int k = 0; k < 3; ++k) {
        row.t_mm[k] = 1000.0 * x.translation()(k);
        row.rotvec_deg[k] = w(k);
      }
      if (!r.residuals.empty()) row.target_spread_mm = 1000.0 * evaluation::SpreadOf(r).mean_translation_m;
      if (run.point_spread) row.point_spread_mm = 1000.0 * run.point_spread->mean_distance_m;
      if (run.crossval && run.crossval->ok) row.crossval_mm = 1000.0 * run.crossval->mean_m;
      else if (run.crossval) row.crossval_note = run.crossval->message;
      if (run.truth_error) {
        row.truth_rotation_deg = run.truth_error->rotation_deg;
        row.truth_translation_mm = 1000.0 * run.truth_error->translation_m;
      }
      if (r.uncertainty.available) {
        row.sigma_rotation_deg = r.uncertainty.rotation_sigma_deg;
        row.sigma_translation_mm = 1000.0 * r.uncertainty.translation_sigma_m;
      } else {
        row.uncertainty_note = NoUncertaintyNote(r);
      }
      if (run.point_accuracy && !run.point_accuracy->samples.empty()) {
        row.table2_mean_mm = 1000.0 * run.point_accuracy->mean_distance_m;
        row.table2_variance_mm2 = 1e6 * run.point_accuracy->variance_m2;
      }
    }
    rows.push_back(row);
  }
  return rows;
}

const evaluation::PointAccuracy* PointOf(const evaluation::MethodRun& run) {
  if (run.point_accuracy && !run.point_accuracy->samples.empty()) return &*run.point_accuracy;
  if (run.point_fluctuation && !run.point_fluctuation->samples.empty()) return &*run.point_fluctuation;
  return nullptr;
}

evaluation::ErrorStats TouchStatsMm(const TouchPointErrors& t) {
  std::vector<double> mm;
  mm.reserve(t.errors_m.size());
  for (double e : t.errors_m) mm.push_back(1000.0 * e);
  return evaluation::StatsOf(std::move(mm));
}

DistanceTable DistanceTableOf(const evaluation::DatasetComparison& d) {
  DistanceTable t;
  for (const evaluation::MethodRun& run : d.runs)
    t.truth = t.truth || (run.point_accuracy && !run.point_accuracy->samples.empty());
  std::vector<const evaluation::PointAccuracy*> stats;
  for (const evaluation::MethodRun& run : d.runs) {
    const evaluation::PointAccuracy* a = PointOf(run);
    // With truth, a method without true-point statistics is left out rather than mixed in with
    // distances to another reference.
    if (!a || (t.truth && !(run.point_accuracy && a == &*run.point_accuracy))) continue;
    t.runs.push_back(&run);
    stats.push_back(a);
    for (const evaluation::PointPrediction& p : a->samples)
      if (std::find(t.sample_ids.begin(), t.sample_ids.end(), p.id) == t.sample_ids.end()) t.sample_ids.push_back(p.id);
  }
  if (t.runs.empty()) return t;
  t.point_id = stats.front()->point_id;
  t.distance_mm.assign(t.sample_ids.size(), std::vector<std::optional<double>>(t.runs.size()));
  for (std::size_t m = 0; m < stats.size(); ++m) {
    for (const evaluation::PointPrediction& p : stats[m]->samples) {
      const std::size_t i = static_cast<std::size_t>(
          std::find(t.sample_ids.begin(), t.sample_ids.end(), p.id) - t.sample_ids.begin());
      t.distance_mm[i][m] = 1000.0 * p.distance_m;
    }
    t.average_mm.push_back(1000.0 * stats[m]->mean_distance_m);
    t.variance_mm2.push_back(1e6 * stats[m]->variance_m2);
  }
  return t;
}

}  // namespace handeye::report::internal
