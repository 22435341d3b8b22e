// Benchmarks of every calibration method on simulated data (docs/benchmarks.md): solver time, peak
// memory and the accuracy reached in the same run, at n = 20, 100, 1000, 1e4, 1e5 samples.
// Each case "<method>/<n>" runs Trials() solves, every one on its own seeded scene (seeds 1, 2, ...)
// made outside the timed region, so the time is the mean CPU time of one solve and the counters
// rot_rms_deg / trans_rms_mm are the RMS error of the camera mount against the truth over those
// trials. The methods that use all n(n-1)/2 pose pairs (OpenCV's AX = XB, ViSP) run only up to the
// n where one solve stays within minutes (MaxSamples). Variants "tsai-all-pairs" and
// "park-all-pairs" are tsai and park with every pair (--pairs all), the reference at 10^4 where
// OpenCV does not finish. Memory: counters rss_before_MB (resident set after the first trial's data
// were made, before its solve) and peak_rss_MB (getrusage ru_maxrss at the end); run one case per
// process (tools/bench/run_benchmarks.py) so the peak belongs to that case.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "handeye/sim/corners.h"
#include "handeye/sim/scene.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/registry.h"

namespace handeye {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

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

// One trial's data: the default simulated scene (lib/sim/scene.h) with 0.2 px corner noise and
// 0.05 deg / 0.5 mm target-pose noise, robot poses exact; only the input the method reads is made.
struct Data {
  std::vector<PoseSample> poses;
  std::vector<FixedPointSample> points;  // corner 0 of the board (seed 000's single fixed point)
  CornerDataset corners;
  Pose truth = Pose::Identity();  // flange_from_cam
};

std::unique_ptr<Data> MakeData(int n, std::uint64_t seed, MethodInput input) {
  std::mt19937_64 rng(seed);
  sim::SceneOptions options;
  options.samples = n;
  sim::Scene scene = sim::SynthesizeScene(options, rng);
  sim::NoiseOptions noise;
  noise.pixel_sigma_px = 0.2;
  noise.target_rotation_sigma_deg = 0.05;
  noise.target_translation_sigma_m = 0.0005;
  sim::AddNoise(noise, rng, &scene);
  auto data = std::make_unique<Data>();
  data->truth = scene.options.flange_from_cam;
  if (input == MethodInput::kCorners) {
    data->corners = sim::SceneCorners(scene);
    return data;
  }
  const Eigen::Vector3d corner0 = scene.options.board.CornersInTarget()[0];
  for (const sim::SimSample& s : scene.samples) {
    if (input == MethodInput::kTargetPoses)
      data->poses.push_back({s.id, s.base_from_flange, s.cam_from_target});
    else
      data->points.push_back({s.id, s.base_from_flange, {{0, s.cam_from_target * corner0}},
                              s.cam_from_target});
  }
  return data;
}

// A benchmarked method: a registry entry, with every pose pair for the "-all-pairs" variants.
struct Case {
  const MethodInfo* method = nullptr;
  std::string name;
  bool all_pairs = false;
};

HandEyeResult Solve(const Case& c, const Data& data) {
  SolverOptions options;
  if (c.all_pairs) options.motion_pairs->pairs = MotionPairs::kAll;
  const MethodInfo& m = *c.method;
  if (m.input == MethodInput::kTargetPoses) return m.solve(data.poses, options);
  if (m.input == MethodInput::kCorners) return m.solve_corners(data.corners, options);
  return m.solve_points(data.points, options);
}

void Run(benchmark::State& state, const Case& c, int n) {
  // Also over the first kPairedTrials trials (seeds 1-3), which every case runs: the paired
  // comparison of two methods on the same data (docs/benchmarks.md, the targets).
  constexpr int kPairedTrials = 3;
  double rss_before = 0.0, rot2 = 0.0, trans2 = 0.0, rot2_paired = 0.0, trans2_paired = 0.0;
  int trials = 0, failures = 0, paired = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Data> data = MakeData(n, seed++, c.method->input);
    if (trials + failures == 0) rss_before = CurrentRssMb();
    state.ResumeTiming();
    const HandEyeResult r = Solve(c, *data);
    state.PauseTiming();
    if (r.usable()) {
      const double e_r = RotationDistanceRad(r.flange_from_cam, data->truth) * kDegPerRad;
      const double e_t = 1e3 * TranslationDistanceM(r.flange_from_cam, data->truth);
      rot2 += e_r * e_r;
      trans2 += e_t * e_t;
      if (seed <= kPairedTrials + 1) {  // seed was incremented after this trial's data
        rot2_paired += e_r * e_r;
        trans2_paired += e_t * e_t;
        ++paired;
      }
      ++trials;
    } else {
      ++failures;
    }
    data.reset();
    state.ResumeTiming();
  }
  if (trials == 0) state.SkipWithError("the method returned no usable calibration");
  state.counters["trials"] = trials;
  state.counters["failures"] = failures;
  state.counters["rot_rms_deg"] = trials > 0 ? std::sqrt(rot2 / trials) : 0.0;
  state.counters["trans_rms_mm"] = trials > 0 ? std::sqrt(trans2 / trials) : 0.0;
  state.counters["rot_rms_first3_deg"] = paired > 0 ? std::sqrt(rot2_paired / paired) : 0.0;
  state.counters["trans_rms_first3_mm"] = paired > 0 ? std::sqrt(trans2_paired / paired) : 0.0;
  state.counters["rss_before_MB"] = rss_before;
  state.counters["peak_rss_MB"] = PeakRssMb();
}

bool UsesAllPairs(const Case& c) {
  const std::string& m = c.method->name;
  return c.all_pairs || m == "visp" ||
         (m.rfind("opencv-", 0) == 0 && !c.method->estimates_target_mount);
}

// Largest n each case runs at (measured on this machine, docs/benchmarks.md): the pair-based
// baselines grow as n^2 (OpenCV 4.6 Tsai: about 10 s at 1000, so about 20 min at 1e4); ViSP 3.5
// takes 30 s at 100; method-a over 2 min at 1000; every pair of tsai and park 30 s at 1e4.
int MaxSamples(const Case& c) {
  const std::string& m = c.method->name;
  if (m == "visp" || m == "method-a") return 100;
  if (c.all_pairs) return 10000;
  if (UsesAllPairs(c)) return 1000;
  return 100000;
}

// Trials per case: 100 up to 100 samples, 30 at 1000, 10 at 1e4, 3 at 1e5; the cases whose one
// solve takes seconds or more (every pair from 1000 samples on, ViSP at 100, reprojection from 1e4
// on) 3, reprojection at 1000 10, and reprojection at 1e5 (about 4 minutes a solve) 1. The RMS of k trials is known to
// about 1/sqrt(2k) relative (7 % at 100, 41 % at 3).
int Trials(const Case& c, int n) {
  const std::string& m = c.method->name;
  if (m == "reprojection" && n >= 100000) return 1;
  if (m == "reprojection" && n >= 1000) return n >= 10000 ? 3 : 10;
  if ((UsesAllPairs(c) && n >= 1000) || (m == "visp" && n >= 100)) return 3;
  return n <= 100 ? 100 : n <= 1000 ? 30 : n <= 10000 ? 10 : 3;
}

void Register(const Case& c) {
  for (int n : {20, 100, 1000, 10000, 100000}) {
    if (n > MaxSamples(c) || (c.all_pairs && n < 1000)) continue;
    const std::string name = c.name + "/" + std::to_string(n);
    benchmark::RegisterBenchmark(name.c_str(), [c, n](benchmark::State& s) { Run(s, c, n); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(Trials(c, n));
  }
}

void RegisterAll() {
  for (const MethodInfo& m : Methods()) {
    // The space-grid methods (seed 002) need their planned motions (pure translations, then
    // rotations about one point), which the random scene is not: they would only time how long
    // they take to refuse it (at 1e5 samples, more than 15 minutes).
    if (m.needs_plan) continue;
    Register({&m, m.name, false});
    if (m.name == "tsai" || m.name == "park") Register({&m, m.name + "-all-pairs", true});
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
