// Repeatability and absolute accuracy of seed 002 (Jia et al. Tables 1-2, section 2.2) on the
// jia2024 scenario (lib/sim/jia2024.h): N independent calibrations, each with its own start pose,
// robot error field and noise draws; per run and method the estimate as x, y, z (mm) and
// Rx, Ry, Rz (deg, R = Rz Ry Rx, "zyx" of geometry/euler.h), its error against the truth, and the
// touch-point errors. Plain structs plus CSV / Markdown text, so reports can reuse them
// (docs/METHOD_JIA2024.md). The library never prints.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handeye/sim/jia2024.h"

namespace handeye::evaluation {

struct RepeatabilityOptions {
  int runs = 200;
  std::uint64_t seed = 1;  // run k uses std::mt19937_64(seed + k)
  // Registry names; the AX = XB methods run on the grid plan's samples ("plan") and on the
  // scenario's random spread session ("spread"); the grid methods on the plan only. "truth" is
  // always added: the touch error of the true mount (the floor set by the robot and the camera).
  std::vector<std::string> methods = {"grid", "opencv-tsai", "opencv-park"};
  sim::Jia2024Options scenario;
  bool IsValid(std::string* why) const;
};

struct RepeatabilityRow {
  int run = 0;
  std::string method;
  std::string motions;  // "plan" | "spread" | "-" (truth)
  bool ok = false;
  std::string message;  // the solver's message when not ok
  double x_mm = 0, y_mm = 0, z_mm = 0, rx_deg = 0, ry_deg = 0, rz_deg = 0;
  double rotation_error_deg = 0, translation_error_mm = 0;  // against the truth
  double touch_mean_mm = 0, touch_max_mm = 0, touch_min_mm = 0;
  // The error at every touched point of this run (scenario.touch order; seed 002 Fig. 8): the
  // distance between where the robot arrives when sent to the predicted point and the true point.
  // touch_mean/max/min_mm are their mean, max and min. Empty when !ok.
  std::vector<double> touch_errors_mm;
  int samples = 0;
};

struct RepeatabilitySummary {
  std::string method, motions;
  int runs_ok = 0, runs_failed = 0;
  double mean[6] = {0, 0, 0, 0, 0, 0};  // x, y, z (mm), Rx, Ry, Rz (deg)
  double std[6] = {0, 0, 0, 0, 0, 0};   // sample standard deviation over the runs (Tables 1-2)
  double rotation_error_mean_deg = 0, rotation_error_p95_deg = 0;
  double translation_error_mean_mm = 0, translation_error_p95_mm = 0;
  double touch_mean_mm = 0;  // mean over runs of the per-run mean touch error
  double touch_max_mm = 0;   // largest over runs
  double touch_min_mm = 0;   // smallest over runs
  // Compensated variants (name ending in -sphere / -linear): runs where the compensated
  // translation error is below that of "grid" in the same run; -1 when not applicable.
  double compensation_improved_fraction = -1;
};

struct RepeatabilityResult {
  RepeatabilityOptions options;
  std::vector<RepeatabilityRow> rows;  // run-major, methods in option order
  std::vector<RepeatabilitySummary> summary;
};

// Throws std::runtime_error for invalid options or an unknown method name.
RepeatabilityResult RunRepeatability(const RepeatabilityOptions& options);

std::string RepeatabilityRowsCsv(const RepeatabilityResult& result);
// One line per touched point of every successful run: run, method, motions, point, error_mm.
std::string RepeatabilityTouchCsv(const RepeatabilityResult& result);
std::string RepeatabilitySummaryCsv(const RepeatabilityResult& result);
// Tables 1-2 layout: one table per (method, motions) with the first `first_runs` runs and the
// std row, then one comparison table of every summary.
std::string RepeatabilityMarkdown(const RepeatabilityResult& result, int first_runs = 5);

}  // namespace handeye::evaluation
