// The comparison report's writers (compare_report.h, plots.h): every file, one source of truth
// (each number in the tables equals the result.json of the same run), self-contained HTML, the
// repeatability and touch-point sections, and gnuplot errors.
#include "handeye/report/compare_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "handeye/test/csv.h"
#include "handeye/test/datasets.h"
#include "report_fixture.h"

namespace handeye::report {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& p) { return test::ReadCsvRows(p.string()); }

std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t pos = 0; (pos = text.find(needle, pos)) != std::string::npos; pos += needle.size()) ++n;
  return n;
}

void WritesEveryFileAndEveryPlot(const std::string* dir_) {
  for (const char* f : {"index.html", "report.md", "summary.json", "methods.csv", "table2.csv", "agreement.csv", "point_uncertainty.csv",
                        "rejected.csv", "montecarlo.csv", "repeatability.csv"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(*dir_) / f)) << f;
  const std::vector<Plot> plots = ReportPlots(test::SmallReport());
  // overview, timing, Fig. 6 (yang2025), Fig. 8, Fig. 9, two Monte Carlo curves, the touch-point
  // box plot and one touch histogram.
  ASSERT_EQ(plots.size(), 9u);
  for (const Plot& p : plots) {
    const std::string svg = Read(fs::path(*dir_) / "plots" / (p.name + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << p.name;
    EXPECT_NE(svg.find("<path"), std::string::npos) << p.name;
  }
  EXPECT_TRUE(fs::is_regular_file(fs::path(*dir_) / "plots" / "sim-eye-in-hand-fig6-yang2025.svg"));
}

void EveryTableNumberIsTheResultJsonNumber(const std::string* dir_) {
  const nlohmann::json summary = nlohmann::json::parse(Read(fs::path(*dir_) / "summary.json"));
  const auto csv = ReadCsv(fs::path(*dir_) / "methods.csv");
  const std::string html = Read(fs::path(*dir_) / "index.html");
  const auto& methods = summary.at("datasets").at(0).at("methods");
  ASSERT_EQ(methods.size(), 4u);
  ASSERT_EQ(csv.size(), 4u);
  int usable = 0;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const std::string m = methods[k].at("method");
    SCOPED_TRACE("method=" + m);
    const nlohmann::json result = nlohmann::json::parse(Read(fs::path(*dir_) / "sim-eye-in-hand" / m / "result.json"));
    EXPECT_EQ(result, methods[k]);  // summary.json holds the very same record
    ASSERT_EQ(csv[k].at("method"), m);
    EXPECT_EQ(csv[k].at("status"), result.at("status").get<std::string>());
    if (!result.at("usable").get<bool>()) continue;
    ++usable;
    // methods.csv prints millimetres with 6 decimals: equal to 5e-7 mm after rounding.
    auto near = [&](const std::string& col, double mm) {
      EXPECT_NEAR(std::stod(csv[k].at(col)), mm, 5.1e-7) << col;
    };
    const auto& t = result.at("flange_from_cam").at("translation_m");
    near("t_x_mm", 1000.0 * t[0].get<double>());
    near("t_z_mm", 1000.0 * t[2].get<double>());
    near("truth_translation_mm", 1000.0 * result.at("error_vs_truth").at("translation_m").get<double>());
    near("target_spread_mm", 1000.0 * result.at("target_spread").at("mean_translation_m").get<double>());
    near("point_spread_mm", 1000.0 * result.at("point_spread").at("mean_distance_m").get<double>());
    near("crossval_mm", 1000.0 * result.at("cross_validation").at("mean_m").get<double>());
    near("table2_mean_mm", 1000.0 * result.at("point_accuracy").at("mean_distance_m").get<double>());
    EXPECT_NEAR(std::stod(csv[k].at("wall_ms")), 1000.0 * result.at("wall_s").get<double>(), 5.1e-4);
    // The HTML table shows the truth error with 3 decimals: the same number.
    char buf[32];
    std::snprintf(buf, sizeof(buf), ">%.3f<", 1000.0 * result.at("error_vs_truth").at("translation_m").get<double>());
    EXPECT_NE(html.find(buf), std::string::npos) << buf;
  }
  EXPECT_EQ(usable, 3);
}

void Table2CsvHasEveryTestSampleOfEveryMethod(const std::string* dir_) {
  const auto rows = ReadCsv(fs::path(*dir_) / "table2.csv");
  ASSERT_EQ(rows.size(), 3u * 20u);  // three usable methods x 20 samples
  const nlohmann::json park = nlohmann::json::parse(Read(fs::path(*dir_) / "sim-eye-in-hand/opencv-park/result.json"));
  const auto& samples = park.at("point_accuracy").at("samples");
  ASSERT_EQ(rows[0].at("method"), "opencv-park");
  EXPECT_EQ(rows[0].at("sample"), samples[0].at("id").get<std::string>());
  EXPECT_NEAR(std::stod(rows[0].at("distance_mm")), 1000.0 * samples[0].at("distance_m").get<double>(), 5.1e-7);
}

// The cells of the HTML table with id `id`: one vector of cell texts per <tr>, header rows too.
std::vector<std::vector<std::string>> HtmlTable(const std::string& html, const std::string& id) {
  std::vector<std::vector<std::string>> rows;
  const std::size_t start = html.find("id=\"" + id + "\"");
  if (start == std::string::npos) return rows;
  const std::size_t end = html.find("</table>", start);
  for (std::size_t tr = html.find("<tr>", start); tr < end; tr = html.find("<tr>", tr + 1)) {
    std::vector<std::string> cells;
    const std::size_t tr_end = html.find("</tr>", tr);
    for (std::size_t c = html.find("<t", tr + 4); c < tr_end; c = html.find("<t", c + 1)) {
      const std::size_t open = html.find('>', c) + 1;
      cells.push_back(html.substr(open, html.find("</t", open) - open));
    }
    rows.push_back(cells);
  }
  return rows;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// The 1-sigma of the camera mount of every method next to its result (HTML columns,
// methods.csv, report.md) and the 1-sigma of every P_B of the fixed-point methods (HTML table,
// point_uncertainty.csv, report.md) are the numbers of its result.json; a method without one
// says "n/a: <why>" (its result.json message), never a blank or a 0. The fixture has one of each:
// yang2025 (a covariance and P_B sigmas), opencv-park (closed form: none), method-a (a fixed-point
// method without one), and a method that did not run.
void UncertaintyIsInTheReportAsInResultJson(const std::string* dir_) {
  const std::string html = Read(fs::path(*dir_) / "index.html");
  const std::string md = Read(fs::path(*dir_) / "report.md");
  const auto csv = ReadCsv(fs::path(*dir_) / "methods.csv");
  const auto table = HtmlTable(html, "methods-sim-eye-in-hand");
  // Header + the usable methods' rows (HtmlTable reads plain <tr> rows: the not-run row has a class).
  ASSERT_EQ(table.size(), 1u + 3u);
  std::map<std::string, std::vector<std::string>> by_method;
  for (std::size_t k = 1; k < table.size(); ++k) by_method[table[k].at(0)] = table[k];
  const std::vector<std::string>& head = table[0];
  const std::size_t col_rot = static_cast<std::size_t>(std::find(head.begin(), head.end(), "1-sigma rotation [deg]") - head.begin());
  ASSERT_LT(col_rot + 1, head.size());
  EXPECT_EQ(head[col_rot + 1], "1-sigma t [mm]");
  int with = 0, without = 0;
  for (std::size_t k = 0; k < csv.size(); ++k) {
    const std::string m = csv[k].at("method");
    SCOPED_TRACE("method=" + m);
    const nlohmann::json result = nlohmann::json::parse(Read(fs::path(*dir_) / "sim-eye-in-hand" / m / "result.json"));
    if (!result.at("usable").get<bool>()) {
      EXPECT_EQ(csv[k].at("uncertainty"), "");  // no mount, no uncertainty column: the message says why
      EXPECT_EQ(by_method.count(m), 0u);
      continue;
    }
    ASSERT_EQ(by_method.count(m), 1u);
    const std::vector<std::string>& row = by_method.at(m);
    const nlohmann::json& u = result.at("uncertainty");
    if (u.at("available").get<bool>()) {
      ++with;
      const double rot = u.at("rotation_sigma_deg").get<double>(), t = u.at("translation_sigma_mm").get<double>();
      ASSERT_GT(rot, 0.0);
      ASSERT_GT(t, 0.0);
      EXPECT_NEAR(std::stod(csv[k].at("sigma_rotation_deg")), rot, 5.1e-7);  // 6 decimals
      EXPECT_NEAR(std::stod(csv[k].at("sigma_translation_mm")), t, 5.1e-7);
      EXPECT_EQ(csv[k].at("uncertainty"), "computed");
      EXPECT_EQ(row[col_rot], Fixed(rot, 4));  // the HTML columns: 4 and 3 decimals
      EXPECT_EQ(row[col_rot + 1], Fixed(t, 3));
      EXPECT_NE(md.find("| " + Fixed(rot, 4) + ", " + Fixed(t, 3) + " |"), std::string::npos);
    } else {
      ++without;
      const std::string note = "n/a: " + u.at("message").get<std::string>();
      EXPECT_EQ(csv[k].at("sigma_rotation_deg"), "");
      EXPECT_EQ(csv[k].at("uncertainty"), note);
      EXPECT_EQ(row[col_rot], note);           // one cell over both columns
      EXPECT_EQ(row[col_rot + 1], Fixed(1000.0 * result.at("target_spread").at("mean_translation_m").get<double>(), 3));
      EXPECT_NE(md.find("| " + note + " |"), std::string::npos);
    }
  }
  EXPECT_EQ(with, 1);     // yang2025
  EXPECT_EQ(without, 2);  // opencv-park, method-a

  // P_B of the fixed-point methods.
  const nlohmann::json yang = nlohmann::json::parse(Read(fs::path(*dir_) / "sim-eye-in-hand/yang2025/result.json"));
  const auto& points = yang.at("point_uncertainty");
  ASSERT_GE(points.size(), 1u);
  const auto pt = HtmlTable(html, "pointsigma-sim-eye-in-hand-yang2025");
  ASSERT_EQ(pt.size(), 1u + points.size());
  const auto pcsv = ReadCsv(fs::path(*dir_) / "point_uncertainty.csv");
  ASSERT_EQ(pcsv.size(), points.size());  // only yang2025 computes them in the fixture
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const double sigma = p.at("sigma_mm").get<double>();
    ASSERT_GT(sigma, 0.0);
    EXPECT_EQ(pt[i + 1][0], std::to_string(p.at("point_id").get<int>()));
    EXPECT_EQ(pt[i + 1][1], Fixed(1000.0 * p.at("p_in_world_m")[0].get<double>(), 3));
    EXPECT_EQ(pt[i + 1][4], Fixed(sigma, 4));
    for (int a = 0; a < 3; ++a) EXPECT_EQ(pt[i + 1][5 + a], Fixed(p.at("axis_sigma_mm")[a].get<double>(), 4));
    EXPECT_EQ(pcsv[i].at("method"), "yang2025");
    EXPECT_EQ(pcsv[i].at("point_id"), std::to_string(p.at("point_id").get<int>()));
    EXPECT_NEAR(std::stod(pcsv[i].at("sigma_mm")), sigma, 5.1e-7);
    EXPECT_NEAR(std::stod(pcsv[i].at("sigma_z_mm")), p.at("axis_sigma_mm")[2].get<double>(), 5.1e-7);
    EXPECT_NEAR(std::stod(pcsv[i].at("z_mm")), 1000.0 * p.at("p_in_world_m")[2].get<double>(), 5.1e-7);
  }
  EXPECT_NE(md.find("1-sigma of P_B (yang2025) [mm]: point " + std::to_string(points[0].at("point_id").get<int>()) + ": " +
                    Fixed(points[0].at("sigma_mm").get<double>(), 4)),
            std::string::npos);
  // method-a is a fixed-point method without a covariance: it says so for P_B too.
  const nlohmann::json a = nlohmann::json::parse(Read(fs::path(*dir_) / "sim-eye-in-hand/method-a/result.json"));
  EXPECT_FALSE(a.contains("point_uncertainty"));
  const std::string a_note = "n/a: " + a.at("uncertainty").at("message").get<std::string>();
  EXPECT_NE(html.find("P_B 1-sigma (method-a): " + a_note), std::string::npos);
  EXPECT_NE(md.find("1-sigma of P_B (method-a) [mm]: " + a_note), std::string::npos);
  // A closed-form method is no fixed-point method: no P_B line for it.
  EXPECT_EQ(html.find("P_B 1-sigma (opencv-park)"), std::string::npos);
}

// Seed 000 Table 2 (HTML, table2.csv) and Fig. 9 (the plot's data) are the same rows: each test
// sample's distance of P_B to the true point in each method's result.json.
void Table2AndFig9AreTheSameRowsAsResultJson(const std::string* dir_) {
  const std::vector<Plot> plots = ReportPlots(test::SmallReport());
  const auto fig9 = std::find_if(plots.begin(), plots.end(), [](const Plot& p) { return p.name == "sim-eye-in-hand-fig9"; });
  ASSERT_NE(fig9, plots.end());
  std::istringstream data(fig9->data_files.at("d.dat"));
  std::string line;
  std::getline(data, line);
  std::istringstream head(line);
  std::vector<std::string> methods;
  std::string word;
  head >> word;  // "#"
  head >> word;  // "sample"
  while (head >> word) methods.push_back(word);
  ASSERT_EQ(methods, (std::vector<std::string>{"opencv-park", "yang2025", "method-a"}));  // not the not-run one
  std::vector<std::vector<std::string>> bars;  // id, then one value per method
  while (std::getline(data, line)) {
    std::istringstream ls(line);
    std::vector<std::string> row;
    while (ls >> word) row.push_back(word);
    bars.push_back(row);
  }
  const auto table = HtmlTable(Read(fs::path(*dir_) / "index.html"), "table2-sim-eye-in-hand");
  ASSERT_EQ(bars.size(), 20u);       // the 20 test images
  ASSERT_EQ(table.size(), 1u + 20u + 2u);  // header, samples, average, variance
  for (std::size_t m = 0; m < methods.size(); ++m) {
    SCOPED_TRACE(methods[m]);
    EXPECT_EQ(table[0][m + 1], methods[m]);
    const nlohmann::json pa = nlohmann::json::parse(Read(fs::path(*dir_) / "sim-eye-in-hand" / methods[m] / "result.json"))
                                  .at("point_accuracy");
    const auto& samples = pa.at("samples");
    ASSERT_EQ(samples.size(), 20u);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double mm = 1000.0 * samples[i].at("distance_m").get<double>();
      ASSERT_EQ(bars[i].size(), methods.size() + 1);
      EXPECT_EQ(bars[i][0], samples[i].at("id").get<std::string>());
      EXPECT_NEAR(std::stod(bars[i][m + 1]), mm, 5.1e-7);   // the plot data: 6 decimals
      EXPECT_EQ(table[i + 1][0], samples[i].at("id").get<std::string>());
      EXPECT_NEAR(std::stod(table[i + 1][m + 1]), mm, 5.1e-4);  // the HTML table: 3 decimals
    }
    EXPECT_NEAR(std::stod(table[21][m + 1]), 1000.0 * pa.at("mean_distance_m").get<double>(), 5.1e-4);
    EXPECT_NEAR(std::stod(table[22][m + 1]), 1e6 * pa.at("variance_m2").get<double>(), 5.1e-5);
  }
  // The rendered figure carries every method's name (legend) and the last test image's tick.
  const std::string svg = Read(fs::path(*dir_) / "plots" / "sim-eye-in-hand-fig9.svg");
  for (const std::string& m : methods) EXPECT_NE(svg.find(">" + m + "<"), std::string::npos) << m;
  EXPECT_NE(svg.find("evaluation sample (id)"), std::string::npos);
  EXPECT_NE(svg.find("[mm]"), std::string::npos);  // the axis has its unit
}

// Seed 002 Fig. 8: the touch-point section's statistics, touch_points.csv and summary.json are the
// errors of the report model, point by point.
void TouchPointErrorsAreEveryPointInEveryFormat(const std::string* dir_) {
  const TouchPointErrors& t = test::SmallReport().touch_points.at(0);
  const auto rows = ReadCsv(fs::path(*dir_) / "touch_points.csv");
  ASSERT_EQ(rows.size(), t.errors_m.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].at("point"), std::to_string(i + 1));
    EXPECT_NEAR(std::stod(rows[i].at("error_mm")), 1000.0 * t.errors_m[i], 5.1e-7);
  }
  const nlohmann::json j = nlohmann::json::parse(Read(fs::path(*dir_) / "summary.json")).at("touch_points").at(0);
  // Fixture: 0.4 mm + 0.02 mm k, k = 0..49: mean 0.89 mm, max 1.38 mm, median 0.89 mm.
  EXPECT_NEAR(j.at("stats_mm").at("mean").get<double>(), 0.89, 1e-9);
  EXPECT_NEAR(j.at("stats_mm").at("max").get<double>(), 1.38, 1e-9);
  EXPECT_NEAR(j.at("stats_mm").at("median").get<double>(), 0.89, 1e-9);
  const std::string html = Read(fs::path(*dir_) / "index.html");
  EXPECT_NE(html.find("<td>50</td><td>0.890</td><td>0.890</td>"), std::string::npos);
  EXPECT_NE(html.find("fig-touch-box"), std::string::npos);
}

void AMethodThatCannotRunSaysWhyInEveryFormat(const std::string* dir_) {
  const nlohmann::json r = nlohmann::json::parse(Read(fs::path(*dir_) / "sim-eye-in-hand/opencv-tsai/result.json"));
  EXPECT_EQ(r.at("status"), "not-run");
  EXPECT_FALSE(r.at("usable").get<bool>());
  const std::string why = "needs target poses (cam_from_target): the dataset has none";
  EXPECT_EQ(r.at("message"), "not run: " + why);
  EXPECT_NE(Read(fs::path(*dir_) / "index.html").find(why), std::string::npos);
  EXPECT_NE(Read(fs::path(*dir_) / "report.md").find(why), std::string::npos);
  EXPECT_NE(Read(fs::path(*dir_) / "methods.csv").find(why), std::string::npos);
}

void HtmlIsSelfContained(const std::string* dir_) {
  const std::string html = Read(fs::path(*dir_) / "index.html");
  const std::size_t plots = ReportPlots(test::SmallReport()).size();
  EXPECT_EQ(Count(html, "<figure class=\"plot\""), plots);
  EXPECT_EQ(Count(html, "<svg"), plots);
  EXPECT_EQ(Count(html, "<style>"), 1u);
  // Nothing is fetched: no external stylesheet, script, image or font. The only URLs are the
  // SVG and XLink namespace names, which a browser never loads.
  for (const char* bad : {"<link", "src=", "url(http", "@import", "<img"}) EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  std::string rest = html;
  for (const char* ns : {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xlink"}) {
    for (std::size_t pos; (pos = rest.find(ns)) != std::string::npos;) rest.erase(pos, std::string(ns).size());
  }
  EXPECT_EQ(rest.find("http"), std::string::npos);
  // Plot ids are prefixed per plot, so the inline SVGs do not clash.
  EXPECT_EQ(Count(html, "id='gpPt0'"), 0u);
  EXPECT_EQ(Count(html, "id='sim-eye-in-hand-overview_gpPt0'"), 1u);
}

void RepeatabilityAndTouchPointSectionsComeFromThePlainStructs(const std::string* dir_) {
  const std::string html = Read(fs::path(*dir_) / "index.html");
  const std::string md = Read(fs::path(*dir_) / "report.md");
  for (const std::string* text : {&html, &md}) {
    EXPECT_NE(text->find("Table 1: repeatability of the rotation"), std::string::npos);
    EXPECT_NE(text->find("0.0354"), std::string::npos);
  }
  EXPECT_NE(html.find("fig-touch-1"), std::string::npos);
  const std::string csv = Read(fs::path(*dir_) / "repeatability.csv");
  EXPECT_NE(csv.find("Table 1: repeatability of the rotation,std,rz [deg],0.035400"), std::string::npos) << csv;
  const nlohmann::json summary = nlohmann::json::parse(Read(fs::path(*dir_) / "summary.json"));
  EXPECT_EQ(summary.at("touch_points").at(0).at("errors_m").size(), 50u);

  CompareReport bad = test::SmallReport();
  bad.repeatability[0].rows[0].values.pop_back();
  EXPECT_THROW(CheckExtras(bad), PlotError);
}

void MonteCarloCsvHasOneRowPerMethodAndLevelWithTheBound(const std::string* dir_) {
  const auto rows = ReadCsv(fs::path(*dir_) / "montecarlo.csv");
  const evaluation::MonteCarloResult& mc = *test::SmallReport().monte_carlo;
  ASSERT_EQ(rows.size(), mc.cells.size());
  EXPECT_EQ(rows[0].at("method"), mc.cells[0].method);
  EXPECT_NEAR(std::stod(rows[0].at("trans_median_mm")), mc.cells[0].translation_mm.median, 5.1e-7);
  EXPECT_NEAR(std::stod(rows[0].at("crb_translation_mm")), mc.levels[0].crb_translation_mm, 5.1e-7);
  EXPECT_EQ(rows[0].at("trials"), "3");
}

// One report run (building it takes seconds: each gtest case runs in its own process under
// ctest), checked from every side.
TEST(CompareReportFiles, OneRunWritesEveryFileConsistentAndSelfContained) {
  const std::string dir = test::ScratchDir("compare_report_files");
  WriteCompareReport(test::SmallReport(), dir);
  {
    SCOPED_TRACE("WritesEveryFileAndEveryPlot");
    WritesEveryFileAndEveryPlot(&dir);
  }
  {
    SCOPED_TRACE("EveryTableNumberIsTheResultJsonNumber");
    EveryTableNumberIsTheResultJsonNumber(&dir);
  }
  {
    SCOPED_TRACE("Table2CsvHasEveryTestSampleOfEveryMethod");
    Table2CsvHasEveryTestSampleOfEveryMethod(&dir);
  }
  {
    SCOPED_TRACE("Table2AndFig9AreTheSameRowsAsResultJson");
    Table2AndFig9AreTheSameRowsAsResultJson(&dir);
  }
  {
    SCOPED_TRACE("UncertaintyIsInTheReportAsInResultJson");
    UncertaintyIsInTheReportAsInResultJson(&dir);
  }
  {
    SCOPED_TRACE("TouchPointErrorsAreEveryPointInEveryFormat");
    TouchPointErrorsAreEveryPointInEveryFormat(&dir);
  }
  {
    SCOPED_TRACE("AMethodThatCannotRunSaysWhyInEveryFormat");
    AMethodThatCannotRunSaysWhyInEveryFormat(&dir);
  }
  {
    SCOPED_TRACE("HtmlIsSelfContained");
    HtmlIsSelfContained(&dir);
  }
  {
    SCOPED_TRACE("RepeatabilityAndTouchPointSectionsComeFromThePlainStructs");
    RepeatabilityAndTouchPointSectionsComeFromThePlainStructs(&dir);
  }
  {
    SCOPED_TRACE("MonteCarloCsvHasOneRowPerMethodAndLevelWithTheBound");
    MonteCarloCsvHasOneRowPerMethodAndLevelWithTheBound(&dir);
  }
}

TEST(HtmlReport, EachFigureIsInItsOwnDatasetSectionWhateverTheNames) {
  CompareReport r = test::SmallReport();
  evaluation::DatasetComparison a = r.datasets.front(), ab = a, mc = a, empty;
  a.name = "a";
  ab.name = "a-b";
  mc.name = "mc";
  empty.name = "empty";  // no method at all: no plot, no crash
  r.datasets = {a, ab, mc, empty};
  const std::vector<Plot> plots = ReportPlots(r);
  const std::vector<std::string> svgs(plots.size(), "<svg></svg>");
  const std::string html = HtmlReport(r, plots, svgs);
  const std::size_t sec_a = html.find("id=\"ds-a\""), sec_ab = html.find("id=\"ds-a-b\""),
                    sec_mc = html.find("id=\"ds-mc-data\""), sec_empty = html.find("id=\"ds-empty\""),
                    sec_montecarlo = html.find("id=\"monte-carlo\"");
  ASSERT_NE(sec_a, std::string::npos);
  ASSERT_NE(sec_ab, std::string::npos);
  ASSERT_NE(sec_mc, std::string::npos);
  ASSERT_NE(sec_empty, std::string::npos);
  ASSERT_NE(sec_montecarlo, std::string::npos);
  const std::size_t fig_ab = html.find("id=\"fig-a-b-overview\"");
  EXPECT_GT(fig_ab, sec_ab);  // not pulled into section "a" by its name prefix
  EXPECT_GT(html.find("id=\"fig-mc-data-overview\""), sec_mc);
  EXPECT_GT(html.find("id=\"fig-mc-rotation\""), sec_montecarlo);
  for (const Plot& p : plots) EXPECT_EQ(p.name.rfind("empty", 0), std::string::npos) << p.name;
}

TEST(CsvWriters, QuoteFieldsWithCommasAndQuotes) {
  CompareReport r;
  evaluation::DatasetComparison d;
  d.name = "a,b";
  evaluation::MethodRun run;
  run.method = "m";
  run.input = "target poses";
  run.not_run_reason = "say \"why\", twice";
  d.runs.push_back(run);
  r.datasets.push_back(d);
  const std::string csv = MethodsCsv(r);
  EXPECT_NE(csv.find("\"a,b\",m,target poses,not-run,0"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\"say \"\"why\"\", twice\""), std::string::npos) << csv;
}

class GnuplotEnv : public ::testing::Test {
 protected:
  void TearDown() override { unsetenv("HANDEYE_GNUPLOT"); }
};

TEST_F(GnuplotEnv, MissingGnuplotIsAClearError) {
  setenv("HANDEYE_GNUPLOT", "/nonexistent/gnuplot", 1);
  std::string why;
  EXPECT_FALSE(GnuplotAvailable(&why));
  EXPECT_NE(why.find("gnuplot-nox"), std::string::npos) << why;
  Plot p;
  p.name = "x";
  p.script = "plot x";
  try {
    RenderSvg(p);
    FAIL() << "no PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/gnuplot"), std::string::npos) << e.what();
  }
  const std::string out = test::ScratchDir("compare_report_no_gnuplot");
  CompareReport one_plot;  // a touch-point histogram only: cheap to build
  one_plot.touch_points.push_back({"touch", "m", "test", {0.001, 0.002}, {}, {}});
  EXPECT_THROW(WriteCompareReport(one_plot, out), PlotError);
  EXPECT_FALSE(fs::exists(fs::path(out) / "index.html"));
}

TEST_F(GnuplotEnv, GnuplotErrorsCarryGnuplotsMessageAndGoodPlotsArePrefixed) {
  Plot bad;
  bad.name = "bad";
  bad.script = "plot 'missing.dat' using 1:2";
  try {
    RenderSvg(bad);
    FAIL() << "no PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.dat"), std::string::npos) << e.what();
  }
  Plot good;
  good.name = "good";
  good.script = "set xlabel 'x [mm]'\nplot 'd.dat' using 1:2 with linespoints title 'a'";
  good.data_files["d.dat"] = "1 2\n2 3\n3 5\n";
  const std::string svg = RenderSvg(good);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("x [mm]"), std::string::npos);
  EXPECT_NE(svg.find("id='good_gpPt0'"), std::string::npos);
  Plot named;
  named.name = "a b";
  EXPECT_THROW(RenderSvg(named), PlotError);
}

}  // namespace
}  // namespace handeye::report
