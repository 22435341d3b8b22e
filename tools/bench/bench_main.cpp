// Benchmarks of every calibration method on simulated data (docs/benchmarks.md): time per solve
// and memory, at n = 20, 100, 1000, 1e4, 1e5 samples; the methods that use all n(n-1)/2 pose pairs
// (OpenCV, ViSP) only up to the n where one solve stays under a minute (measured, see the docs).
// Each benchmark is named "<method>/<n>". Memory: counters rss_before_MB (resident set after the
// data were made, before the first solve) and peak_rss_MB (getrusage ru_maxrss at the end); run
// one case per process (tools/bench/run_benchmarks.sh) so the peak belongs to that case.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "handeye/sim/corners.h"
#include "handeye/sim/scene.h"
#include "handeye/solvers/registry.h"

namespace handeye {
namespace {

double CurrentRssMb() {
  long pages = 0, resident = 0;
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
  std::fclose(f);
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// The default simulated scene (lib/sim/scene.h) with 0.2 px corner noise and 0.05 deg / 0.5 mm
// pose noise, seed 1; every method reads the same scene.
struct Data {
  std::vector<PoseSample> poses;
  std::vector<FixedPointSample> points;  // corner 0 of the board (seed 000's single fixed point)
  CornerDataset corners;
};

std::unique_ptr<Data> MakeData(int n) {
  std::mt19937_64 rng(1);
  sim::SceneOptions options;
  options.samples = n;
  sim::Scene scene = sim::SynthesizeScene(options, rng);
  sim::NoiseOptions noise;
  noise.pixel_sigma_px = 0.2;
  noise.target_rotation_sigma_deg = 0.05;
  noise.target_translation_sigma_m = 0.0005;
  sim::AddNoise(noise, rng, &scene);
  auto data = std::make_unique<Data>();
  data->corners = sim::SceneCorners(scene);
  const Eigen::Vector3d corner0 = scene.options.board.CornersInTarget()[0];
  for (const sim::SimSample& s : scene.samples) {
    data->poses.push_back({s.id, s.base_from_flange, s.cam_from_target});
    data->points.push_back({s.id, s.base_from_flange, {{0, s.cam_from_target * corner0}},
                            s.cam_from_target});
  }
  return data;
}

void Run(benchmark::State& state, const MethodInfo* method) {
  const int n = static_cast<int>(state.range(0));
  const std::unique_ptr<Data> data = MakeData(n);
  const double rss_before = CurrentRssMb();
  SolverOptions options;
  bool usable = true;
  for (auto _ : state) {
    const HandEyeResult r = method->input == MethodInput::kTargetPoses ? method->solve(data->poses, options)
                            : method->input == MethodInput::kCorners  ? method->solve_corners(data->corners, options)
                                                                      : method->solve_points(data->points, options);
    usable = usable && r.usable();
    benchmark::DoNotOptimize(r.flange_from_cam);
  }
  if (!usable) state.SkipWithError("the method returned no usable calibration");
  state.counters["rss_before_MB"] = rss_before;
  state.counters["peak_rss_MB"] = PeakRssMb();
  state.SetComplexityN(n);
}

// Largest n each method runs at, so that one solve stays under a minute (measured on this
// machine, docs/benchmarks.md): the pair-based baselines grow as n^2 (OpenCV 4.6 Tsai: 16 s CPU at
// 1000, so about 30 min at 1e4); ViSP 3.5 takes 5 s at 100 and 78 s at 200 (DESIGN.md section 8);
// method-a took over 2 min at 1000. closed-loop screens by deletion diagnostics on its fit (linear
// in n, docs/METHOD_YANG2025.md section 3) and runs to 1e5.
int MaxSamples(const std::string& name) {
  if (name == "visp" || name == "method-a") return 100;
  if (name.rfind("opencv-", 0) == 0) return 1000;
  return 100000;
}

void RegisterAll() {
  for (const MethodInfo& m : Methods()) {
    // The space-grid methods (seed 002) need their planned motions (pure translations, then
    // rotations about one point), which the random scene is not: they would only time how long
    // they take to refuse it (at 1e5 samples, more than 15 minutes).
    if (m.needs_plan) continue;
    benchmark::internal::Benchmark* b =
        benchmark::RegisterBenchmark(m.name.c_str(), [&m](benchmark::State& s) { Run(s, &m); });
    b->Unit(benchmark::kMillisecond);
    for (int n : {20, 100, 1000, 10000, 100000})
      if (n <= MaxSamples(m.name)) b->Arg(n);
  }
}

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  handeye::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
