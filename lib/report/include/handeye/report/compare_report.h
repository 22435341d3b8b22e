// The comparison report of `handeye compare` (docs/REPORT.md): one model, several writers.
// Every number in index.html, report.md, summary.json and the CSV tables is read from the same
// structs that each method's result.json is written from (ResultToJson + RunExtrasToJson), so the
// files of one run cannot disagree.
//
// Folder layout written by WriteCompareReport(report, dir):
//   index.html            self-contained page (inline CSS, inline SVG plots), opens offline
//   report.md             the same tables in Markdown, plots linked from plots/
//   summary.json          every number of the report, machine-readable
//   methods.csv           one row per dataset and method
//   table2.csv            seed 000 Table 2: distance of each test sample's P_B per method
//   agreement.csv         pairwise differences between methods' camera mounts
//   point_uncertainty.csv 1-sigma of every fixed point P_B (fixed-point methods)
//   rejected.csv          every rejected sample with its stage and reason
//   montecarlo.csv        Monte Carlo statistics per method and noise level (when run)
//   repeatability.csv     repeatability tables (when given)
//   touch_points.csv      every touch-point error (when given): list, method, run, point, error
//   plots/<name>.svg      every plot
//   <dataset>/<method>/result.json   each method's record (same format as handeye calibrate)
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/monte_carlo.h"
#include "handeye/evaluation/repeatability.h"
#include "handeye/report/plots.h"

namespace handeye::report {

// A repeatability table as in seed 002 Tables 1-2: rows of values (e.g. one row per repeated
// calibration, then a "std" row) under named columns. Filled by whoever measures it (e.g. the
// space-grid repeatability runner); the report only lays it out.
struct RepeatabilityTable {
  std::string title;                 // e.g. "Table 1: repeatability of the rotation"
  std::string source;                // what produced it (the command)
  std::vector<std::string> columns;  // with units, e.g. "rx [deg]"
  struct Row {
    std::string label;               // e.g. "run 3" or "std"
    std::vector<double> values;      // one per column
  };
  std::vector<Row> rows;
};

// Errors at touched points (seed 002 Fig. 8): one distance per touched point, metres.
struct TouchPointErrors {
  std::string title;   // e.g. "Fig. 8: error at 50 touched points"
  std::string method;  // e.g. "opencv-park (plan)"
  std::string source;
  std::vector<double> errors_m;
  // Optional, parallel to errors_m: the repeated calibration (run) and the touched point (1-based)
  // each error belongs to. Empty when the errors are not from a repeatability run.
  std::vector<int> runs, points;
};

struct CompareReport {
  std::string title = "handeye comparison report";
  std::string tool_version;
  std::string command;  // the command line that made it
  std::vector<evaluation::DatasetComparison> datasets;
  std::optional<evaluation::MonteCarloResult> monte_carlo;
  std::vector<RepeatabilityTable> repeatability;
  std::vector<TouchPointErrors> touch_points;
};

// Seed 002's Tables 1-2 from a repeatability run: one table per method and motion set, the first
// `first_runs` runs, then the mean and std rows (x, y, z in mm; Rx, Ry, Rz in deg). `source` is
// the command that made it.
std::vector<RepeatabilityTable> RepeatabilityTables(const evaluation::RepeatabilityResult& result,
                                                    const std::string& source, int first_runs = 5);
// The touch-point errors of a repeatability run (seed 002 section 2.2 / Fig. 8): per method and
// motion set (and the true mount, the floor), the error at every touched point of every
// successful run, with its run and point number: RepeatabilityRow::touch_errors_mm, unchanged.
std::vector<TouchPointErrors> TouchPointErrorsOf(const evaluation::RepeatabilityResult& result,
                                                 const std::string& source);

// Throws PlotError when a table is malformed (row width differs from the columns).
void CheckExtras(const CompareReport& report);

// What a comparison adds to a method's result.json beyond ResultToJson: input, wall time, point
// spread, cross-validation, Table 2 accuracy, the reprojection options of a corner-pixel method;
// or, for a method that did not run, why.
nlohmann::json RunToJson(const evaluation::MethodRun& run, const evaluation::DatasetComparison& dataset,
                         const std::string& tool_version);
// With "reprojection_options" when a corner-pixel method ran.
nlohmann::json MonteCarloToJson(const evaluation::MonteCarloResult& mc);
nlohmann::json SummaryJson(const CompareReport& report);

// The plots of the report (not rendered): per dataset the method overview, timing, seed 000
// Fig. 6 (per screening method), Fig. 8 and Fig. 9; the Monte Carlo error-vs-noise curves with
// the bound; the touch-point errors (one box plot of every list, then one histogram per list).
std::vector<Plot> ReportPlots(const CompareReport& report);

// Writes the whole report folder into `dir` (which must exist and should be empty: the CLI passes
// a staged folder). Throws PlotError when gnuplot is missing or fails, io::IoError when a file
// cannot be written.
void WriteCompareReport(const CompareReport& report, const std::string& dir);

// Individual writers, exposed for tests. `svgs` are RenderSvg outputs in ReportPlots order.
std::string MethodsCsv(const CompareReport& report);
std::string Table2Csv(const CompareReport& report);
std::string AgreementCsv(const CompareReport& report);
// Every fixed point's 1-sigma (fixed-point methods that computed one): dataset, method, point id,
// P_B and its sqrt(trace) and per-axis sigmas, millimetres.
std::string PointUncertaintyCsv(const CompareReport& report);
std::string RejectedCsv(const CompareReport& report);
std::string MonteCarloCsv(const evaluation::MonteCarloResult& mc);
std::string RepeatabilityCsv(const CompareReport& report);
std::string TouchPointsCsv(const CompareReport& report);
std::string MarkdownReport(const CompareReport& report, const std::vector<Plot>& plots);
std::string HtmlReport(const CompareReport& report, const std::vector<Plot>& plots,
                       const std::vector<std::string>& svgs);

}  // namespace handeye::report
