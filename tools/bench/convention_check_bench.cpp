// The 1000-trial Monte Carlo of the convention check (evaluation/convention_trials.h) behind the
// table of docs/BRING_YOUR_OWN_ROBOT.md section 5: simulated recordings (both setups, 8 to 20
// poses, realistic noise, values rounded to 4 decimals) written in every candidate reading in
// turn. Not a test (tests/evaluation/convention_check_test.cpp runs a smaller version): it prints.
//   build/tools/bench/handeye_convention_check_bench [TRIALS [SEED]]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "handeye/evaluation/convention_trials.h"

int main(int argc, char** argv) {
  using namespace handeye::evaluation;
  ConventionTrialOptions o;
  if (argc > 1) o.trials = std::atoi(argv[1]);
  if (argc > 2) o.seed = std::strtoull(argv[2], nullptr, 10);
  if (o.trials < 1) {
    std::fprintf(stderr, "usage: handeye_convention_check_bench [TRIALS [SEED]]\n");
    return 2;
  }
  const ConventionTrialCounts c = RunConventionTrials(o);
  const double n = c.trials;
  std::printf("convention check Monte Carlo: %d trials, seed %llu, %zu written readings in turn, %d-%d poses, both setups\n",
              c.trials, static_cast<unsigned long long>(o.seed), AllWrittenReadings().size(), o.min_samples, o.max_samples);
  std::printf("noise: target %.3g deg / %.3g mm, robot %.3g deg / %.3g mm (per axis), values rounded to %d decimals\n",
              o.noise.target_rotation_sigma_deg, 1000 * o.noise.target_translation_sigma_m, o.noise.robot_rotation_sigma_deg,
              1000 * o.noise.robot_translation_sigma_m, o.decimals);
  std::printf("| test | passed | rate |\n| --- | --- | --- |\n");
  std::printf("| true reading ranked first (declared as written) | %d / %d | %.1f %% |\n", c.true_first, c.trials, 100 * c.true_first / n);
  std::printf("| declared as written not flagged | %d / %d | %.1f %% |\n", c.true_not_flagged, c.trials, 100 * c.true_not_flagged / n);
  std::printf("| wrong declaration flagged inconsistent | %d / %d | %.1f %% |\n", c.wrong_flagged, c.trials, 100 * c.wrong_flagged / n);
  std::printf("| ... and the true reading ranked first | %d / %d | %.1f %% |\n", c.wrong_true_first, c.trials, 100 * c.wrong_true_first / n);
  std::printf("| shifted pairing (+-1, +-2) found | %d / %d | %.1f %% |\n", c.shift_found, c.trials, 100 * c.shift_found / n);
  std::printf("highest score of the true reading: %.3f; lowest score of a wrong declaration: %.3g\n", c.worst_true_score,
              c.lowest_wrong_score);
  std::printf("time per check: %.2f ms\n", 1000 * c.seconds_per_check);
  for (const std::string& f : c.failures) std::printf("failed: %s\n", f.c_str());
  return 0;
}
