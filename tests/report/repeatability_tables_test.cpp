// Seed 002's Tables 1-2 and touch-point errors in the comparison report come from the
// repeatability runner's own rows and summaries, unchanged (one source of truth).
#include <gtest/gtest.h>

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
  const std::vector<TouchPointErrors> touch = TouchPointErrorsOf(r, "test");
  ASSERT_FALSE(touch.empty());
  for (const TouchPointErrors& e : touch) {
    EXPECT_LE(e.errors_m.size(), 4u);
    for (double v : e.errors_m) EXPECT_GT(v, 0.0);  // robot and camera errors: never exactly zero
  }
}

}  // namespace
}  // namespace handeye::report
