// The gnuplot scripts of the comparison report (rendered by plots.cpp).
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "handeye/report/compare_report.h"
#include "rows.h"

namespace handeye::report {
namespace {

using internal::MethodRow;
using internal::Num;
using internal::PointOf;

// gnuplot word list of method names ("a" "b"), for word(names, i).
std::string Words(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

std::string OptCell(const std::optional<double>& v) { return v ? Num(*v, 6) : "-"; }

// Twelve distinguishable colours (gnuplot's default cycle repeats after eight, and the registry
// has more methods than that).
const char* kCommon =
    "set linetype 1 lc rgb '#1f77b4'\nset linetype 2 lc rgb '#ff7f0e'\nset linetype 3 lc rgb '#2ca02c'\n"
    "set linetype 4 lc rgb '#d62728'\nset linetype 5 lc rgb '#9467bd'\nset linetype 6 lc rgb '#8c564b'\n"
    "set linetype 7 lc rgb '#e377c2'\nset linetype 8 lc rgb '#7f7f7f'\nset linetype 9 lc rgb '#bcbd22'\n"
    "set linetype 10 lc rgb '#17becf'\nset linetype 11 lc rgb '#000080'\nset linetype 12 lc rgb '#808000'\n"
    "set linetype cycle 12\n"
    "set grid ytics lc rgb '#dddddd'\n"
    "set border 3\nset tics nomirror\n"
    "set key outside right top vertical Left reverse noenhanced\n";

Plot OverviewPlot(const evaluation::DatasetComparison& d, const std::string& stem) {
  std::ostringstream data;
  data << "method target_spread point_spread kfold truth_t\n";
  int n = 0;
  for (const MethodRow& r : internal::MethodRows(d)) {
    if (!r.usable) continue;
    data << r.method << " " << OptCell(r.target_spread_mm) << " " << OptCell(r.point_spread_mm) << " "
         << OptCell(r.crossval_mm) << " " << OptCell(r.truth_translation_mm) << "\n";
    ++n;
  }
  Plot p;
  p.name = stem + "-overview";
  p.title = d.name + ": consistency and accuracy per method (lower is better)";
  std::ostringstream s;
  s << kCommon << "set key outside top center horizontal Left reverse noenhanced maxrows 2\n"
    << "set datafile missing '-'\nset style data histogram\nset style histogram cluster gap 1\n"
    << "set style fill solid 0.85 border -1\nset boxwidth 0.9\nset xtics rotate by -35 noenhanced\n"
    << "set ylabel 'distance [mm]'\nset yrange [0:*]\nset xlabel 'method'\n"
    << "plot 'm.dat' using 2:xtic(1) title 'target spread in the " << internal::WorldFrame(d.setup)
    << " frame (mean)', '' using 3 title 'fixed-point spread (mean)', '' using 4 title 'k-fold prediction error (mean)'";
  if (d.truth) s << ", '' using 5 title 'error of the translation vs truth'";
  s << "\n";
  p.script = s.str();
  p.data_files["m.dat"] = data.str();
  p.width_px = 900;
  p.height_px = 420;
  (void)n;
  return p;
}

Plot TimingPlot(const evaluation::DatasetComparison& d, const std::string& stem) {
  std::ostringstream data;
  for (const MethodRow& r : internal::MethodRows(d))
    if (r.ran) data << r.method << " " << Num(std::max(r.wall_ms, 1e-3), 4) << "\n";
  Plot p;
  p.name = stem + "-timing";
  p.title = d.name + ": time of each method (wall clock, input conversion included)";
  p.script = std::string(kCommon) +
             "set style fill solid 0.85 border -1\nset boxwidth 0.7\nset xtics rotate by -35 noenhanced\n"
             "set logscale y\nset ylabel 'time [ms] (log scale)'\nset xlabel 'method'\nunset key\n"
             "plot 't.dat' using 0:2:xtic(1) with boxes lc rgb '#4477aa'\n";
  p.data_files["t.dat"] = data.str();
  return p;
}

// Seed 000 Fig. 6: every screening iteration's test statistic per sample, with its threshold.
Plot ScreeningPlot(const evaluation::DatasetComparison& d, const evaluation::MethodRun& run, const std::string& stem) {
  const std::vector<ScreeningIteration>& its = run.result.fixed_point->screening;
  std::ostringstream data;
  double threshold = 0.0, top = 0.0, bottom = 1e300;
  std::size_t max_samples = 0;
  for (std::size_t k = 0; k < its.size(); ++k) {
    if (k) data << "\n\n";
    int i = 0;
    for (const ScreeningSample& s : its[k].samples) {
      data << ++i << " " << Num(s.statistic, 6) << " " << (s.accepted ? 1 : 0) << "\n";
      threshold = std::max(threshold, s.threshold);
      top = std::max(top, s.statistic);
      if (s.statistic > 0.0) bottom = std::min(bottom, s.statistic);
    }
    max_samples = std::max(max_samples, its[k].samples.size());
  }
  const bool z = !its.empty() && its.front().rule == ScreeningRule::kZScore;
  Plot p;
  p.name = stem + "-fig6-" + run.method;
  p.title = d.name + ", " + run.method + ": seed 000 Fig. 6, " + (z ? "max |Z| of P_B" : "chi-square statistic") +
            " per sample and screening iteration, threshold dashed";
  std::ostringstream s;
  s << kCommon << "set xlabel 'sample (input order)'\n"
    << "set ylabel '" << (z ? "max |Z| over x, y, z [1]" : "chi-square statistic [1] (log scale)") << "'\n"
    // The chi-square of a gross outlier is orders of magnitude above the threshold: log axis.
    << (z ? "set yrange [0:" + Num(1.15 * std::max(top, threshold), 6) + "]\n"
          : "set logscale y\nset yrange [" + Num(std::max(bottom, 1e-3) / 2.0, 6) + ":" + Num(2.0 * std::max(top, threshold), 6) + "]\n")
    << "set xrange [0:" << max_samples + 1 << "]\n"
    << "plot for [i=0:" << its.size() - 1 << "] 's.dat' index i using ($1+0.12*i):2 with points pt 7 ps 0.8 "
    << "title sprintf('iteration %d', i+1), " << Num(threshold, 6)
    << " with lines dt 2 lw 2 lc rgb '#cc3311' title 'threshold " << Num(threshold, 2) << "'\n";
  p.script = s.str();
  p.data_files["s.dat"] = data.str();
  return p;
}

// Seed 000 Fig. 8: coordinates of P_B per sample and method, relative to the true point.
Plot FluctuationPlot(const evaluation::DatasetComparison& d, const std::string& stem, bool truth) {
  Plot p;
  p.name = stem + "-fig8";
  std::vector<std::string> names;
  for (const evaluation::MethodRun& run : d.runs) {
    const evaluation::PointAccuracy* a = PointOf(run);
    if (!a) continue;
    std::ostringstream data;
    int i = 0;
    for (const evaluation::PointPrediction& s : a->samples) {
      const Eigen::Vector3d dev = 1000.0 * (s.p_in_world_m - a->true_p_in_world_m);
      data << ++i << " " << Num(dev.x(), 6) << " " << Num(dev.y(), 6) << " " << Num(dev.z(), 6) << "\n";
    }
    names.push_back(run.method);
    p.data_files["f" + std::to_string(names.size()) + ".dat"] = data.str();
  }
  const std::string ref = truth ? "true point" : "mean of the predictions";
  p.title = d.name + ": seed 000 Fig. 8, coordinates of P_B per sample (" + (truth ? d.test_source : "the calibration samples") +
            ") minus the " + ref;
  std::ostringstream s;
  s << "names = '" << Words(names) << "'\n" << kCommon << "set multiplot layout 3,1\n"
    << "set lmargin at screen 0.09\nset rmargin at screen 0.74\n";
  const char* axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    s << "set ylabel '" << axes[k] << " - " << axes[k] << "_{ref} [mm]'\n";
    if (k == 2) s << "set xlabel 'sample'\n";
    if (k > 0) s << "unset key\n";
    s << "plot for [i=1:words(names)] sprintf('f%d.dat', i) using 1:" << k + 2
      << " with linespoints pt 7 ps 0.5 title word(names, i)\n";
  }
  s << "unset multiplot\n";
  p.script = s.str();
  p.width_px = 900;
  p.height_px = 760;
  return p;
}

// Seed 000 Fig. 9: the distance of each evaluation sample's P_B to the reference point, one bar
// per sample and method (clustered by sample), from the rows of Table 2 (internal::DistanceTable).
Plot DistancePlot(const evaluation::DatasetComparison& d, const std::string& stem) {
  const internal::DistanceTable t = internal::DistanceTableOf(d);
  std::ostringstream data;
  data << "# sample";
  std::vector<std::string> names;
  for (const evaluation::MethodRun* run : t.runs) {
    names.push_back(run->method);
    data << " " << run->method;
  }
  data << "\n";
  for (std::size_t i = 0; i < t.sample_ids.size(); ++i) {
    data << internal::Stem(t.sample_ids[i]);
    for (const std::optional<double>& v : t.distance_mm[i]) data << " " << OptCell(v);
    data << "\n";
  }
  const std::string ref = t.truth ? "true point" : "mean of the predictions";
  Plot p;
  p.name = stem + "-fig9";
  p.title = d.name + ": seed 000 Fig. 9, distance of P_B (point " + std::to_string(t.point_id) + ") to the " + ref +
            " per " + (t.truth ? "evaluation sample (" + d.test_source + ")" : "calibration sample") +
            " and method; the same rows as Table 2 (table2.csv)";
  std::ostringstream s;
  s << "names = '" << Words(names) << "'\n" << kCommon
    << "set key outside top center horizontal Left reverse noenhanced maxrows " << (names.size() > 6 ? 2 : 1) << "\n"
    << "set datafile missing '-'\nset style data histogram\nset style histogram cluster gap 1\n"
    << "set style fill solid 0.9 noborder\nset boxwidth 0.95\nset xtics rotate by -45 noenhanced\n"
    << "set ylabel 'distance of P_B to the " << ref << " [mm]'\nset yrange [0:*]\n"
    << "set xlabel '" << (t.truth ? "evaluation sample" : "calibration sample") << " (id)'\n"
    << "plot for [i=1:words(names)] 'd.dat' using (column(i+1)):xtic(1) title word(names, i)\n";
  p.script = s.str();
  p.data_files["d.dat"] = data.str();
  p.width_px = 1100;
  p.height_px = 460;
  return p;
}

Plot MonteCarloPlot(const evaluation::MonteCarloResult& mc, bool rotation) {
  Plot p;
  p.name = rotation ? "mc-rotation" : "mc-translation";
  const std::string unit = rotation ? "deg" : "mm";
  p.title = std::string("Monte Carlo (") + mc.options.scenario + ", " + std::to_string(mc.options.trials) +
            " trials per level): median " + (rotation ? "rotation" : "translation") +
            " error of the camera mount vs noise, 5th-95th percentile bars; black dashed: Cramer-Rao bound (RMS) of the fixed-point "
            "measurements (the target-pose methods also use the full-board PnP pose, so they can fall below it)";
  double lo = mc.levels.front().noise_level, hi = lo;
  for (const evaluation::MonteCarloLevel& l : mc.levels) {
    lo = std::min(lo, l.noise_level);
    hi = std::max(hi, l.noise_level);
  }
  std::string xtics;
  for (const evaluation::MonteCarloLevel& l : mc.levels) xtics += (xtics.empty() ? "" : ", ") + Num(l.noise_level, 6);
  std::ostringstream crb;
  for (const evaluation::MonteCarloLevel& l : mc.levels)
    crb << Num(l.noise_level, 6) << " " << Num(rotation ? l.crb_rotation_deg : l.crb_translation_mm, 8) << "\n";
  p.data_files["crb.dat"] = crb.str();
  std::vector<std::string> names;  // methods with at least one usable trial
  for (std::size_t m = 0; m < mc.methods.size(); ++m) {
    std::ostringstream data;
    bool any = false;
    for (const evaluation::MonteCarloCell& c : mc.cells) {
      if (c.method != mc.methods[m] || c.rotation_deg.count == 0) continue;
      const evaluation::ErrorStats& s = rotation ? c.rotation_deg : c.translation_mm;
      const std::vector<double>& v = rotation ? c.rotation_errors_deg : c.translation_errors_mm;
      std::vector<double> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      const double p05 = sorted[static_cast<std::size_t>(0.05 * static_cast<double>(sorted.size() - 1))];
      // Offset each method a little along x so that the bars do not overlap (log axis: a factor).
      const double x = c.noise_level * (1.0 + 0.015 * (static_cast<double>(m) - 0.5 * static_cast<double>(mc.methods.size())));
      data << Num(x, 6) << " " << Num(s.median, 8) << " " << Num(p05, 8) << " " << Num(s.p95, 8) << "\n";
      any = true;
    }
    if (!any) continue;
    names.push_back(mc.methods[m]);
    p.data_files["m" + std::to_string(names.size()) + ".dat"] = data.str();
  }
  std::ostringstream s;
  s << "names = '" << Words(names) << "'\n" << kCommon
    << "set logscale xy\nset xrange [" << Num(lo / 1.3, 6) << ":" << Num(hi * 1.3, 6) << "]\nset xtics (" << xtics << ")\nset xlabel 'noise level [x D405 noise: 2.5 mm depth at 0.5 m, 0.3 px]'\n"
    << "set ylabel '" << (rotation ? "rotation error [deg]" : "translation error [mm]") << " (log scale)'\n"
    << "plot for [i=1:words(names)] sprintf('m%d.dat', i) using 1:2:3:4 with yerrorlines pt 7 ps 0.6 title word(names, i), "
    << "'crb.dat' using 1:2 with lines lw 3 dt 2 lc rgb '#000000' title 'Cramer-Rao bound, fixed-point model'\n";
  p.script = s.str();
  p.width_px = 900;
  p.height_px = 460;
  (void)unit;
  return p;
}

Plot TouchPlot(const TouchPointErrors& t, std::size_t k) {
  std::ostringstream data;
  double max_mm = 0.0;
  for (double e : t.errors_m) {
    data << Num(1000.0 * e, 6) << "\n";
    max_mm = std::max(max_mm, 1000.0 * e);
  }
  const double w = std::max(max_mm / 30.0, 1e-3);
  std::set<int> runs(t.runs.begin(), t.runs.end());
  Plot p;
  p.name = "touch-" + std::to_string(k + 1);
  p.title = t.title + ": histogram of the errors at " + std::to_string(t.errors_m.size()) + " touched points" +
            (runs.empty() ? "" : " (" + std::to_string(runs.size()) + " calibrations)");
  p.script = std::string(kCommon) + "w = " + Num(w, 6) +
             "\nbin(x) = w * floor(x / w) + w / 2\nset boxwidth w\nset style fill solid 0.85 border -1\nunset key\n"
             "set xlabel 'error at the touched point [mm]'\nset ylabel 'touched points [count]'\nset yrange [0:*]\nset xrange [0:*]\n"
             "plot 'e.dat' using (bin($1)):(1.0) smooth frequency with boxes lc rgb '#aa3377'\n";
  p.data_files["e.dat"] = data.str();
  return p;
}

// Seed 002 Fig. 8 side by side: one box (quartiles, whiskers at 1.5 IQR, points beyond) of the
// touch-point errors per method and motion set.
Plot TouchBoxPlot(const std::vector<TouchPointErrors>& lists) {
  std::ostringstream data, xtics;
  std::size_t total = 0;
  int n = 0;
  for (const TouchPointErrors& t : lists) {
    if (t.errors_m.empty()) continue;
    if (n) data << "\n\n";
    for (double e : t.errors_m) data << Num(1000.0 * e, 6) << "\n";
    xtics << (n ? ", " : "") << "'" << GnuplotQuote(t.method) << "' " << n + 1;
    total += t.errors_m.size();
    ++n;
  }
  Plot p;
  p.name = "touch-box";
  p.title = "Seed 002 Fig. 8: distribution of the error at every touched point (" + std::to_string(total) +
            " touches), per method and motion set: box = quartiles, line = median, whiskers = 1.5 IQR, dots beyond";
  std::ostringstream s;
  s << kCommon << "unset key\nset style fill solid 0.35 border -1\nset style boxplot outliers pointtype 7\n"
    << "set style data boxplot\nset boxwidth 0.5\nset pointsize 0.25\nset xtics (" << xtics.str()
    << ") rotate by -25 noenhanced\nset xrange [0.3:" << n + 0.7 << "]\nset yrange [0:*]\n"
    << "set ylabel 'error at the touched point [mm]'\nset xlabel 'method (motion set)'\n"
    << "plot for [i=0:" << n - 1 << "] 'e.dat' index i using (i+1):1 lc (i+1)\n";
  p.script = s.str();
  p.data_files["e.dat"] = data.str();
  p.width_px = 900;
  p.height_px = 440;
  return p;
}

}  // namespace

std::vector<Plot> ReportPlots(const CompareReport& report) {
  std::vector<Plot> plots;
  const std::vector<std::string> stems = internal::DatasetStems(report);
  for (std::size_t k = 0; k < report.datasets.size(); ++k) {
    const evaluation::DatasetComparison& d = report.datasets[k];
    const std::string& stem = stems[k];
    bool any_usable = false, any_point = false, truth = false;
    for (const evaluation::MethodRun& run : d.runs) {
      any_usable = any_usable || (run.ran && run.result.usable());
      if (PointOf(run)) {
        any_point = true;
        truth = truth || (run.point_accuracy && !run.point_accuracy->samples.empty());
      }
    }
    const std::size_t first = plots.size();
    bool any_ran = false;
    for (const evaluation::MethodRun& run : d.runs) any_ran = any_ran || run.ran;
    if (any_usable) plots.push_back(OverviewPlot(d, stem));
    if (any_ran) plots.push_back(TimingPlot(d, stem));
    for (const evaluation::MethodRun& run : d.runs)
      if (run.ran && !run.result.fixed_point->screening.empty() &&
          !run.result.fixed_point->screening.front().samples.empty())
        plots.push_back(ScreeningPlot(d, run, stem));
    if (any_point) {
      plots.push_back(FluctuationPlot(d, stem, truth));
      plots.push_back(DistancePlot(d, stem));
    }
    for (std::size_t k = first; k < plots.size(); ++k) plots[k].section = stem;
  }
  if (report.monte_carlo && !report.monte_carlo->methods.empty()) {
    plots.push_back(MonteCarloPlot(*report.monte_carlo, true));
    plots.push_back(MonteCarloPlot(*report.monte_carlo, false));
    plots[plots.size() - 2].section = plots.back().section = "mc";
  }
  bool any_touch = false;
  for (const TouchPointErrors& t : report.touch_points) any_touch = any_touch || !t.errors_m.empty();
  if (any_touch) {
    plots.push_back(TouchBoxPlot(report.touch_points));
    plots.back().section = "touch";
  }
  for (std::size_t k = 0; k < report.touch_points.size(); ++k)
    if (!report.touch_points[k].errors_m.empty()) {
      plots.push_back(TouchPlot(report.touch_points[k], k));
      plots.back().section = "touch";
    }
  return plots;
}

}  // namespace handeye::report
