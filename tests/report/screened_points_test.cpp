// The observations closed-loop's point test left out, in every writer: result.json
// (`rejected_observations`, and per screening iteration its point threshold, the observations
// tested, removed and re-admitted), the summary table, methods.csv, rejected.csv, report.md and
// index.html, each equal to the result it was written from. One seeded scene of seed 000's set-up,
// every corner measured, two observations moved across their rays by 5 mm.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "handeye/report/compare_report.h"
#include "handeye/report/result_json.h"
#include "handeye/report/summary_table.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/test/csv.h"
#include "handeye/test/seed.h"

namespace handeye::report {
namespace {

using Observation = std::pair<std::string, int>;

struct Case {
  HandEyeResult result;
  std::set<Observation> bad;
};

const Case& TwoWrongObservations() {
  static const Case c = [] {
    std::mt19937_64 rng(test::TestSeed());
    sim::Yang2025Options o;
    o.test_samples = 0;
    o.outlier_count = 0;
    o.point_ids = sim::AllCornerIds(o.board);
    std::vector<FixedPointSample> samples = sim::SynthesizeYang2025(o, rng).train;
    Case out;
    for (const auto& [i, j] : {std::pair<int, int>{3, 17}, {14, 60}}) {
      PointObservation& p = samples[i].points[j];
      // About 25 sigma of the lateral noise (0.3 px at 650 px, 0.4 m: 0.2 mm).
      p.p_in_cam += 0.005 * p.p_in_cam.cross(Eigen::Vector3d::UnitX()).normalized();
      out.bad.insert({samples[i].id, p.point_id});
    }
    out.result = SolveClosedLoop(samples);
    return out;
  }();
  return c;
}

TEST(ScreenedPoints, ResultJsonRecordsEveryRemovedObservationAndEachIteration) {
  const Case& c = TwoWrongObservations();
  const HandEyeResult& r = c.result;
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_EQ(r.rejected_points.size(), 2u);
  const nlohmann::json j = ResultToJson(r, RunContext{});
  const nlohmann::json& obs = j.at("rejected_observations");
  ASSERT_EQ(obs.size(), 2u);
  std::set<Observation> written;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const ScreenedPoint& p = r.rejected_points[k];
    EXPECT_EQ(obs[k].at("sample").get<std::string>(), p.sample_id);
    EXPECT_EQ(obs[k].at("point_id").get<int>(), p.point_id);
    EXPECT_EQ(obs[k].at("statistic").get<double>(), p.statistic);
    EXPECT_EQ(obs[k].at("threshold").get<double>(), p.threshold);
    EXPECT_EQ(obs[k].at("robust_z").get<double>(), p.robust_z);
    EXPECT_EQ(obs[k].at("dof").get<int>(), 3);
    EXPECT_GT(p.statistic, p.threshold);
    EXPECT_EQ(obs[k].at("reason").get<std::string>(), p.reason);
    written.insert({p.sample_id, p.point_id});
  }
  EXPECT_EQ(written, c.bad);
  // The iterations: each holds the point threshold and count, and the removals over all of them
  // are the two observations.
  const nlohmann::json& screening = j.at("screening");
  ASSERT_EQ(screening.size(), r.fixed_point->screening.size());
  std::set<Observation> removed;
  for (std::size_t k = 0; k < screening.size(); ++k) {
    EXPECT_EQ(screening[k].at("points_tested").get<int>(), r.fixed_point->screening[k].points_tested);
    EXPECT_EQ(screening[k].at("point_threshold").get<double>(), r.fixed_point->screening[k].point_threshold);
    EXPECT_EQ(screening[k].at("readmitted_points").size(), r.fixed_point->screening[k].readmitted_points.size());
    for (const nlohmann::json& p : screening[k].at("removed_points"))
      removed.insert({p.at("sample").get<std::string>(), p.at("point_id").get<int>()});
  }
  EXPECT_EQ(screening[0].at("points_tested").get<int>(), 20 * 88);
  EXPECT_EQ(removed, c.bad);
}

TEST(ScreenedPoints, OnePointPerSampleWritesNoPointFields) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options o;
  o.test_samples = 0;
  const HandEyeResult r = SolveClosedLoop(sim::SynthesizeYang2025(o, rng).train);
  ASSERT_TRUE(r.usable()) << r.message;
  const nlohmann::json j = ResultToJson(r, RunContext{});
  EXPECT_FALSE(j.contains("rejected_observations"));
  for (const nlohmann::json& it : j.at("screening")) {
    EXPECT_FALSE(it.contains("points_tested"));
    EXPECT_FALSE(it.contains("removed_points"));
  }
  EXPECT_EQ(FormatSummaryTable({r}, std::nullopt).find("observations removed"), std::string::npos);
}

TEST(ScreenedPoints, SummaryTableListsTheObservationsBesideTheSamples) {
  const HandEyeResult& r = TwoWrongObservations().result;
  const std::string table = FormatSummaryTable({r}, std::nullopt);
  const std::size_t line = table.find("observations removed by closed-loop");
  ASSERT_NE(line, std::string::npos) << table;
  for (const ScreenedPoint& p : r.rejected_points) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), " %s/%d: %.1f > %.1f", p.sample_id.c_str(), p.point_id, p.statistic, p.threshold);
    EXPECT_NE(table.find(buf, line), std::string::npos) << buf << "\n" << table;
  }
}

CompareReport OneRunReport(const HandEyeResult& r) {
  evaluation::MethodRun run;
  run.method = "closed-loop";
  run.input = "fixed points";
  run.ran = true;
  run.result = r;
  run.wall_s = r.elapsed_s;
  evaluation::DatasetComparison d;
  d.name = "two-wrong-observations";
  d.dataset_dir = "simulated";
  d.samples = 20;
  d.runs.push_back(run);
  CompareReport report;
  report.tool_version = "test";
  report.command = "screened points test";
  report.datasets.push_back(d);
  return report;
}

TEST(ScreenedPoints, CompareTablesCarryTheSameObservations) {
  const HandEyeResult& r = TwoWrongObservations().result;
  const CompareReport report = OneRunReport(r);
  const std::string dir = ::testing::TempDir() + "/screened_points_tables";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return test::ReadCsvRows(dir + "/" + name);
  };
  const auto methods = write("methods.csv", MethodsCsv(report));
  ASSERT_EQ(methods.size(), 1u);
  EXPECT_EQ(methods[0].at("rejected_observations"), "2");
  EXPECT_EQ(methods[0].at("rejected"), "0");
  const auto rejected = write("rejected.csv", RejectedCsv(report));
  ASSERT_EQ(rejected.size(), 2u);
  for (std::size_t k = 0; k < rejected.size(); ++k) {
    const ScreenedPoint& p = r.rejected_points[k];
    EXPECT_EQ(rejected[k].at("stage"), "observation");
    EXPECT_EQ(rejected[k].at("sample"), p.sample_id);
    EXPECT_EQ(std::stoi(rejected[k].at("point_id")), p.point_id);
    EXPECT_NEAR(std::stod(rejected[k].at("statistic")), p.statistic, 5.1e-7);
    EXPECT_NEAR(std::stod(rejected[k].at("threshold")), p.threshold, 5.1e-7);
    // The reason is the last, quoted column (it holds commas): its start.
    EXPECT_EQ(rejected[k].at("reason").substr(1, 40), p.reason.substr(0, 40));
  }
  const std::string md = MarkdownReport(report, {});
  const std::size_t removed = md.find("Removed by closed-loop: observations (sample / point");
  ASSERT_NE(removed, std::string::npos) << md;
  const std::string html = HtmlReport(report, {}, {});
  for (const ScreenedPoint& p : r.rejected_points) {
    EXPECT_NE(md.find(p.sample_id + " / " + std::to_string(p.point_id), removed), std::string::npos);
    EXPECT_NE(html.find(p.sample_id + ", point " + std::to_string(p.point_id) +
                        "</td><td class=\"l\">observation</td>"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace handeye::report
