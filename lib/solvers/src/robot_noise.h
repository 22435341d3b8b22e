// The reprojection method's robot pose noise (internal to lib/solvers; docs/METHOD_REPROJECTION.md,
// "Robot pose noise"): the pixel variance and the covariance of the station corrections estimated
// by empirical Bayes (type-II maximum likelihood), alternating with the fit.
#pragma once

#include <vector>

#include "corner_problem.h"

namespace handeye::corner_problem {

struct RobotNoiseEstimate {
  double pixel_variance = 0.0;  // s2, px^2
  double pixel_dof = 0.0;       // 2 corners - the parameters the data determine
  Matrix6d sigma = Matrix6d::Zero();  // covariance of the robot's pose error (rad, m)
  int refits = 0;
  bool converged = false;
};

// From the pixel-only fit (`state`, `ev`, with `converged` its LM status): without robot noise
// (ReprojectionOptions::robot_noise off) or after a failed fit, the pixel variance of that fit;
// else the refits under the estimated prior, ending with a fit under the final estimates
// (`state`, `ev`, `iterations` and `converged` updated).
RobotNoiseEstimate EstimateRobotNoise(const CornerDataset& data,
                                      const std::vector<Pose>& world_from_hand,
                                      const ReprojectionOptions& o, State* state, Evaluation* ev,
                                      int* iterations, bool* converged);

}  // namespace handeye::corner_problem
