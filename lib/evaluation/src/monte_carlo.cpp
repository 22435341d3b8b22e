#include "handeye/evaluation/monte_carlo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "handeye/evaluation/crb.h"
#include "handeye/sim/corners.h"

namespace handeye::evaluation {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

double Quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

bool MonteCarloOptions::IsValid(std::string* why) const {
  if (scenario != "yang2025") {
    *why = "unknown scenario '" + scenario + "' (known: yang2025)";
    return false;
  }
  if (trials < 1) {
    *why = "trials must be at least 1, got " + std::to_string(trials);
    return false;
  }
  if (noise_levels.empty()) {
    *why = "no noise level given";
    return false;
  }
  for (double s : noise_levels) {
    if (!std::isfinite(s) || s <= 0.0) {
      *why = "noise levels must be finite and positive (the bound is zero at zero noise), got " + std::to_string(s);
      return false;
    }
  }
  return true;
}

ErrorStats StatsOf(std::vector<double> values) {
  ErrorStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  for (double v : values) s.mean += v / static_cast<double>(values.size());
  s.median = Quantile(values, 0.5);
  s.p95 = Quantile(values, 0.95);
  s.max = values.back();
  return s;
}

MonteCarloResult RunMonteCarlo(const std::vector<const MethodInfo*>& methods,
                               const MonteCarloOptions& options, const ProgressCallback& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw std::runtime_error("Monte Carlo: " + why);
  sim::ValidateYang2025Options(options.scene);
  const auto start = std::chrono::steady_clock::now();
  MonteCarloResult out;
  out.options = options;

  // Which methods can run on this scenario: decided once, on the shape of its input (every
  // sample has points and a target pose), not per trial.
  DatasetInputs shape;
  {
    std::mt19937_64 rng(options.seed);
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025(options.scene, rng);
    shape.points = FixedPointObservations{scene.train, {}, "simulation", true};
    shape.poses = Observations{};
    shape.poses->samples = *PoseSamplesOf(scene.train);
    shape.corners = CornerObservations{sim::Yang2025Corners(scene), {}};
  }
  std::vector<const MethodInfo*> runnable;
  SolverOptions base_options;
  for (const MethodInfo* m : methods) {
    const std::string w = WhyNotRun(*m, shape, base_options);
    if (w.empty()) {
      runnable.push_back(m);
      out.methods.push_back(m->name);
    } else {
      out.not_run.emplace_back(m->name, w);
    }
  }

  const int total = static_cast<int>(options.noise_levels.size()) * options.trials;
  int done = 0;
  for (std::size_t l = 0; l < options.noise_levels.size(); ++l) {
    const double level = options.noise_levels[l];
    sim::Yang2025Options scene_options = options.scene;
    scene_options.depth_noise_fraction *= level;
    scene_options.pixel_sigma_px *= level;
    SolverOptions solver_options;
    solver_options.reprojection = options.reprojection;
    // FixedPointOptions: depth_sigma_at_1m = fraction / 0.5 m * 1 m^2 (sim/yang2025.h).
    solver_options.fixed_point->depth_sigma_at_1m_m = 2.0 * scene_options.depth_noise_fraction;
    solver_options.fixed_point->pixel_sigma_px = scene_options.pixel_sigma_px;
    solver_options.fixed_point->focal_px = scene_options.camera.fx_px;

    MonteCarloLevel lv;
    lv.noise_level = level;
    lv.depth_noise_fraction = scene_options.depth_noise_fraction;
    lv.pixel_sigma_px = scene_options.pixel_sigma_px;
    std::vector<MonteCarloCell> cells(runnable.size());
    for (std::size_t k = 0; k < runnable.size(); ++k) {
      cells[k].method = runnable[k]->name;
      cells[k].noise_level = level;
    }
    for (int t = 0; t < options.trials; ++t) {
      std::mt19937_64 rng(options.seed + 1000003ULL * l + static_cast<std::uint64_t>(t));
      const sim::Yang2025Scene scene = sim::SynthesizeYang2025(scene_options, rng);
      DatasetInputs in;
      in.points = FixedPointObservations{scene.train, {}, "simulation", true};
      in.poses = Observations{};
      in.poses->samples = *PoseSamplesOf(scene.train);
      in.corners = CornerObservations{sim::Yang2025Corners(scene), {}};
      const FixedPointCrb crb = FixedPointCramerRao(scene.train_true, scene.flange_from_cam, solver_options);
      if (crb.ok) {
        lv.crb_rotation_deg += crb.rotation_rms_deg;
        lv.crb_translation_mm += 1000.0 * crb.translation_rms_m;
        ++lv.crb_trials;
      }
      for (std::size_t k = 0; k < runnable.size(); ++k) {
        MonteCarloCell& cell = cells[k];
        ++cell.trials;
        const auto t0 = std::chrono::steady_clock::now();
        const HandEyeResult r = RunMethod(*runnable[k], in, solver_options);
        cell.mean_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!r.usable()) {
          if (cell.failed++ == 0) cell.first_failure = r.message;
          continue;
        }
        cell.rotation_errors_deg.push_back(RotationDistanceRad(r.camera_mount(), scene.flange_from_cam) * kDegPerRad);
        cell.translation_errors_mm.push_back(1000.0 * TranslationDistanceM(r.camera_mount(), scene.flange_from_cam));
      }
      if (progress) progress({++done, total, "noise " + std::to_string(level) + ", trial " + std::to_string(t + 1)});
    }
    if (lv.crb_trials > 0) {
      lv.crb_rotation_deg /= lv.crb_trials;
      lv.crb_translation_mm /= lv.crb_trials;
    }
    for (MonteCarloCell& cell : cells) {
      cell.mean_time_s /= std::max(1, cell.trials);
      cell.rotation_deg = StatsOf(cell.rotation_errors_deg);
      cell.translation_mm = StatsOf(cell.translation_errors_mm);
      out.cells.push_back(std::move(cell));
    }
    out.levels.push_back(lv);
  }
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace handeye::evaluation
