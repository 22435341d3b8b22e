#include "report_fixture.h"

#include "handeye/io/dataset.h"
#include "handeye/test/datasets.h"

namespace handeye::test {

const report::CompareReport& SmallReport() {
  static const report::CompareReport report = [] {
    report::CompareReport r;
    r.tool_version = "test";
    r.command = "report test fixture";
    const io::Dataset d = io::LoadDataset(BundledDatasetDir("sim-eye-in-hand"));
    const std::vector<const MethodInfo*> methods = {FindMethod("opencv-park"), FindMethod("yang2025"),
                                                    FindMethod("method-a")};
    evaluation::DatasetComparison c = evaluation::CompareOnDataset(d, methods, SolverOptions{});
    evaluation::MethodRun not_run;
    not_run.method = "opencv-tsai";
    not_run.input = "target poses";
    not_run.not_run_reason = "needs target poses (cam_from_target): the dataset has none";
    c.runs.push_back(not_run);
    r.datasets.push_back(c);
    evaluation::MonteCarloOptions mc;
    mc.trials = 3;
    mc.noise_levels = {0.5, 1.0};
    r.monte_carlo = evaluation::RunMonteCarlo({FindMethod("opencv-park"), FindMethod("yang2025")}, mc);
    report::RepeatabilityTable t;
    t.title = "Table 1: repeatability of the rotation";
    t.source = "made up for the test";
    t.columns = {"rx [deg]", "ry [deg]", "rz [deg]"};
    t.rows = {{"run 1", {0.1, 0.2, 0.3}}, {"run 2", {0.15, 0.25, 0.35}}, {"std", {0.0354, 0.0354, 0.0354}}};
    r.repeatability.push_back(t);
    report::TouchPointErrors touch;
    touch.title = "Fig. 8: touch-point errors";
    touch.method = "space-grid";
    touch.source = "made up for the test";
    for (int k = 0; k < 50; ++k) touch.errors_m.push_back(0.0004 + 0.00002 * k);
    r.touch_points.push_back(touch);
    return r;
  }();
  return report;
}

}  // namespace handeye::test
