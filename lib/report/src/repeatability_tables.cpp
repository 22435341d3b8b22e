#include "handeye/report/compare_report.h"

namespace handeye::report {

std::vector<RepeatabilityTable> RepeatabilityTables(const evaluation::RepeatabilityResult& result,
                                                    const std::string& source, int first_runs) {
  std::vector<RepeatabilityTable> tables;
  for (const evaluation::RepeatabilitySummary& s : result.summary) {
    if (s.motions == "-") continue;  // the true mount: no calibration to repeat
    RepeatabilityTable t;
    t.title = "Seed 002 Tables 1-2: repeatability of " + s.method + " (" + s.motions + " motions, " +
              std::to_string(s.runs_ok) + " runs, " + std::to_string(s.runs_failed) + " failed)";
    t.source = source;
    t.columns = {"x [mm]", "y [mm]", "z [mm]", "Rx [deg]", "Ry [deg]", "Rz [deg]"};
    int shown = 0;
    for (const evaluation::RepeatabilityRow& r : result.rows) {
      if (r.method != s.method || r.motions != s.motions || !r.ok || shown >= first_runs) continue;
      t.rows.push_back({"run " + std::to_string(r.run), {r.x_mm, r.y_mm, r.z_mm, r.rx_deg, r.ry_deg, r.rz_deg}});
      ++shown;
    }
    t.rows.push_back({"mean", {s.mean, s.mean + 6}});
    t.rows.push_back({"std", {s.std, s.std + 6}});
    tables.push_back(std::move(t));
  }
  return tables;
}

std::vector<TouchPointErrors> TouchPointErrorsOf(const evaluation::RepeatabilityResult& result,
                                                 const std::string& source) {
  std::vector<TouchPointErrors> out;
  for (const evaluation::RepeatabilitySummary& s : result.summary) {
    TouchPointErrors e;
    const bool truth = s.motions == "-";
    e.method = truth ? s.method + " (true mount)" : s.method + " (" + s.motions + ")";
    e.title = "Seed 002 Fig. 8: error at every touched point, " + e.method;
    e.source = source;
    for (const evaluation::RepeatabilityRow& r : result.rows) {
      if (r.method != s.method || r.motions != s.motions || !r.ok) continue;
      for (std::size_t k = 0; k < r.touch_errors_mm.size(); ++k) {
        e.errors_m.push_back(1e-3 * r.touch_errors_mm[k]);
        e.runs.push_back(r.run);
        e.points.push_back(static_cast<int>(k) + 1);
      }
    }
    if (!e.errors_m.empty()) out.push_back(std::move(e));
  }
  return out;
}

}  // namespace handeye::report
