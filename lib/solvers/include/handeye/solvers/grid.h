// Seed 002 (Jia et al., "space grid" translation/rotation method), eye-in-hand only. Derivation,
// errata of the paper and how each is resolved: docs/METHOD_JIA2024.md. Frames: docs/FRAMES.md.
//
// What is observed: the target origin in the camera, p_i = translation of cam_from_target_i (the
// paper's "position of the calibration object in the camera frame"); the target's rotation is not
// used by the method (only by the common residual of FinishResult).
//
// Rotation cam_R_flange (= flange_from_cam rotation transposed):
//   - pure translations of the flange by d (flange frame, known from the robot poses) move the
//     target by dp = -cam_R_flange * d (the sign the paper's eq. 1-4 miss: as printed they give a
//     reflection, det = -1);
//   - kDirections: eq. (1)-(4) with the sign corrected: t_k = normalise(sum over translation pairs
//     along flange axis k of -sign(d_k) dp), [t_X t_Y t_Z] projected to SO(3) by SVD (a missing
//     axis is the cross product of the other two);
//   - kRegistration: eq. (5)-(6), Kabsch / Eigen::umeyama (no scaling) between the planned grid
//     offsets q = -d (negated, the same sign) and the observed positions, each translation group
//     centred on its own (a shared rotation, one translation per group).
// Position, the flange origin c in the camera (cam_from_flange translation):
//   - every rotation pair (reference r, sample j) of a rotation group, relative motion
//     D = flange_r_from_flange_j = [R, t]; the target position is corrected to what a rotation
//     about the flange origin would show, p_j' = p_j + cam_R_flange R^T t (t = 0 for the paper's
//     rotations through the flange origin, so nothing changes there);
//   - p_j' = c + M (p_r - c) with M the rotation by -beta about the camera-frame axis
//     u = cam_R_flange a (a, beta: axis and angle of R);
//   - kTwoPoint: eq. (13)-(17): centre o = (p_r + p_j')/2 - cot(beta/2)/2 u x (p_j' - p_r), right
//     only with the sign-corrected axis u;
//   - kCircle: eq. (7)-(10) corrected: samples of a group rotating about one axis (>= 3 points),
//     plane by SVD, circle by an algebraic (Kasa) fit in the plane (the printed 7-unknown design
//     matrix has rank <= 4 and cannot be solved);
//   - each centre o with its axis u is a line through c; c is the least-squares closest point of
//     all lines (replaces the garbled eq. 11).
// Compensation, eq. (18)-(19), optional: the robot turns about the camera centre of a first
// estimate (c_plan, recovered from the compensation poses as their common fixed point); the
// camera positions in the target frame P_i lie on a sphere about the rotation centre P, and
// P_i - P = target_R_flange_i (t_true - c_plan). kSphere fits the sphere (the paper); kLinear
// solves P_i = P + target_R_flange_i delta for (P, delta) by linear least squares (ours: uses the
// directions, well conditioned for a small delta). The sphere fit is ill-conditioned when
// |delta| is small against the noise of P_i; GridCompensationReport says what happened.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/grid_types.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/types.h"

namespace handeye {

enum class GridRotationFrom { kDirections, kRegistration };
enum class GridPositionFrom { kCircle, kTwoPoint };
enum class GridCompensation { kNone, kSphere, kLinear };
const char* ToString(GridRotationFrom v);
const char* ToString(GridPositionFrom v);
const char* ToString(GridCompensation v);

struct GridOptions {
  GridRotationFrom rotation = GridRotationFrom::kRegistration;
  GridPositionFrom position = GridPositionFrom::kTwoPoint;
  GridCompensation compensation = GridCompensation::kNone;
  // Recognition from robot poses (no labels): two poses whose relative rotation is below this are
  // one translation group. 0.05 deg is far above the rounding of a pose file (1e-6 rad) and far
  // below any rotation of the plan (beta is degrees).
  double max_translation_rotation_deg = 0.05;
  // Two poses whose flange origins are closer than this (metres, base frame) are one rotation
  // group. 0.1 mm: above a robot controller's rounding, below the 1-mm grid steps of any plan.
  double max_origin_motion_m = 1e-4;
  // A translation shorter than this carries no direction (metres).
  double min_translation_m = 1e-3;
  // A rotation pair below this angle is not used (cot(beta/2) grows as 2/beta).
  double min_rotation_deg = 2.0;
  // kDirections: a translation counts as along flange axis k when within this angle of it;
  // kCircle: rotation axes within this angle are one circle.
  double axis_tolerance_deg = 2.0;
  // The rotation axes (lines) must span at least this angle, else the flange origin along the
  // common axis is unobservable.
  double min_axis_angle_deg = 10.0;
  // Compensation poses: their common fixed point must fit within this (metres), else they are not
  // rotations about one point.
  double max_compensation_fixed_point_m = 1e-4;
  bool IsValid(std::string* why) const;
};

// Which samples the solver used for what (indices into the input).
struct GridSegments {
  std::string source;  // "plan labels" | "recognised from robot poses"
  std::vector<std::vector<std::size_t>> translation_groups;
  std::vector<std::vector<std::size_t>> rotation_groups;
  std::vector<std::size_t> compensation;
};

struct GridCompensationReport {
  bool attempted = false;  // compensation requested and samples present
  bool applied = false;    // the compensated translation is the answer
  std::string note;        // why not applied, or what it did
  Eigen::Vector3d planned_centre_in_flange = Eigen::Vector3d::Zero();  // c_plan
  Eigen::Vector3d delta_m = Eigen::Vector3d::Zero();                   // t_true - c_plan, estimated
  double sphere_radius_m = 0.0;
  double fit_rms_m = 0.0;  // residual of the sphere / linear fit over the compensation samples
  // Condition number of the fit's design matrix (large: ill-conditioned).
  double condition = 0.0;
  // Ground-truth-free check: mean distance of the per-sample target positions in the base frame
  // to their mean, over all samples, before and after compensation (metres).
  double spread_before_m = 0.0;
  double spread_after_m = 0.0;
  Eigen::Vector3d translation_before_m = Eigen::Vector3d::Zero();  // flange_from_cam t, uncompensated
};

struct GridReport {
  GridSegments segments;
  int translation_pairs = 0;  // pairs used for the rotation
  int rotation_pairs = 0;     // (reference, sample) pairs used for the position
  int axis_lines = 0;         // lines in the closest-point solve
  Eigen::Matrix3d cam_r_flange = Eigen::Matrix3d::Identity();
  Eigen::Vector3d flange_origin_in_cam = Eigen::Vector3d::Zero();
  double line_rms_m = 0.0;  // RMS distance of the axis lines to the closest point
  GridCompensationReport compensation;
};

// Segments from the robot poses alone: translation groups (relative rotation below
// max_translation_rotation_deg), rotation groups (flange origin fixed within max_origin_motion_m,
// distinct orientations), and the compensation group (the samples in neither, when at least four
// of them share a fixed point in the flange frame other than the origin). Samples are taken in id
// order (numeric ids by value), so the segments and their references do not depend on the order
// of the input.
GridSegments RecogniseGridSegments(const std::vector<PoseSample>& samples, const GridOptions& grid);

// The method. `labels` (by id) come from the plan; when empty the segments are recognised from the
// robot poses. Bad input (eye-to-hand, too few / collinear translations, no rotation pairs,
// parallel rotation axes, labels naming unknown ids, missing compensation samples) returns
// kInvalidInput or kDegenerate with a message that says what is missing. `report` may be null.
HandEyeResult SolveGrid(const std::vector<PoseSample>& samples, const GridOptions& grid,
                        const SolverOptions& options, const std::vector<GridLabel>& labels = {},
                        GridReport* report = nullptr);

// Registry entry of one variant (segments recognised from the robot poses; `handeye calibrate`
// has no plan file): docs/METHOD_JIA2024.md lists the names.
MethodInfo GridMethodInfo(const std::string& name, GridRotationFrom rotation,
                          GridPositionFrom position, GridCompensation compensation);

// Building blocks, exposed for the errata tests (docs/METHOD_JIA2024.md).
// Eq. (17) with the sign-corrected axis: centre of the circle through p1 and p2 = Rot(axis, -beta)
// about it, axis unit.
Eigen::Vector3d TwoPointCentre(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                               const Eigen::Vector3d& axis, double beta_rad);
// Plane (SVD) + algebraic circle fit in the plane; false when fewer than 3 points or collinear.
bool FitCircle3d(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* centre,
                 Eigen::Vector3d* normal, double* radius);
// Least-squares closest point of lines (point o_k, unit direction u_k); false when the directions
// are parallel (smallest eigenvalue of sum(I - u u^T) below 1e-12).
bool ClosestPointOfLines(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<Eigen::Vector3d>& directions, Eigen::Vector3d* closest);
// Algebraic sphere fit |P_i - P|^2 = r^2 (eq. 18); false with fewer than 4 or coplanar points.
bool FitSphere(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* centre, double* radius,
               double* condition);

}  // namespace handeye
