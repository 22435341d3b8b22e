// Monte Carlo comparison on a simulated scenario (`handeye compare --scenario yang2025`,
// docs/REPORT.md): for each noise level, `trials` independent scenes of seed 000's experiment
// (lib/sim/yang2025.h), every applicable method on each, the error of its camera mount against the
// truth, and the Cramer-Rao bound (crb.h) of the same scenes for reference.
//
// Noise level s scales the scenario's sensor noise: depth sigma = s * depth_noise_fraction (2.5 mm
// at 0.5 m for s = 1) and pixel sigma = s * pixel_sigma_px (0.3 px for s = 1). The solvers' noise
// model (FixedPointOptions) is set to the same sigmas, so the weighted methods see the truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handeye/evaluation/compare.h"
#include "handeye/sim/yang2025.h"

namespace handeye::evaluation {

struct MonteCarloOptions {
  std::string scenario = "yang2025";   // the only scenario so far
  sim::Yang2025Options scene;          // the noise of one level is scene's noise times the level
  std::vector<double> noise_levels = {0.5, 1.0, 2.0};
  int trials = 200;
  std::uint64_t seed = 1;              // trial t of level l draws from seed + 1000003 l + t
  // The options of the corner-pixel method (reprojection) at every level (the noise model of the
  // fixed-point methods follows the level instead).
  ReprojectionOptions reprojection;
  bool IsValid(std::string* why) const;
};

// Order statistics of one method's errors at one noise level.
struct ErrorStats {
  int count = 0;  // usable trials
  double mean = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
};

struct MonteCarloCell {
  std::string method;
  double noise_level = 0.0;
  int trials = 0;
  int failed = 0;                  // trials whose result was not usable
  std::string first_failure;       // message of the first one
  ErrorStats rotation_deg;
  ErrorStats translation_mm;
  double mean_time_s = 0.0;        // mean wall time per trial
  std::vector<double> rotation_errors_deg;    // every usable trial, trial order
  std::vector<double> translation_errors_mm;
};

struct MonteCarloLevel {
  double noise_level = 0.0;
  double depth_noise_fraction = 0.0;
  double pixel_sigma_px = 0.0;
  // Mean over the trials of the bound's RMS errors (sqrt of the trace of each block).
  double crb_rotation_deg = 0.0;
  double crb_translation_mm = 0.0;
  int crb_trials = 0;              // trials where the bound could be computed
};

struct MonteCarloResult {
  MonteCarloOptions options;
  std::vector<std::string> methods;       // that ran
  std::vector<std::pair<std::string, std::string>> not_run;  // method, why
  std::vector<MonteCarloLevel> levels;    // noise_levels order
  std::vector<MonteCarloCell> cells;      // level-major, then methods order
  double elapsed_s = 0.0;
};

// Median and 95th percentile by linear interpolation between order statistics (type 7).
ErrorStats StatsOf(std::vector<double> values);

// Throws std::runtime_error for invalid options (the message names the option).
MonteCarloResult RunMonteCarlo(const std::vector<const MethodInfo*>& methods,
                               const MonteCarloOptions& options,
                               const ProgressCallback& progress = {});

}  // namespace handeye::evaluation
