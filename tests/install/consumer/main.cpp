// A downstream user of the installed library: simulate, solve, check.
#include <cstdio>
#include <random>

#include "handeye/sim/scene.h"
#include "handeye/solvers/registry.h"

int main() {
  std::mt19937_64 rng(7);
  const handeye::sim::Scene scene = handeye::sim::SynthesizeScene({}, rng);
  std::vector<handeye::PoseSample> samples;
  for (const auto& s : scene.samples) samples.push_back({s.id, s.base_from_flange, s.cam_from_target});
  const handeye::HandEyeResult r = handeye::FindMethod("opencv-park")->solve(samples, {});
  const double err = handeye::RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) +
                     handeye::TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam);
  if (!r.usable() || !(err < 1e-9)) {
    std::printf("failed: %s (error %g)\n", r.message.c_str(), err);
    return 1;
  }
  std::printf("flange_from_cam recovered (error %.1e)\n", err);
  return 0;
}
