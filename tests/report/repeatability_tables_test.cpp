// Seed 002's Tables 1-2 and touch-point errors in the comparison report come from the
// repeatability runner's own rows and summaries, unchanged (one source of truth).
#include <gtest/gtest.h>

#include <algorithm>

#include "handeye/report/compare_report.h"

namespace handeye::report {
namespace {

TEST(RepeatabilityTables, RowsAndStdAreTheRunnersOwn) {
  evaluation::RepeatabilityOptions o;
  o.runs = 4;
  o.seed = 7;
  const evaluation::RepeatabilityResult r = evaluation::RunRepeatability(o);
  const std::vector<RepeatabilityTable> tables = RepeatabilityTables(r, "test", 2);
  std::size_t calibrated = 0;
  for (const evaluation::RepeatabilitySummary& s : r.summary) calibrated += s.motions != "-";
  ASSERT_EQ(tables.size(), calibrated);  // every method and motion set, not the true mount
  std::size_t k = 0;
  for (const evaluation::RepeatabilitySummary& s : r.summary) {
    if (s.motions == "-") continue;
    const RepeatabilityTable& t = tables[k++];
    SCOPED_TRACE(t.title);
    EXPECT_NE(t.title.find(s.method), std::string::npos);
    ASSERT_EQ(t.columns.size(), 6u);
    ASSERT_EQ(t.rows.size(), 4u);  // 2 runs, mean, std
    EXPECT_EQ(t.rows[2].label, "mean");
    EXPECT_EQ(t.rows[3].label, "std");
    for (int c = 0; c < 6; ++c) {
      EXPECT_EQ(t.rows[2].values[c], s.mean[c]);
      EXPECT_EQ(t.rows[3].values[c], s.std[c]);
    }
    // The first run row is the runner's first successful row of this method and motion set.
    for (const evaluation::RepeatabilityRow& row : r.rows) {
      if (row.method != s.method || row.motions != s.motions || !row.ok) continue;
      EXPECT_EQ(t.rows[0].label, "run " + std::to_string(row.run));
      EXPECT_EQ(t.rows[0].values[0], row.x_mm);
      EXPECT_EQ(t.rows[0].values[5], row.rz_deg);
      break;
    }
  }
  // Seed 002 Fig. 8: every touched point of every successful run, not per-run means.
  const std::vector<TouchPointErrors> touch = TouchPointErrorsOf(r, "test");
  ASSERT_EQ(touch.size(), r.summary.size());  // every method and motion set, and the true mount
  const std::size_t points = static_cast<std::size_t>(o.scenario.touch_points);
  for (std::size_t k = 0; k < touch.size(); ++k) {
    const TouchPointErrors& e = touch[k];
    const evaluation::RepeatabilitySummary& s = r.summary[k];
    SCOPED_TRACE(e.method);
    ASSERT_EQ(e.errors_m.size(), static_cast<std::size_t>(s.runs_ok) * points);
    ASSERT_EQ(e.runs.size(), e.errors_m.size());
    ASSERT_EQ(e.points.size(), e.errors_m.size());
    for (double v : e.errors_m) EXPECT_GT(v, 0.0);  // robot and camera errors: never exactly zero
    // Each run's errors are that row's own: their mean, max and min are the row's statistics
    // (summed in the same order: equal to rounding).
    for (const evaluation::RepeatabilityRow& row : r.rows) {
      if (row.method != s.method || row.motions != s.motions || !row.ok) continue;
      double sum = 0, mx = 0;
      std::size_t n = 0;
      for (std::size_t i = 0; i < e.errors_m.size(); ++i)
        if (e.runs[i] == row.run) {
          sum += 1000.0 * e.errors_m[i];
          mx = std::max(mx, 1000.0 * e.errors_m[i]);
          EXPECT_EQ(e.points[i], static_cast<int>(n) + 1);
          ++n;
        }
      ASSERT_EQ(n, points);
      EXPECT_NEAR(sum / static_cast<double>(n), row.touch_mean_mm, 1e-12);
      EXPECT_NEAR(mx, row.touch_max_mm, 1e-12);
    }
  }
  // The touch points differ from each other: a distribution, not one value repeated.
  const auto [lo, hi] = std::minmax_element(touch[0].errors_m.begin(), touch[0].errors_m.begin() + points);
  EXPECT_GT(*hi - *lo, 1e-5);
  const std::string csv = evaluation::RepeatabilityTouchCsv(r);
  const auto ok = std::count_if(r.rows.begin(), r.rows.end(), [](const evaluation::RepeatabilityRow& row) { return row.ok; });
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 1 + static_cast<std::size_t>(ok) * points);
}

}  // namespace
}  // namespace handeye::report
