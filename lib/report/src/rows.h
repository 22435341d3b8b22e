// Internal: the rows every writer of the comparison report prints, computed once from the model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handeye/report/compare_report.h"

namespace handeye::report::internal {

struct MethodRow {
  std::string dataset, method, input, status, message;
  bool ran = false, usable = false;
  double t_mm[3] = {0, 0, 0};
  double rotvec_deg[3] = {0, 0, 0};
  std::optional<double> target_spread_mm;    // mean, from the common residuals
  std::optional<double> point_spread_mm;     // mean distance of the fixed points to their mean
  std::optional<double> crossval_mm;         // k-fold mean prediction error
  std::string crossval_note;                 // why there is no crossval_mm
  std::optional<double> truth_rotation_deg, truth_translation_mm;
  std::optional<double> table2_mean_mm, table2_variance_mm2;
  // 1-sigma of the camera mount (MountUncertainty: sqrt(trace) of the rotation block, degrees, and
  // of the translation block, millimetres) when the method computed one; else `uncertainty_note`
  // says why ("n/a: ..."), never a blank or a 0.
  std::optional<double> sigma_rotation_deg, sigma_translation_mm;
  std::string uncertainty_note;
  bool fixed_points = false;                 // input "fixed points": P_B has a 1-sigma (or says why not)
  int rejected = 0;                          // input + solver
  int rejected_observations = 0;             // single observations of samples kept (closed-loop)
  int screening_iterations = 0;
  double solver_ms = 0.0, wall_ms = 0.0;
  std::vector<std::string> warnings;
};

std::vector<MethodRow> MethodRows(const evaluation::DatasetComparison& d);

// "n/a: <why>" for a result without a usable covariance (its MountUncertainty::message).
std::string NoUncertaintyNote(const HandEyeResult& result);

// The P_B statistics a run carries: point_accuracy (against the true point) when there is one,
// else point_fluctuation (against the mean of the predictions); nullptr when neither has samples.
const evaluation::PointAccuracy* PointOf(const evaluation::MethodRun& run);

// Seed 000 Table 2 and Fig. 9 from the same rows: the distance of each evaluation sample's P_B to
// the reference point, per sample (row) and method (column), then the average and variance per
// method. Every writer (HTML, Markdown, table2.csv, the Fig. 9 data) prints this struct.
struct DistanceTable {
  bool truth = false;                        // distances to the true point (else to the mean)
  int point_id = 0;
  std::vector<const evaluation::MethodRun*> runs;  // methods with P_B statistics, registry order
  std::vector<std::string> sample_ids;       // every evaluation sample, first-seen order
  // distance_mm[i][m]: sample i, method m; empty when method m has no prediction for sample i.
  std::vector<std::vector<std::optional<double>>> distance_mm;
  std::vector<double> average_mm, variance_mm2;  // per method: PointAccuracy's own statistics
  bool empty() const { return runs.empty(); }
};
// Methods with point_accuracy when any has one (truth), else those with point_fluctuation.
DistanceTable DistanceTableOf(const evaluation::DatasetComparison& d);

// Count, mean, median, p95 and max of one touch-point list, in millimetres (every writer's numbers).
evaluation::ErrorStats TouchStatsMm(const TouchPointErrors& t);
// "%.*f" of a value, or "-" when absent.
std::string Num(double v, int digits);
std::string Opt(const std::optional<double>& v, int digits);
// A file-name and id safe stem of a dataset name.
std::string Stem(const std::string& name);
// One unique stem per dataset of the report, in order: Stem(name), with "-2", "-3" for repeats,
// and never "mc" or "touch" (the prefixes of the Monte Carlo and touch-point plots).
std::vector<std::string> DatasetStems(const CompareReport& report);
const char* WorldFrame(Setup setup);  // "base" | "flange"
const char* MountName(Setup setup);   // "flange_from_cam" | "base_from_cam"

}  // namespace handeye::report::internal
