// Linear-time Tsai-Lenz and Park-Martin in Eigen (docs/METHODS.md, "tsai" and "park"). Both solve
// A X = X B over motion pairs (i, j): A = inverse(world_from_hand_j) * world_from_hand_i (robot
// motion), B = cam_from_target_j * inverse(cam_from_target_i) (camera motion), X = hand_from_cam,
// the convention of OpenCV's calibration_handeye.cpp (Hgij, Hcij), so that on the same pairs the
// answers agree with cv::calibrateHandEye to rounding. Frames: docs/FRAMES.md.
//
// Rotation:
//   tsai: Tsai & Lenz 1989 eq. (12)-(14): skew(Pa + Pb) P' = Pb - Pa with P = 2 sin(theta/2) axis,
//         least squares, P = 2 P' / sqrt(1 + |P'|^2);
//   park: Park & Martin 1994: M = sum beta alpha^T (alpha = log R_A, beta = log R_B),
//         R_X = (M^T M)^(-1/2) M^T.
// Translation (both): (R_A - I) t_X = R_X t_B - t_A, least squares.
// Every least squares is accumulated as 3x3 normal equations pair by pair, so time is linear in the
// number of pairs and memory is constant; SolverOptions::motion_pairs chooses the pairs
// (consecutive, star, both, all) and the rotation filters (small rotations skipped, as OpenCV
// does since PR #24897 for Tsai; near-180 deg rotations skipped for Tsai).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/types.h"

namespace handeye {

// The pair set options.pairs stands for with n samples (kAuto resolved; never kAuto).
MotionPairs ResolveMotionPairs(std::size_t n, const MotionPairOptions& options);
// The pairs (i, j), i < j, of `options.pairs` for n samples, before the rotation filters.
std::vector<std::pair<std::size_t, std::size_t>> MotionPairIndices(std::size_t n,
                                                                   const MotionPairOptions& options);

HandEyeResult SolveTsai(const std::vector<PoseSample>& samples, const SolverOptions& options = {});
HandEyeResult SolvePark(const std::vector<PoseSample>& samples, const SolverOptions& options = {});

}  // namespace handeye
