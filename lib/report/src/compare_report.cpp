// WriteCompareReport: every file of the report folder, from one model.
#include "handeye/report/compare_report.h"

#include <filesystem>

#include "handeye/io/file_util.h"
#include "rows.h"

namespace handeye::report {

void WriteCompareReport(const CompareReport& report, const std::string& dir) {
  namespace fs = std::filesystem;
  CheckExtras(report);
  const std::vector<Plot> plots = ReportPlots(report);
  std::vector<std::string> svgs;
  svgs.reserve(plots.size());
  for (const Plot& p : plots) svgs.push_back(RenderSvg(p));

  const fs::path root(dir);
  fs::create_directories(root / "plots");
  for (std::size_t k = 0; k < plots.size(); ++k)
    io::WriteFileAtomic((root / "plots" / (plots[k].name + ".svg")).string(),
                        "<?xml version=\"1.0\" encoding=\"utf-8\" standalone=\"no\"?>\n" + svgs[k]);
  const std::vector<std::string> stems = internal::DatasetStems(report);
  for (std::size_t k = 0; k < report.datasets.size(); ++k) {
    const evaluation::DatasetComparison& d = report.datasets[k];
    const std::string& stem = stems[k];
    for (const evaluation::MethodRun& run : d.runs) {
      const fs::path m = root / stem / run.method;
      fs::create_directories(m);
      io::WriteFileAtomic((m / "result.json").string(), RunToJson(run, d, report.tool_version).dump(2) + "\n");
    }
  }
  io::WriteFileAtomic((root / "summary.json").string(), SummaryJson(report).dump(2) + "\n");
  io::WriteFileAtomic((root / "methods.csv").string(), MethodsCsv(report));
  io::WriteFileAtomic((root / "table2.csv").string(), Table2Csv(report));
  io::WriteFileAtomic((root / "agreement.csv").string(), AgreementCsv(report));
  io::WriteFileAtomic((root / "point_uncertainty.csv").string(), PointUncertaintyCsv(report));
  io::WriteFileAtomic((root / "rejected.csv").string(), RejectedCsv(report));
  if (report.monte_carlo) io::WriteFileAtomic((root / "montecarlo.csv").string(), MonteCarloCsv(*report.monte_carlo));
  if (!report.repeatability.empty()) io::WriteFileAtomic((root / "repeatability.csv").string(), RepeatabilityCsv(report));
  if (!report.touch_points.empty()) io::WriteFileAtomic((root / "touch_points.csv").string(), TouchPointsCsv(report));
  io::WriteFileAtomic((root / "report.md").string(), MarkdownReport(report, plots));
  io::WriteFileAtomic((root / "index.html").string(), HtmlReport(report, plots, svgs));
}

}  // namespace handeye::report
