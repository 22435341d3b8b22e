// CSV tables and report.md of the comparison report.
#include <map>
#include <sstream>

#include "handeye/report/compare_report.h"
#include "rows.h"

namespace handeye::report {
namespace {

using internal::MethodRow;
using internal::Num;
using internal::Opt;

std::string Csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

std::string MdCell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c == '\n' ? ' ' : c);
  return out;
}

// What each method's screening removed: samples, and single observations of the samples kept
// (closed-loop's point test), the first 24 with their statistic; every one with its reason in
// rejected.csv.
void MdRemovals(const evaluation::DatasetComparison& d, std::ostringstream& md) {
  constexpr std::size_t kListed = 24;
  for (const evaluation::MethodRun& run : d.runs) {
    const HandEyeResult& r = run.result;
    if (!run.ran || (r.rejected.empty() && r.rejected_points.empty())) continue;
    md << "Removed by " << run.method << ":";
    if (!r.rejected.empty()) {
      md << " sample" << (r.rejected.size() == 1 ? "" : "s");
      for (std::size_t i = 0; i < r.rejected.size(); ++i) md << (i ? ", " : " ") << MdCell(r.rejected[i].id);
      if (!r.rejected_points.empty()) md << ";";
    }
    if (!r.rejected_points.empty()) md << " observations (sample / point, deletion chi2 > threshold)";
    for (std::size_t i = 0; i < r.rejected_points.size() && i < kListed; ++i) {
      const ScreenedPoint& p = r.rejected_points[i];
      md << (i ? ", " : " ") << MdCell(p.sample_id) << " / " << p.point_id << " (" << Num(p.statistic, 1) << " > "
         << Num(p.threshold, 1) << ")";
    }
    if (r.rejected_points.size() > kListed) md << ", ... (" << r.rejected_points.size() << " in all)";
    md << "\n\n";
  }
}

}  // namespace

void CheckExtras(const CompareReport& report) {
  for (const TouchPointErrors& t : report.touch_points)
    if ((!t.runs.empty() && t.runs.size() != t.errors_m.size()) || (!t.points.empty() && t.points.size() != t.errors_m.size()))
      throw PlotError("touch-point errors '" + t.title + "': runs/points must be empty or one per error (" +
                      std::to_string(t.errors_m.size()) + " errors)");
  for (const RepeatabilityTable& t : report.repeatability)
    for (const auto& r : t.rows)
      if (r.values.size() != t.columns.size())
        throw PlotError("repeatability table '" + t.title + "': row '" + r.label + "' has " +
                        std::to_string(r.values.size()) + " values for " + std::to_string(t.columns.size()) + " columns");
}

std::string MethodsCsv(const CompareReport& report) {
  std::ostringstream out;
  out << "dataset,method,input,status,usable,t_x_mm,t_y_mm,t_z_mm,rotvec_x_deg,rotvec_y_deg,rotvec_z_deg,"
         "target_spread_mm,point_spread_mm,crossval_mm,truth_rotation_deg,truth_translation_mm,"
         "table2_mean_mm,table2_variance_mm2,sigma_rotation_deg,sigma_translation_mm,uncertainty,rejected,"
         "rejected_observations,screening_iterations,solver_ms,wall_ms,message\n";
  for (const evaluation::DatasetComparison& d : report.datasets) {
    for (const MethodRow& r : internal::MethodRows(d)) {
      out << Csv(r.dataset) << "," << r.method << "," << r.input << "," << r.status << "," << (r.usable ? 1 : 0);
      for (int k = 0; k < 3; ++k) out << "," << (r.usable ? Num(r.t_mm[k], 6) : "");
      for (int k = 0; k < 3; ++k) out << "," << (r.usable ? Num(r.rotvec_deg[k], 6) : "");
      for (const auto* v : {&r.target_spread_mm, &r.point_spread_mm, &r.crossval_mm, &r.truth_rotation_deg,
                            &r.truth_translation_mm, &r.table2_mean_mm, &r.table2_variance_mm2, &r.sigma_rotation_deg,
                            &r.sigma_translation_mm})
        out << "," << (*v ? Num(**v, 6) : "");
      // Empty only when the method did not produce a mount; otherwise "computed" or "n/a: why".
      out << "," << (r.sigma_rotation_deg ? "computed" : Csv(r.uncertainty_note));
      out << "," << r.rejected << "," << r.rejected_observations << "," << r.screening_iterations << ","
          << Num(r.solver_ms, 3) << ","
          << Num(r.wall_ms, 3) << "," << Csv(r.message) << "\n";
    }
  }
  return out.str();
}

std::string Table2Csv(const CompareReport& report) {
  std::ostringstream out;
  out << "dataset,method,reference,point_id,sample,x_mm,y_mm,z_mm,distance_mm\n";
  for (const evaluation::DatasetComparison& d : report.datasets) {
    const internal::DistanceTable t = internal::DistanceTableOf(d);
    for (const evaluation::MethodRun* run : t.runs) {
      const evaluation::PointAccuracy& a = *internal::PointOf(*run);
      for (const evaluation::PointPrediction& p : a.samples)
        out << Csv(d.name) << "," << run->method << "," << (t.truth ? "true point" : "mean of predictions") << ","
            << a.point_id << "," << Csv(p.id) << "," << Num(1000.0 * p.p_in_world_m.x(), 6) << ","
            << Num(1000.0 * p.p_in_world_m.y(), 6) << "," << Num(1000.0 * p.p_in_world_m.z(), 6) << ","
            << Num(1000.0 * p.distance_m, 6) << "\n";
    }
  }
  return out.str();
}

std::string PointUncertaintyCsv(const CompareReport& report) {
  std::ostringstream out;
  out << "dataset,method,point_id,x_mm,y_mm,z_mm,sigma_mm,sigma_x_mm,sigma_y_mm,sigma_z_mm\n";
  for (const evaluation::DatasetComparison& d : report.datasets)
    for (const evaluation::MethodRun& run : d.runs)
      for (const PointUncertainty& p : run.result.fixed_point->point_uncertainty)
        out << Csv(d.name) << "," << run.method << "," << p.point_id << "," << Num(1000.0 * p.p_in_world_m.x(), 6) << ","
            << Num(1000.0 * p.p_in_world_m.y(), 6) << "," << Num(1000.0 * p.p_in_world_m.z(), 6) << ","
            << Num(1000.0 * p.sigma_m, 6) << "," << Num(1000.0 * p.axis_sigma_m.x(), 6) << ","
            << Num(1000.0 * p.axis_sigma_m.y(), 6) << "," << Num(1000.0 * p.axis_sigma_m.z(), 6) << "\n";
  return out.str();
}

std::string AgreementCsv(const CompareReport& report) {
  std::ostringstream out;
  out << "dataset,method_a,method_b,rotation_deg,translation_mm\n";
  for (const evaluation::DatasetComparison& d : report.datasets)
    for (const evaluation::Agreement& a : d.agreement)
      out << Csv(d.name) << "," << a.a << "," << a.b << "," << Num(a.rotation_deg, 6) << ","
          << Num(1000.0 * a.translation_m, 6) << "\n";
  return out.str();
}

std::string RejectedCsv(const CompareReport& report) {
  std::ostringstream out;
  // The free-text reason last; point_id, statistic and threshold only for an observation.
  out << "dataset,method,sample,stage,point_id,statistic,threshold,reason\n";
  for (const evaluation::DatasetComparison& d : report.datasets)
    for (const evaluation::MethodRun& run : d.runs) {
      for (const RejectedSample& s : run.dropped_before_solving)
        out << Csv(d.name) << "," << run.method << "," << Csv(s.id) << ",input,,,," << Csv(s.reason) << "\n";
      for (const RejectedSample& s : run.result.rejected)
        out << Csv(d.name) << "," << run.method << "," << Csv(s.id) << ",solver,,,," << Csv(s.reason) << "\n";
      for (const ScreenedPoint& p : run.result.rejected_points)
        out << Csv(d.name) << "," << run.method << "," << Csv(p.sample_id) << ",observation," << p.point_id << ","
            << Num(p.statistic, 6) << "," << Num(p.threshold, 6) << "," << Csv(p.reason) << "\n";
    }
  return out.str();
}

std::string MonteCarloCsv(const evaluation::MonteCarloResult& mc) {
  std::ostringstream out;
  out << "method,noise_level,trials,failed,rot_mean_deg,rot_median_deg,rot_p95_deg,trans_mean_mm,"
         "trans_median_mm,trans_p95_mm,crb_rotation_deg,crb_translation_mm,mean_time_ms\n";
  std::map<double, const evaluation::MonteCarloLevel*> levels;
  for (const auto& l : mc.levels) levels[l.noise_level] = &l;
  for (const evaluation::MonteCarloCell& c : mc.cells) {
    const evaluation::MonteCarloLevel& l = *levels.at(c.noise_level);
    out << c.method << "," << Num(c.noise_level, 4) << "," << c.trials << "," << c.failed << ","
        << Num(c.rotation_deg.mean, 6) << "," << Num(c.rotation_deg.median, 6) << "," << Num(c.rotation_deg.p95, 6)
        << "," << Num(c.translation_mm.mean, 6) << "," << Num(c.translation_mm.median, 6) << ","
        << Num(c.translation_mm.p95, 6) << "," << Num(l.crb_rotation_deg, 6) << "," << Num(l.crb_translation_mm, 6)
        << "," << Num(1000.0 * c.mean_time_s, 3) << "\n";
  }
  return out.str();
}

std::string RepeatabilityCsv(const CompareReport& report) {
  std::ostringstream out;
  out << "table,row,column,value\n";
  for (const RepeatabilityTable& t : report.repeatability)
    for (const auto& r : t.rows)
      for (std::size_t k = 0; k < r.values.size() && k < t.columns.size(); ++k)
        out << Csv(t.title) << "," << Csv(r.label) << "," << Csv(t.columns[k]) << "," << Num(r.values[k], 6) << "\n";
  return out.str();
}

std::string TouchPointsCsv(const CompareReport& report) {
  std::ostringstream out;
  out << "list,method,run,point,error_mm\n";
  for (std::size_t k = 0; k < report.touch_points.size(); ++k) {
    const TouchPointErrors& t = report.touch_points[k];
    for (std::size_t i = 0; i < t.errors_m.size(); ++i)
      out << k + 1 << "," << Csv(t.method) << "," << (t.runs.empty() ? "" : std::to_string(t.runs[i])) << ","
          << (t.points.empty() ? std::to_string(i + 1) : std::to_string(t.points[i])) << "," << Num(1000.0 * t.errors_m[i], 6) << "\n";
  }
  return out.str();
}

std::string MarkdownReport(const CompareReport& report, const std::vector<Plot>& plots) {
  std::ostringstream md;
  md << "# " << report.title << "\n\n";
  md << "Made by `" << report.command << "` (handeye " << report.tool_version << "). How to read it: "
     << "docs/REPORT.md. Every number here is in summary.json and in each method's result.json.\n\n";
  for (const evaluation::DatasetComparison& d : report.datasets) {
    md << "## Dataset " << d.name << "\n\n" << d.dataset_dir << ": " << d.inputs_summary << ".";
    if (!d.truth_points_source.empty()) md << " True points: " << d.truth_points_source << "; test samples: " << d.test_source << ".";
    md << "\n\n";
    for (const std::string& n : d.notes) md << "- note: " << n << "\n";
    md << "| method | input | status | t [mm] | rotation vector [deg] | 1-sigma [deg, mm] | target spread [mm] | "
          "point spread [mm] | k-fold [mm] | error vs truth [deg, mm] | rejected | time [ms] |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const MethodRow& r : internal::MethodRows(d)) {
      md << "| " << r.method << " | " << r.input << " | " << r.status << " | ";
      if (r.usable) {
        md << Num(r.t_mm[0], 3) << ", " << Num(r.t_mm[1], 3) << ", " << Num(r.t_mm[2], 3) << " | "
           << Num(r.rotvec_deg[0], 4) << ", " << Num(r.rotvec_deg[1], 4) << ", " << Num(r.rotvec_deg[2], 4) << " | "
           << (r.sigma_rotation_deg ? Num(*r.sigma_rotation_deg, 4) + ", " + Num(*r.sigma_translation_mm, 3)
                                    : MdCell(r.uncertainty_note))
           << " | " << Opt(r.target_spread_mm, 3) << " | " << Opt(r.point_spread_mm, 3) << " | " << Opt(r.crossval_mm, 3) << " | ";
        md << (r.truth_rotation_deg ? Num(*r.truth_rotation_deg, 4) + ", " + Num(*r.truth_translation_mm, 3) : "-");
        md << " | " << r.rejected << " | " << Num(r.wall_ms, 2) << " |\n";
      } else {
        md << MdCell(r.message) << " | | | | | | | | " << (r.ran ? Num(r.wall_ms, 2) : "") << " |\n";
      }
    }
    md << "\n";
    MdRemovals(d, md);
    // 1-sigma of P_B per fixed-point method (the first points; every point in point_uncertainty.csv).
    const std::vector<MethodRow> rows = internal::MethodRows(d);
    for (std::size_t k = 0; k < d.runs.size(); ++k) {
      if (!rows[k].fixed_points || !rows[k].usable) continue;
      const std::vector<PointUncertainty>& points = d.runs[k].result.fixed_point->point_uncertainty;
      md << "1-sigma of P_B (" << rows[k].method << ") [mm]: ";
      if (points.empty()) {
        md << MdCell(internal::NoUncertaintyNote(d.runs[k].result)) << "\n\n";
        continue;
      }
      constexpr std::size_t kListed = 24;
      for (std::size_t i = 0; i < points.size() && i < kListed; ++i)
        md << (i ? ", " : "") << "point " << points[i].point_id << ": " << Num(1000.0 * points[i].sigma_m, 4);
      if (points.size() > kListed) md << ", ... (" << points.size() << " points, all in point_uncertainty.csv)";
      md << "\n\n";
    }
    const internal::DistanceTable t2 = internal::DistanceTableOf(d);
    if (!t2.empty()) {
      md << (t2.truth ? "Seed 000 Table 2: distance of each test sample's P_B to the true point [mm]"
                      : "Seed 000 Table 2 without truth: distance of each calibration sample's P_B to the mean of the predictions [mm]")
         << " (point " << t2.point_id << "; Fig. 9 draws these rows; also table2.csv):\n\n| sample |";
      for (const auto* run : t2.runs) md << " " << run->method << " |";
      md << "\n|---|";
      for (std::size_t m = 0; m < t2.runs.size(); ++m) md << "---|";
      md << "\n";
      for (std::size_t i = 0; i < t2.sample_ids.size(); ++i) {
        md << "| " << MdCell(t2.sample_ids[i]) << " |";
        for (const std::optional<double>& v : t2.distance_mm[i]) md << " " << (v ? Num(*v, 3) : "") << " |";
        md << "\n";
      }
      md << "| average |";
      for (double v : t2.average_mm) md << " " << Num(v, 3) << " |";
      md << "\n| variance [mm^2] |";
      for (double v : t2.variance_mm2) md << " " << Num(v, 4) << " |";
      md << "\n\n";
    }
  }
  if (report.monte_carlo) {
    const evaluation::MonteCarloResult& mc = *report.monte_carlo;
    md << "## Monte Carlo: scenario " << mc.options.scenario << ", " << mc.options.trials << " trials per noise level\n\n";
    md << "| method | noise | rotation mean / median / p95 [deg] | translation mean / median / p95 [mm] | failed |\n|---|---|---|---|---|\n";
    for (const evaluation::MonteCarloCell& c : mc.cells)
      md << "| " << c.method << " | " << Num(c.noise_level, 2) << " | " << Num(c.rotation_deg.mean, 4) << " / "
         << Num(c.rotation_deg.median, 4) << " / " << Num(c.rotation_deg.p95, 4) << " | " << Num(c.translation_mm.mean, 3)
         << " / " << Num(c.translation_mm.median, 3) << " / " << Num(c.translation_mm.p95, 3) << " | " << c.failed << " |\n";
    md << "\n| noise | Cramer-Rao bound rotation [deg] | translation [mm] |\n|---|---|---|\n";
    for (const auto& l : mc.levels)
      md << "| " << Num(l.noise_level, 2) << " | " << Num(l.crb_rotation_deg, 4) << " | " << Num(l.crb_translation_mm, 3) << " |\n";
    for (const auto& [m, why] : mc.not_run) md << "\n- not run: " << m << ": " << MdCell(why);
    md << "\n\n";
  }
  for (const RepeatabilityTable& t : report.repeatability) {
    md << "## " << t.title << "\n\n" << t.source << "\n\n| |";
    for (const std::string& c : t.columns) md << " " << MdCell(c) << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < t.columns.size(); ++k) md << "---|";
    md << "\n";
    for (const auto& r : t.rows) {
      md << "| " << MdCell(r.label) << " |";
      for (double v : r.values) md << " " << Num(v, 4) << " |";
      md << "\n";
    }
    md << "\n";
  }
  if (!report.touch_points.empty()) {
    md << "## Seed 002 Fig. 8: error at the touched points\n\n" << report.touch_points.front().source
       << " (every touched point of every run; touch_points.csv)\n\n| method | touched points | mean [mm] | median [mm] | p95 [mm] | max [mm] |\n|---|---|---|---|---|---|\n";
    for (const TouchPointErrors& t : report.touch_points) {
      const evaluation::ErrorStats st = internal::TouchStatsMm(t);
      md << "| " << MdCell(t.method) << " | " << st.count << " | " << Num(st.mean, 3) << " | " << Num(st.median, 3) << " | "
         << Num(st.p95, 3) << " | " << Num(st.max, 3) << " |\n";
    }
    md << "\n";
  }
  md << "## Figures\n\n";
  for (const Plot& p : plots) md << "- [" << p.title << "](plots/" << p.name << ".svg)\n";
  return md.str();
}

}  // namespace handeye::report
