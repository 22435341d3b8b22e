// Seed 000's Method A (after Xu et al. 2019, "Method of hand-eye calibration for picking board
// robot", Trans. CSAM 50(12)): AX = XB solved by the Kronecker product and linear least squares,
// then refined by Levenberg-Marquardt. Here: rotation from the null vector of
// sum over pairs (I3 (x) R_A - R_B^T (x) I3) vec(R_X) = 0, scaled and projected to SO(3);
// translation from (R_A - I) t_X = R_X t_B - t_A; then LM (Eigen unsupported) over R_X = R0 Exp(w)
// and t_X on the residuals vec(R_A R_X - R_X R_B) and R_A t_X + t_A - R_X t_B - t_X (radians ~
// metres: with a D405 PnP both are of order 1e-4). Pairs: all i < j, A = hand_j^-1 hand_i, B = C_j
// C_i^-1 with C = cam_from_target (target fixed in the world frame). Frames: docs/FRAMES.md. Needs
// FixedPointSample::cam_from_target in every sample (kInvalidInput naming the sample otherwise);
// the points are used only for the common residual (FinishFixedPointResult).
#pragma once

#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/types.h"

namespace handeye {

HandEyeResult SolveMethodA(const std::vector<FixedPointSample>& samples,
                           const SolverOptions& options = {});

}  // namespace handeye
