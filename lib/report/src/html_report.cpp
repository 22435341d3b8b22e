// index.html of the comparison report: one self-contained page (inline CSS, inline SVG, a small
// inline script that records where each figure was laid out, for the browser test).
#include <map>
#include <set>
#include <sstream>

#include "handeye/io/file_util.h"
#include "handeye/report/compare_report.h"
#include "rows.h"

namespace handeye::report {
namespace {

using internal::MethodRow;
using internal::Num;
using internal::Opt;

std::string Esc(const std::string& s) { return io::XmlEscape(s); }

const char* kCss = R"(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 0 auto; max-width: 1200px; padding: 16px 24px; color: #222; background: #fff; }
h1 { font-size: 26px; margin-bottom: 4px; } h2 { border-bottom: 2px solid #4477aa; padding-bottom: 4px; margin-top: 36px; }
h3 { margin-top: 24px; } p.meta { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 8px 0 16px 0; font-size: 13px; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: right; vertical-align: top; }
th { background: #eef2f7; } td.l, th.l { text-align: left; }
tr.bad td { color: #a33; } tr.notrun td { color: #777; font-style: italic; }
td.best { background: #e3f4e3; font-weight: bold; } td.na, p.na { color: #777; font-style: italic; }
figure.plot { margin: 12px 0 24px 0; border: 1px solid #ddd; padding: 8px; }
figure.plot svg { width: 100%; height: auto; display: block; }
figcaption { font-size: 13px; color: #333; margin-top: 6px; }
.note { color: #555; font-size: 13px; } details { margin: 8px 0; } code { background: #f4f4f4; padding: 1px 4px; }
)";

// Records every figure's box (page coordinates, CSS pixels) and the page size in the DOM, so a
// headless browser's --dump-dom shows where each figure was drawn.
const char* kScript = R"(
window.addEventListener('load', function () {
  var out = [];
  document.querySelectorAll('figure.plot').forEach(function (f) {
    var svg = f.querySelector('svg');
    var r = (svg || f).getBoundingClientRect();
    out.push({id: f.id, x: r.left + window.scrollX, y: r.top + window.scrollY, width: r.width, height: r.height,
              has_svg: !!svg, elements: svg ? svg.querySelectorAll('path,line,rect,circle,polyline,polygon,text').length : 0});
  });
  var pre = document.getElementById('figure-boxes');
  // Content size, not the window's: a screenshot taller than the window would miss figures.
  var body = document.body.getBoundingClientRect();
  pre.textContent = JSON.stringify({page_width: Math.ceil(body.right + window.scrollX),
                                    page_height: Math.ceil(body.bottom + window.scrollY), figures: out});
});
)";

void Figures(std::ostringstream& h, const std::vector<Plot>& plots, const std::vector<std::string>& svgs,
             const std::string& section, std::set<std::size_t>* placed) {
  for (std::size_t k = 0; k < plots.size(); ++k) {
    if (placed->count(k) || (!section.empty() && plots[k].section != section)) continue;
    placed->insert(k);
    h << "<figure class=\"plot\" id=\"fig-" << plots[k].name << "\">\n" << svgs[k] << "\n<figcaption>"
      << Esc(plots[k].title) << " (<code>plots/" << plots[k].name << ".svg</code>)</figcaption></figure>\n";
  }
}

// The 1-sigma of P_B (every fixed point in the world frame) per fixed-point method that ran: one
// table per method (point id, the estimate, sqrt(trace) and per-axis sigmas, millimetres), folded
// when it has more rows than fit on a screen; a method without one says why.
void PointUncertaintySection(std::ostringstream& h, const evaluation::DatasetComparison& d,
                             const std::vector<MethodRow>& rows, const std::string& stem) {
  bool any = false;
  for (const MethodRow& r : rows) any = any || (r.fixed_points && r.usable);
  if (!any) return;
  h << "<h3>1-sigma of the fixed points P_B [mm]</h3>\n<p class=\"note\">Each fixed point in the "
    << internal::WorldFrame(d.setup) << " frame as the method estimates it, with its 1-sigma from the same covariance "
       "as the camera mount's (sqrt(trace): expected RMS error; then per axis). Also point_uncertainty.csv.</p>\n";
  constexpr std::size_t kOpenRows = 24;
  for (std::size_t k = 0; k < d.runs.size(); ++k) {
    const MethodRow& r = rows[k];
    if (!r.fixed_points || !r.usable) continue;
    const std::vector<PointUncertainty>& points = d.runs[k].result.fixed_point->point_uncertainty;
    if (points.empty()) {
      h << "<p class=\"note na\">P_B 1-sigma (" << Esc(r.method) << "): "
        << Esc(internal::NoUncertaintyNote(d.runs[k].result)) << "</p>\n";
      continue;
    }
    h << "<details" << (points.size() <= kOpenRows ? " open" : "") << "><summary>" << Esc(r.method) << ": "
      << points.size() << " point(s)</summary><table class=\"point-sigma\" id=\"pointsigma-" << stem << "-"
      << internal::Stem(r.method) << "\"><tr><th>point id</th><th>P_B x [mm]</th><th>y [mm]</th><th>z [mm]</th>"
         "<th>1-sigma [mm]</th><th>x [mm]</th><th>y [mm]</th><th>z [mm]</th></tr>\n";
    for (const PointUncertainty& p : points)
      h << "<tr><td>" << p.point_id << "</td><td>" << Num(1000.0 * p.p_in_world_m.x(), 3) << "</td><td>"
        << Num(1000.0 * p.p_in_world_m.y(), 3) << "</td><td>" << Num(1000.0 * p.p_in_world_m.z(), 3) << "</td><td>"
        << Num(1000.0 * p.sigma_m, 4) << "</td><td>" << Num(1000.0 * p.axis_sigma_m.x(), 4) << "</td><td>"
        << Num(1000.0 * p.axis_sigma_m.y(), 4) << "</td><td>" << Num(1000.0 * p.axis_sigma_m.z(), 4) << "</td></tr>\n";
    h << "</table></details>\n";
  }
}

void DatasetSection(std::ostringstream& h, const evaluation::DatasetComparison& d, const std::string& stem,
                    const std::vector<Plot>& plots, const std::vector<std::string>& svgs, std::set<std::size_t>* placed) {
  const std::vector<MethodRow> rows = internal::MethodRows(d);
  h << "<h2 id=\"ds-" << stem << "\">Dataset " << Esc(d.name) << "</h2>\n<p class=\"meta\"><code>" << Esc(d.dataset_dir)
    << "</code>: " << Esc(d.inputs_summary) << ".";
  if (!d.truth_points_source.empty())
    h << " True points: " << Esc(d.truth_points_source) << "; test samples: " << Esc(d.test_source) << ".";
  else if (!d.truth)
    h << " No ground truth: the ground-truth-free metrics (spread, k-fold, agreement) are what tells the methods apart.";
  h << "</p>\n";
  for (const std::string& n : d.notes) h << "<p class=\"note\">note: " << Esc(n) << "</p>\n";

  // Best value per column among usable methods.
  auto best = [&](std::optional<double> MethodRow::*f) {
    std::optional<double> b;
    for (const MethodRow& r : rows)
      if (r.usable && r.*f && (!b || *(r.*f) < *b)) b = r.*f;
    return b;
  };
  const auto b_ts = best(&MethodRow::target_spread_mm), b_ps = best(&MethodRow::point_spread_mm),
             b_cv = best(&MethodRow::crossval_mm), b_tt = best(&MethodRow::truth_translation_mm);
  auto cell = [](const std::optional<double>& v, const std::optional<double>& b, int digits) {
    const bool is_best = v && b && *v == *b;
    return std::string(is_best ? "<td class=\"best\">" : "<td>") + Opt(v, digits) + "</td>";
  };
  h << "<table class=\"methods\" id=\"methods-" << stem << "\"><tr><th class=\"l\">method</th><th class=\"l\">input</th><th class=\"l\">status</th>"
       "<th>" << internal::MountName(d.setup) << " t [mm]</th><th>rotation vector [deg]</th>"
       "<th>1-sigma rotation [deg]</th><th>1-sigma t [mm]</th><th>target spread [mm]</th>"
       "<th>fixed-point spread [mm]</th><th>k-fold error [mm]</th><th>error vs truth rot [deg]</th>"
       "<th>error vs truth t [mm]</th><th>rejected</th><th>solver [ms]</th><th>wall [ms]</th></tr>\n";
  for (const MethodRow& r : rows) {
    if (!r.usable) {
      h << "<tr class=\"" << (r.ran ? "bad" : "notrun") << "\"><td class=\"l\">" << Esc(r.method) << "</td><td class=\"l\">"
        << Esc(r.input) << "</td><td class=\"l\">" << Esc(r.status) << "</td><td class=\"l\" colspan=\"11\">"
        << Esc(r.message) << "</td><td>" << (r.ran ? Num(r.wall_ms, 2) : "-") << "</td></tr>\n";
      continue;
    }
    h << "<tr><td class=\"l\">" << Esc(r.method) << "</td><td class=\"l\">" << Esc(r.input) << "</td><td class=\"l\">"
      << Esc(r.status) << "</td><td>" << Num(r.t_mm[0], 3) << ", " << Num(r.t_mm[1], 3) << ", " << Num(r.t_mm[2], 3)
      << "</td><td>" << Num(r.rotvec_deg[0], 4) << ", " << Num(r.rotvec_deg[1], 4) << ", " << Num(r.rotvec_deg[2], 4)
      << "</td>"
      << (r.sigma_rotation_deg ? "<td class=\"sigma\">" + Num(*r.sigma_rotation_deg, 4) + "</td><td class=\"sigma\">" +
                                     Num(*r.sigma_translation_mm, 3) + "</td>"
                               : "<td class=\"l sigma na\" colspan=\"2\">" + Esc(r.uncertainty_note) + "</td>")
      << cell(r.target_spread_mm, b_ts, 3) << cell(r.point_spread_mm, b_ps, 3)
      << (r.crossval_mm ? cell(r.crossval_mm, b_cv, 3) : "<td title=\"" + Esc(r.crossval_note) + "\">-</td>")
      << "<td>" << Opt(r.truth_rotation_deg, 4) << "</td>" << cell(r.truth_translation_mm, b_tt, 3) << "<td>"
      << r.rejected << "</td><td>" << Num(r.solver_ms, 2) << "</td><td>" << Num(r.wall_ms, 2) << "</td></tr>\n";
  }
  h << "</table>\n<p class=\"note\">Target spread: distance of each sample's predicted target pose to their mean "
       "(the common residual). Fixed-point spread: the same for every fixed point (board corner or measured point) in the "
    << internal::WorldFrame(d.setup)
    << " frame. k-fold: calibrate on 4/5 of the samples, predict the fixed points of the rest. 1-sigma: the expected RMS error of the camera mount "
       "from the method's own covariance (rotation: sqrt(trace) in degrees, translation in millimetres); n/a: the method "
       "gives none, and why. Green: best of the column.</p>\n";
  for (const MethodRow& r : rows)
    for (const std::string& w : r.warnings) h << "<p class=\"note\">warning (" << Esc(r.method) << "): " << Esc(w) << "</p>\n";
  // Uncertainty: how each method's 1-sigma of the camera mount was obtained (the numbers
  // are the table's columns), then the 1-sigma of every fixed point P_B of the fixed-point methods.
  for (const evaluation::MethodRun& run : d.runs) {
    const MountUncertainty& u = run.result.uncertainty;
    if (!run.result.usable() || !u.available) continue;
    h << "<p class=\"note\">1-sigma (" << Esc(run.method) << "): rotation " << Num(u.rotation_sigma_deg, 4)
      << " deg, translation " << Num(1000.0 * u.translation_sigma_m, 3) << " mm (noise " << Num(u.noise_sigma, 3)
      << " " << Esc(u.noise_unit) << ", " << u.dof << " dof; " << Esc(u.message) << ")</p>\n";
  }
  PointUncertaintySection(h, d, rows, stem);

  // Rejected samples and, beside them, the single observations of the samples kept.
  std::ostringstream rej;
  int n_rej = 0;
  for (const evaluation::MethodRun& run : d.runs) {
    for (const RejectedSample& s : run.dropped_before_solving)
      rej << "<tr><td class=\"l\">" << Esc(run.method) << "</td><td class=\"l\">" << Esc(s.id) << "</td><td class=\"l\">input</td><td class=\"l\">" << Esc(s.reason) << "</td></tr>\n", ++n_rej;
    for (const RejectedSample& s : run.result.rejected)
      rej << "<tr><td class=\"l\">" << Esc(run.method) << "</td><td class=\"l\">" << Esc(s.id) << "</td><td class=\"l\">solver</td><td class=\"l\">" << Esc(s.reason) << "</td></tr>\n", ++n_rej;
    // Closed-loop's point test.
    for (const ScreenedPoint& p : run.result.rejected_points)
      rej << "<tr><td class=\"l\">" << Esc(run.method) << "</td><td class=\"l\">" << Esc(p.sample_id) << ", point " << p.point_id
          << "</td><td class=\"l\">observation</td><td class=\"l\">" << Esc(p.reason) << "</td></tr>\n", ++n_rej;
  }
  h << "<h3>Rejected samples and observations</h3>\n";
  if (n_rej == 0) h << "<p class=\"note\">No method rejected a sample or an observation.</p>\n";
  else h << "<details open><summary>" << n_rej << " rejections</summary><table><tr><th class=\"l\">method</th><th class=\"l\">sample</th>"
            "<th class=\"l\">stage</th><th class=\"l\">reason</th></tr>\n" << rej.str() << "</table></details>\n";

  // Agreement matrix.
  if (!d.agreement.empty()) {
    std::vector<std::string> names;
    std::map<std::pair<std::string, std::string>, const evaluation::Agreement*> pair;
    for (const evaluation::Agreement& a : d.agreement) {
      pair[{a.a, a.b}] = &a;
      pair[{a.b, a.a}] = &a;
      for (const std::string& n : {a.a, a.b})
        if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
    h << "<h3>Agreement between methods</h3>\n<p class=\"note\">Difference of the camera mounts, rotation [deg] / "
         "translation [mm].</p>\n<table><tr><th></th>";
    for (const std::string& n : names) h << "<th>" << Esc(n) << "</th>";
    h << "</tr>\n";
    for (const std::string& a : names) {
      h << "<tr><th class=\"l\">" << Esc(a) << "</th>";
      for (const std::string& b : names) {
        const auto it = pair.find({a, b});
        h << "<td>" << (it == pair.end() ? "" : Num(it->second->rotation_deg, 3) + " / " + Num(1000.0 * it->second->translation_m, 2)) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
  }

  // Seed 000 Table 2 (against the true point), or the same table against the mean of the
  // predictions without truth: the rows Fig. 9 draws.
  const internal::DistanceTable t2 = internal::DistanceTableOf(d);
  if (!t2.empty()) {
    if (t2.truth)
      h << "<h3>Seed 000 Table 2: distance of P_B to the true point [mm]</h3>\n<p class=\"note\">Point id " << t2.point_id
        << ", test samples: " << Esc(d.test_source) << ". Fig. 9 below draws these rows.</p>\n";
    else
      h << "<h3>Seed 000 Table 2 without truth: distance of P_B to the mean of its predictions [mm]</h3>\n<p class=\"note\">"
           "Point id " << t2.point_id << ", over the calibration samples (no true point: this is the fluctuation of "
           "Fig. 8 as a distance, not an accuracy). Fig. 9 below draws these rows.</p>\n";
    h << "<table class=\"table2\" id=\"table2-" << stem << "\"><tr><th class=\"l\">sample</th>";
    for (const auto* run : t2.runs) h << "<th>" << Esc(run->method) << "</th>";
    h << "</tr>\n";
    for (std::size_t i = 0; i < t2.sample_ids.size(); ++i) {
      h << "<tr><td class=\"l\">" << Esc(t2.sample_ids[i]) << "</td>";
      for (const std::optional<double>& v : t2.distance_mm[i]) h << "<td>" << (v ? Num(*v, 3) : "") << "</td>";
      h << "</tr>\n";
    }
    h << "<tr><th class=\"l\">average</th>";
    for (double v : t2.average_mm) h << "<th>" << Num(v, 3) << "</th>";
    h << "</tr>\n<tr><th class=\"l\">variance [mm^2]</th>";
    for (double v : t2.variance_mm2) h << "<th>" << Num(v, 4) << "</th>";
    h << "</tr></table>\n";
  }
  h << "<h3>Figures</h3>\n";
  Figures(h, plots, svgs, stem, placed);
}

}  // namespace

std::string HtmlReport(const CompareReport& report, const std::vector<Plot>& plots, const std::vector<std::string>& svgs) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << Esc(report.title)
    << "</title>\n<style>" << kCss << "</style>\n<script>" << kScript << "</script>\n</head><body>\n";
  h << "<h1>" << Esc(report.title) << "</h1>\n<p class=\"meta\">Made by <code>" << Esc(report.command) << "</code>, handeye "
    << Esc(report.tool_version) << ". Every number on this page is in <code>summary.json</code> and in each method's "
    << "<code>result.json</code>; tables as CSV beside this file. How to read it: docs/REPORT.md.</p>\n<ul>\n";
  const std::vector<std::string> stems = internal::DatasetStems(report);
  for (std::size_t k = 0; k < report.datasets.size(); ++k)
    h << "<li><a href=\"#ds-" << stems[k] << "\">Dataset " << Esc(report.datasets[k].name) << "</a></li>\n";
  if (report.monte_carlo) h << "<li><a href=\"#monte-carlo\">Monte Carlo</a></li>\n";
  if (!report.repeatability.empty() || !report.touch_points.empty()) h << "<li><a href=\"#repeatability\">Repeatability and touch points</a></li>\n";
  h << "</ul>\n";
  std::set<std::size_t> placed;
  for (std::size_t k = 0; k < report.datasets.size(); ++k) DatasetSection(h, report.datasets[k], stems[k], plots, svgs, &placed);
  if (report.monte_carlo) {
    const evaluation::MonteCarloResult& mc = *report.monte_carlo;
    h << "<h2 id=\"monte-carlo\">Monte Carlo: scenario " << Esc(mc.options.scenario) << "</h2>\n<p class=\"meta\">"
      << mc.options.trials << " trials per noise level, " << mc.options.scene.train_samples << " samples each, "
      << mc.options.scene.point_ids.size() << " point(s) per sample, " << mc.options.scene.outlier_count
      << " outlier sample(s) per trial, seed " << mc.options.seed << "; " << Num(mc.elapsed_s, 1)
      << " s. Error of the camera mount against the simulated truth.</p>\n";
    h << "<table><tr><th class=\"l\">method</th><th>noise level</th><th>rotation mean [deg]</th><th>median</th><th>p95</th>"
         "<th>translation mean [mm]</th><th>median</th><th>p95</th><th>failed</th><th>time [ms]</th></tr>\n";
    for (const evaluation::MonteCarloCell& c : mc.cells)
      h << "<tr><td class=\"l\">" << Esc(c.method) << "</td><td>" << Num(c.noise_level, 2) << "</td><td>" << Num(c.rotation_deg.mean, 4)
        << "</td><td>" << Num(c.rotation_deg.median, 4) << "</td><td>" << Num(c.rotation_deg.p95, 4) << "</td><td>"
        << Num(c.translation_mm.mean, 3) << "</td><td>" << Num(c.translation_mm.median, 3) << "</td><td>" << Num(c.translation_mm.p95, 3)
        << "</td><td" << (c.failed ? " title=\"" + Esc(c.first_failure) + "\"" : "") << ">" << c.failed << "</td><td>"
        << Num(1000.0 * c.mean_time_s, 2) << "</td></tr>\n";
    h << "</table>\n<table><tr><th>noise level</th><th>depth sigma at 0.5 m [mm]</th><th>pixel sigma [px]</th>"
         "<th>Cramer-Rao bound rotation [deg]</th><th>translation [mm]</th></tr>\n";
    for (const evaluation::MonteCarloLevel& l : mc.levels)
      h << "<tr><td>" << Num(l.noise_level, 2) << "</td><td>" << Num(500.0 * l.depth_noise_fraction, 3) << "</td><td>"
        << Num(l.pixel_sigma_px, 3) << "</td><td>" << Num(l.crb_rotation_deg, 4) << "</td><td>" << Num(l.crb_translation_mm, 3) << "</td></tr>\n";
    h << "</table>\n";
    for (const auto& [m, why] : mc.not_run) h << "<p class=\"note\">not run: " << Esc(m) << ": " << Esc(why) << "</p>\n";
    Figures(h, plots, svgs, "mc", &placed);
  }
  if (!report.repeatability.empty() || !report.touch_points.empty()) {
    h << "<h2 id=\"repeatability\">Repeatability and touch points</h2>\n";
    for (const RepeatabilityTable& t : report.repeatability) {
      h << "<h3>" << Esc(t.title) << "</h3>\n<p class=\"note\">" << Esc(t.source) << "</p>\n<table><tr><th></th>";
      for (const std::string& c : t.columns) h << "<th>" << Esc(c) << "</th>";
      h << "</tr>\n";
      for (const auto& r : t.rows) {
        h << "<tr><th class=\"l\">" << Esc(r.label) << "</th>";
        for (double v : r.values) h << "<td>" << Num(v, 4) << "</td>";
        h << "</tr>\n";
      }
      h << "</table>\n";
    }
    if (!report.touch_points.empty()) {
      h << "<h3>Seed 002 Fig. 8: error at the touched points</h3>\n<p class=\"note\">Every touched point of every "
           "calibration (the robot is sent to the point its camera predicts and arrives with its own absolute error): "
        << Esc(report.touch_points.front().source) << ". Also touch_points.csv; the figures below draw the same errors.</p>\n"
        << "<table class=\"touch\"><tr><th class=\"l\">method</th><th>touched points</th><th>mean [mm]</th>"
           "<th>median [mm]</th><th>p95 [mm]</th><th>max [mm]</th></tr>\n";
      for (const TouchPointErrors& t : report.touch_points) {
        const evaluation::ErrorStats st = internal::TouchStatsMm(t);
        h << "<tr><td class=\"l\">" << Esc(t.method) << "</td><td>" << st.count << "</td><td>" << Num(st.mean, 3)
          << "</td><td>" << Num(st.median, 3) << "</td><td>" << Num(st.p95, 3) << "</td><td>" << Num(st.max, 3) << "</td></tr>\n";
      }
      h << "</table>\n";
    }
    Figures(h, plots, svgs, "touch", &placed);
  }
  // Anything not placed above (should not happen) still shows.
  Figures(h, plots, svgs, "", &placed);
  h << "<pre id=\"figure-boxes\" style=\"display:none\"></pre>\n</body></html>\n";
  return h.str();
}

}  // namespace handeye::report
