// Turns a simulated scene into solver input (measured poses), and names its ground truth.
#pragma once

#include <vector>

#include "handeye/sim/scene.h"
#include "handeye/solvers/types.h"

namespace handeye::test {

inline std::vector<PoseSample> MeasuredSamples(const sim::Scene& scene) {
  std::vector<PoseSample> samples;
  for (const sim::SimSample& s : scene.samples)
    samples.push_back({s.id, s.base_from_flange, s.cam_from_target});
  return samples;
}

// The camera mount the solver must find: flange_from_cam (eye-in-hand) or base_from_cam.
inline Pose TrueCameraMount(const sim::Scene& scene) {
  return scene.options.setup == Setup::kEyeInHand ? scene.options.flange_from_cam
                                                  : scene.options.base_from_cam;
}

}  // namespace handeye::test
