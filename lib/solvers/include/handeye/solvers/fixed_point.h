// Fixed-point hand-eye methods (seed 000, Yang et al. 2025, "closed-loop fixed-point"
// calibration): every target point id k is fixed in the world frame (eye-in-hand: base), so for
// every sample i
//   p_in_base(k) = base_from_flange_i * flange_from_cam * p_in_cam_i(k)   (seed 000 eq. 1, 4).
// Estimated: flange_from_cam (eye-in-hand) or base_from_cam (eye-to-hand, with flange_from_base_i
// as the robot pose: WorldFromHand). Frames: docs/FRAMES.md. Metres, radians. Derivation, errata
// and measured behaviour: docs/METHOD_YANG2025.md.
//
// Methods (registry names):
//   yang2025     the paper as printed: eq. (10) from consecutive samples, SVD (eq. 11-15),
//                Gram-Schmidt, t0 as solved, Z-score screening with the population sigma
//                (eq. 16-20, |Z| > 3), the 2 mm range criterion, then LM over (q, t) with
//                f_i = T_i X P_C^i - P_m (eq. 21-25); q in the Hamilton convention and
//                normalised inside the model (errata: see the doc).
//   method-b     the paper's Method B: eq. (10) + SVD + Gram-Schmidt + the same LM, no screening.
//   closed-loop  order-free joint linear solve for X and every P_B, projection to SO(3),
//                weighted LM on SO(3) x R^3 x R^(3K) (all point ids at once, noise model of
//                FixedPointOptions), and a leave-one-out chi-square screening (remove the worst,
//                re-admit, iterate).
// Preconditions: CheckPointSamples (run by every Solve* here; failures are returned, not thrown).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/options.h"
#include "handeye/solvers/statistics.h"

namespace handeye {

// ---- Building blocks, exposed for tests and for lib/evaluation (CRB). ----

// Covariance of one measured point in the camera frame under the noise model of FixedPointOptions
// (see types.h), at the measured position p_in_cam (z > 0), square metres.
Eigen::Matrix3d PointCovarianceInCam(const Eigen::Vector3d& p_in_cam,
                                     const FixedPointOptions& options);

// A linear estimate of hand_from_cam: the 9 rotation entries solved as free unknowns (not a
// rotation) and the translation solved with them.
struct LinearFixedPointEstimate {
  SolveStatus status = SolveStatus::kInvalidInput;  // kConverged, or kDegenerate (rank deficient)
  std::string message;
  Eigen::Matrix3d rotation_raw = Eigen::Matrix3d::Zero();   // columns r1 r2 r3 of eq. (7)
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  // t0 of eq. (7)
  double inverse_condition = 0.0;  // smallest / largest singular value of the design matrix
};

// Seed 000 eq. (9)-(10): consecutive differences of the samples in the order given by `indices`
// (for each point id, the consecutive samples that observe it), solved by SVD (eq. 11-15). The
// answer depends on that order as soon as the data are noisy (DESIGN.md section 2).
LinearFixedPointEstimate SolveConsecutiveLinear(const std::vector<FixedPointSample>& samples,
                                                const std::vector<std::size_t>& indices,
                                                Setup setup);
// Order-free variant: X and every P_B(k) jointly, one block row R_i (R p + t) - P_B(k) = -t_i per
// observation, each block scaled by the inverse RMS sigma of the noise model. The P_B are
// eliminated exactly (variable projection: 12 unknowns remain), then SVD; the same X as the full
// joint system.
LinearFixedPointEstimate SolveJointLinear(const std::vector<FixedPointSample>& samples,
                                          const std::vector<std::size_t>& indices,
                                          const SolverOptions& options);

// Seed 000 eq. (16)-(20): per-axis Z-scores with the population sigma (1/n). Zero on an axis with
// zero spread. With k equal values among n, their |Z| is at most sqrt((n - k) / k): two equal
// outliers among 20 can never exceed 3.
std::vector<Eigen::Vector3d> PopulationZScores(const std::vector<Eigen::Vector3d>& values);

// Classical Gram-Schmidt on the columns, as seed 000 prints it. It does not project: a noisy input
// can come out left-handed (det = -1). ProjectToSO3 (geometry) is the nearest rotation.
Eigen::Matrix3d GramSchmidt(const Eigen::Matrix3d& m);

// Quaternion q = (a, b, c, d) = a + b i + c j + d k to matrix, with the quadratic form and no
// normalisation (so |q| != 1 gives |q|^2 times a rotation). Hamilton: the usual formula (Eigen's
// Quaternion::toRotationMatrix for |q| = 1). Eq22: seed 000 eq. (22) as printed, its transpose.
Eigen::Matrix3d RotationFromQuaternionHamilton(const Eigen::Vector4d& q_abcd);
Eigen::Matrix3d RotationFromQuaternionEq22(const Eigen::Vector4d& q_abcd);

// Seed 000 eq. (21)-(25): Levenberg-Marquardt (Eigen unsupported, numeric Jacobian) over
// h = (a, b, c, d, tx, ty, tz), residual f_i = T_i X P_C^i - P_m with P_m the mean of eq. (23)
// (per point id), over the samples `indices`, from `initial` (converted to the Hamilton
// convention).
// normalise_in_model = true (used by yang2025 and method-b): R = R_Hamilton(q / |q|), so the model
// is a rotation for every h and |q| is a free gauge, reset to 1 at the end.
// normalise_in_model = false: R = R_Hamilton(q) as printed (7 free parameters): |q| drifts and the
// answer is not a rotation.
struct QuaternionLmResult {
  Pose hand_from_cam = Pose::Identity();  // built from q/|q| (always a rotation)
  Eigen::Matrix3d rotation_model = Eigen::Matrix3d::Identity();  // the model's matrix at the end
  // Final parameters (normalised when the model normalises).
  Eigen::Vector4d q_abcd = Eigen::Vector4d(1, 0, 0, 0);
  double q_norm_before_reset = 1.0;  // |q| the LM ended with
  int iterations = 0;
  SolveStatus status = SolveStatus::kConverged;  // kConverged or kMaxIterations
  double cost = 0.0;                             // eq. (25) at the end, m^2
};
QuaternionLmResult RefineQuaternionLm(const std::vector<FixedPointSample>& samples,
                                      const std::vector<std::size_t>& indices, const Pose& initial,
                                      bool normalise_in_model, const SolverOptions& options);

// ---- Methods (one entry point each; the registry lists them). ----
HandEyeResult SolveYang2025(const std::vector<FixedPointSample>& samples,
                            const SolverOptions& options = {});
HandEyeResult SolveMethodB(const std::vector<FixedPointSample>& samples,
                           const SolverOptions& options = {});
HandEyeResult SolveClosedLoop(const std::vector<FixedPointSample>& samples,
                              const SolverOptions& options = {});

}  // namespace handeye
