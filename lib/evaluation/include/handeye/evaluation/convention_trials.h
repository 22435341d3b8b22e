// Monte Carlo of the convention check (convention_check.h) on simulated recordings (lib/sim): the
// robot poses written in every candidate reading, 8 to 20 well-spread poses at realistic noise,
// both setups. Each trial checks three things (docs/CLI.md "handeye check", the table of
// docs/BRING_YOUR_OWN_ROBOT.md; tools/bench/convention_check_bench.cpp runs 1000 trials):
//  - true:    declared as written: is the true reading ranked first (and not found inconsistent)?
//  - wrong:   declared as another candidate reading (or with the target poses inverted): is the
//             declared reading flagged inconsistent, with the true reading ranked first?
//  - shifted: declared as written, but every target pose paired with the robot pose s = +-1 or
//             +-2 samples away: is the shift found (the true reading at that shift ranked first)?
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handeye/evaluation/convention_check.h"
#include "handeye/sim/scene.h"

namespace handeye::evaluation {

struct ConventionTrialOptions {
  int trials = 1000;
  std::uint64_t seed = 1;
  int min_samples = 8, max_samples = 20;
  // Noise of the recorded poses: target poses as PnP gives them on a 9x6 board at 0.3-0.6 m
  // (0.05 deg, 0.5 mm per axis), robot poses as an industrial arm repeats (0.01 deg, 0.05 mm).
  sim::NoiseOptions noise = [] {
    sim::NoiseOptions n;
    n.target_rotation_sigma_deg = 0.05;
    n.target_translation_sigma_m = 0.0005;
    n.robot_rotation_sigma_deg = 0.01;
    n.robot_translation_sigma_m = 0.00005;
    return n;
  }();
  // Decimals the written values keep (controllers print 2 to 6): 4.
  int decimals = 4;
  ConventionCheckOptions check;
};

// A trial's recording: the robot values of a scene written in `written_as` (rounded to
// `decimals`), the measured target poses, optionally inverted, paired with the robot sample
// `shift` positions away (robot k with the target pose of sample k - shift, so the check should
// find +shift).
ConventionCheckInput SimulatedCheckInput(const sim::Scene& scene, const PoseReading& written_as, int decimals,
                                         const PoseReading& declared, bool target_inverted, int shift);

// Every reading the trials write: the candidates of a 6-value (Euler / rotation vector), a
// quaternion, a 4x4 and a 3x4 matrix row.
std::vector<PoseReading> AllWrittenReadings();

struct ConventionTrialCounts {
  int trials = 0;
  int true_first = 0;          // true reading ranked first when declared as written
  int true_not_flagged = 0;    // ... and the verdict is not "inconsistent"
  int wrong_flagged = 0;       // a wrong declaration found inconsistent
  int wrong_true_first = 0;    // ... with the true reading ranked first
  int shift_found = 0;         // a shifted pairing found (true reading at the shift ranked first, declared flagged)
  double worst_true_score = 0; // the highest score of the true reading over the trials
  double lowest_wrong_score = 1e300;  // the lowest score of a wrong declaration
  double seconds_per_check = 0;
  std::vector<std::string> failures;  // one line per failed trial (reading, what failed)
};

ConventionTrialCounts RunConventionTrials(const ConventionTrialOptions& options);

}  // namespace handeye::evaluation
