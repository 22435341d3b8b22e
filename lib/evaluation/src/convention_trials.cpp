#include "handeye/evaluation/convention_trials.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "handeye/sim/random.h"

namespace handeye::evaluation {
namespace {

double Round(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

std::string Label(const PoseReading& r) { return r.Describe(); }

}  // namespace

std::vector<PoseReading> AllWrittenReadings() {
  std::vector<PoseReading> out;
  PoseReading euler;
  euler.format = RotationFormat::kEuler;
  PoseReading quat;
  quat.format = RotationFormat::kQuaternion;
  PoseReading m44;
  m44.format = RotationFormat::kMatrix;
  PoseReading m34 = m44;
  m34.matrix_rows = 3;
  for (const PoseReading& d : {euler, quat, m44, m34})
    for (const PoseReading& r : CandidateReadings(d))
      if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
  return out;
}

ConventionCheckInput SimulatedCheckInput(const sim::Scene& scene, const PoseReading& written_as, int decimals,
                                         const PoseReading& declared, bool target_inverted, int shift) {
  ConventionCheckInput in;
  in.setup = scene.options.setup;
  in.declared = declared;
  in.target_source = target_inverted ? "simulated target poses (inverted)" : "simulated target poses";
  const long n = static_cast<long>(scene.samples.size());
  for (long k = 0; k < n; ++k) {
    const sim::SimSample& s = scene.samples[static_cast<std::size_t>(k)];
    CheckSample c;
    c.id = s.id;
    for (double v : PoseToValues(written_as, s.base_from_flange)) c.robot_values.push_back(Round(v, decimals));
    const long partner = k - shift;
    if (partner >= 0 && partner < n) {
      Pose t = scene.samples[static_cast<std::size_t>(partner)].cam_from_target;
      c.cam_from_target = target_inverted ? Pose(t.inverse()) : t;
    }
    in.samples.push_back(std::move(c));
  }
  return in;
}

ConventionTrialCounts RunConventionTrials(const ConventionTrialOptions& o) {
  ConventionTrialCounts counts;
  const std::vector<PoseReading> readings = AllWrittenReadings();
  std::mt19937_64 rng(o.seed);
  double seconds = 0;
  int checks = 0;
  auto run = [&](const ConventionCheckInput& in) {
    const auto start = std::chrono::steady_clock::now();
    ConventionCheckResult r = CheckConventions(in, o.check);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++checks;
    return r;
  };
  for (int t = 0; t < o.trials; ++t) {
    sim::SceneOptions so;
    so.setup = t % 2 ? Setup::kEyeToHand : Setup::kEyeInHand;
    so.samples = o.min_samples + static_cast<int>(sim::UniformIndex(rng, static_cast<std::size_t>(o.max_samples - o.min_samples + 1)));
    sim::Scene scene = sim::SynthesizeScene(so, rng);
    sim::AddNoise(o.noise, rng, &scene);
    const PoseReading truth = readings[static_cast<std::size_t>(t) % readings.size()];
    ++counts.trials;
    std::ostringstream where;
    where << "trial " << t << " (" << ToString(so.setup) << ", " << so.samples << " poses, written as " << Label(truth) << ")";

    // True: declared as written.
    const ConventionCheckResult a = run(SimulatedCheckInput(scene, truth, o.decimals, truth, false, 0));
    const bool first = a.best() && a.best()->robot == truth && a.best()->shift == 0;
    counts.true_first += first;
    counts.true_not_flagged += a.verdict != CheckVerdict::kInconsistent;
    if (a.declared()) counts.worst_true_score = std::max(counts.worst_true_score, a.declared()->score);
    if (!first || a.verdict == CheckVerdict::kInconsistent)
      counts.failures.push_back(where.str() + ": declared as written, best " + (a.best() ? a.best()->label : "none") +
                                ", verdict " + ToString(a.verdict));

    // Wrong: another reading of the same values (every 13th trial: the target poses inverted).
    const bool invert_target = t % 13 == 5;
    PoseReading wrong = truth;
    if (!invert_target) {
      const std::vector<PoseReading> family = CandidateReadings(truth);
      std::size_t k = sim::UniformIndex(rng, family.size());
      while (family[k] == truth) k = (k + 1) % family.size();
      wrong = family[k];
    }
    const ConventionCheckResult b = run(SimulatedCheckInput(scene, truth, o.decimals, wrong, invert_target, 0));
    PoseReading expected_best = truth;
    if (invert_target) expected_best.inverted = !expected_best.inverted;  // target inverted = robot inverted
    const bool flagged = b.verdict == CheckVerdict::kInconsistent;
    const bool b_first = b.best() && b.best()->robot == expected_best && b.best()->shift == 0;
    counts.wrong_flagged += flagged;
    counts.wrong_true_first += b_first;
    if (b.declared()) counts.lowest_wrong_score = std::min(counts.lowest_wrong_score, b.declared()->score);
    if (!flagged || !b_first)
      counts.failures.push_back(where.str() + ": declared " + (invert_target ? "with the target poses inverted" : Label(wrong)) +
                                ", best " + (b.best() ? b.best()->label : "none") + ", verdict " + ToString(b.verdict));

    // Shifted pairing.
    static const int kShifts[4] = {1, -1, 2, -2};
    const int shift = kShifts[t % 4];
    const ConventionCheckResult c = run(SimulatedCheckInput(scene, truth, o.decimals, truth, false, shift));
    const bool found = c.best() && c.best()->robot == truth && c.best()->shift == shift && c.verdict == CheckVerdict::kInconsistent;
    counts.shift_found += found;
    if (!found)
      counts.failures.push_back(where.str() + ": pairs shifted by " + std::to_string(shift) + ", best " +
                                (c.best() ? c.best()->label : "none") + ", verdict " + ToString(c.verdict));
  }
  counts.seconds_per_check = checks ? seconds / checks : 0.0;
  return counts;
}

}  // namespace handeye::evaluation
