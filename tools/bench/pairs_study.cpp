// The accuracy of tsai's and park's pair sets against the number of samples (docs/METHODS.md, "The
// default pair set"): RMS error of the camera mount over seeded trials of the benchmark scene
// (lib/sim/scene.h defaults, 0.05 deg and 0.5 mm of target-pose noise) for every pair (`all`), the
// linear-time star + consecutive set, the default (`auto`), the AX = ZB maximum likelihood
// (robot_world.h) and its Cramer-Rao bound. Prints one Markdown table row per n.
//
//   handeye_pairs_study [--trials 200] [--max-all-pairs 2000] [--n 3,5,...]
//                       [--robot-noise-deg 0 --robot-noise-mm 0]
//
// Every method of a trial sees the same data; `all` is skipped above --max-all-pairs samples
// (n(n-1)/2 pairs per solve). With robot noise (the robot's measured poses off by that much per
// axis) the AX = ZB model, which takes the robot poses as exact, is no longer the data's model:
// the bound column is then the target-pose-only bound, a reference rather than a limit.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "handeye/sim/scene.h"
#include "handeye/solvers/linear.h"
#include "handeye/solvers/robot_world.h"
#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr double kSigmaRotDeg = 0.05, kSigmaTransM = 0.0005;

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Sum of squared errors (rotation deg^2, translation mm^2) and CPU seconds of one estimator.
struct Tally {
  double rot2 = 0.0, trans2 = 0.0, cpu_s = 0.0;
  int trials = 0, failures = 0;
  void Add(const Pose& estimate, const Pose& truth, double cpu) {
    const double r = RotationDistanceRad(estimate, truth) * kDegPerRad;
    const double t = 1e3 * TranslationDistanceM(estimate, truth);
    rot2 += r * r;
    trans2 += t * t;
    cpu_s += cpu;
    ++trials;
  }
  double RotRms() const { return std::sqrt(rot2 / trials); }
  double TransRms() const { return std::sqrt(trans2 / trials); }
};

enum Estimator { kTsaiAll, kParkAll, kTsaiStar, kParkStar, kTsaiAuto, kParkAuto, kMl, kCount };
const char* const kNames[kCount] = {"tsai all", "park all", "tsai star+cons", "park star+cons",
                                    "tsai auto", "park auto", "robot-world ML"};

struct Noise {
  double robot_deg = 0.0, robot_m = 0.0;
};

void RunTrial(int n, std::uint64_t seed, bool all_pairs, const Noise& extra,
              std::vector<Tally>* tallies, double* crb_rot2, double* crb_trans2) {
  std::mt19937_64 rng(seed);
  sim::SceneOptions o;
  o.samples = n;
  sim::Scene scene = sim::SynthesizeScene(o, rng);
  sim::NoiseOptions noise;
  noise.target_rotation_sigma_deg = kSigmaRotDeg;
  noise.target_translation_sigma_m = kSigmaTransM;
  noise.robot_rotation_sigma_deg = extra.robot_deg;
  noise.robot_translation_sigma_m = extra.robot_m;
  sim::AddNoise(noise, rng, &scene);
  std::vector<PoseSample> samples;
  std::vector<Pose> hands;
  for (const sim::SimSample& s : scene.samples) {
    samples.push_back({s.id, s.base_from_flange, s.cam_from_target});
    hands.push_back(s.base_from_flange_true);
  }
  const Pose truth = scene.options.flange_from_cam;
  // The bound at the true robot poses (the robot-noise-free model's).
  const Matrix12d information = RobotWorldInformation(
      hands, truth, scene.options.base_from_target, kSigmaRotDeg / kDegPerRad, kSigmaTransM);
  const Matrix12d crb = information.inverse();
  *crb_rot2 += crb.topLeftCorner<3, 3>().trace() * kDegPerRad * kDegPerRad;
  *crb_trans2 += crb.block<3, 3>(3, 3).trace() * 1e6;
  for (int e = 0; e < kCount; ++e) {
    if ((e == kTsaiAll || e == kParkAll) && !all_pairs) continue;
    SolverOptions options;
    options.motion_pairs->pairs = e <= kParkAll    ? MotionPairs::kAll
                                 : e <= kParkStar ? MotionPairs::kStarConsecutive
                                                  : MotionPairs::kAuto;
    const double start = ThreadCpuSeconds();
    Pose estimate;
    bool ok = false;
    if (e == kMl) {
      const HandEyeResult r = SolveRobotWorld(samples, options);
      ok = r.usable();
      estimate = r.camera_mount();
    } else {
      const bool tsai = e == kTsaiAll || e == kTsaiStar || e == kTsaiAuto;
      const HandEyeResult r = tsai ? SolveTsai(samples, options) : SolvePark(samples, options);
      ok = r.usable();
      estimate = r.camera_mount();
    }
    const double cpu = ThreadCpuSeconds() - start;
    if (ok) (*tallies)[e].Add(estimate, truth, cpu);
    else ++(*tallies)[e].failures;
  }
}

std::vector<int> ParseList(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  using namespace handeye;
  int trials = 200, max_all = 2000;
  Noise extra;
  std::vector<int> ns = {3, 5, 10, 20, 50, 100, 200, 201, 500, 1000, 2000, 5000, 10000, 100000};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--trials") trials = std::atoi(argv[i + 1]);
    else if (flag == "--max-all-pairs") max_all = std::atoi(argv[i + 1]);
    else if (flag == "--n") ns = ParseList(argv[i + 1]);
    else if (flag == "--robot-noise-deg") extra.robot_deg = std::atof(argv[i + 1]);
    else if (flag == "--robot-noise-mm") extra.robot_m = 1e-3 * std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  std::printf("| n | trials | CRB rot deg / trans mm |");
  for (int e = 0; e < kCount; ++e) std::printf(" %s |", kNames[e]);
  std::printf(" auto / all (tsai; park) |\n|");
  for (int e = 0; e < kCount + 4; ++e) std::printf(" --- |");
  std::printf("\n");
  for (int n : ns) {
    std::vector<Tally> tallies(kCount);
    double crb_rot2 = 0.0, crb_trans2 = 0.0;
    for (int t = 0; t < trials; ++t)
      RunTrial(n, 1000003ULL * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(t),
               n <= max_all, extra, &tallies, &crb_rot2, &crb_trans2);
    std::printf("| %d | %d | %.5f / %.4f |", n, trials, std::sqrt(crb_rot2 / trials),
                std::sqrt(crb_trans2 / trials));
    for (const Tally& t : tallies) {
      if (t.trials == 0) std::printf(" - |");
      else std::printf(" %.5f / %.4f (%.3g ms%s) |", t.RotRms(), t.TransRms(), 1e3 * t.cpu_s / t.trials,
                       t.failures ? ", failures" : "");
    }
    if (tallies[kTsaiAll].trials > 0)
      std::printf(" %.3f / %.3f; %.3f / %.3f |\n", tallies[kTsaiAuto].RotRms() / tallies[kTsaiAll].RotRms(),
                  tallies[kTsaiAuto].TransRms() / tallies[kTsaiAll].TransRms(),
                  tallies[kParkAuto].RotRms() / tallies[kParkAll].RotRms(),
                  tallies[kParkAuto].TransRms() / tallies[kParkAll].TransRms());
    else
      std::printf(" - |\n");
    std::fflush(stdout);
  }
  return 0;
}
