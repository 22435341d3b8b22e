#include "handeye/solvers/registry.h"

#include "handeye/solvers/baselines.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/grid.h"
#include "handeye/solvers/linear.h"
#include "handeye/solvers/reprojection.h"
#include "handeye/solvers/method_a.h"
#include "handeye/solvers/robot_world.h"

namespace handeye {
namespace {

constexpr const char* kPointInput =
    "robot poses + fixed-point observations (3D points in the camera frame, with point ids)";

MethodInfo FixedPoint(const char* name, const char* description, const char* needs,
                      const char* notes,
                      HandEyeResult (*solve)(const std::vector<FixedPointSample>&,
                                             const SolverOptions&),
                      bool needs_target_poses = false) {
  return {name, description, needs, notes, MethodInput::kFixedPoints, needs_target_poses, nullptr,
          [solve](const std::vector<FixedPointSample>& s, const SolverOptions& o) {
            return solve(s, o);
          },
          nullptr};
}

constexpr const char* kPoseInput = "robot poses + target poses (cam_from_target: pose_cPo files or "
                                   "chessboard images with intrinsics)";

MethodInfo OpenCv(const char* name, const char* description, OpenCvMethod method,
                  const char* notes = "") {
  return {name, description, kPoseInput, notes, MethodInput::kTargetPoses, true,
          [method](const std::vector<PoseSample>& s, const SolverOptions& o) {
            return SolveOpenCv(s, method, o);
          },
          nullptr, nullptr};
}

// `method` marked as estimating the target mount (MethodInfo::estimates_target_mount).
MethodInfo WithTargetMount(MethodInfo method) {
  method.estimates_target_mount = true;
  return method;
}

// An OpenCV 4.6 cv::calibrateRobotWorldHandEye entry (AX = ZB, both mounts from OpenCV).
MethodInfo OpenCvRobotWorld(const char* name, const char* description, OpenCvRobotWorldMethod method) {
  return WithTargetMount({name, description, kPoseInput,
                          "every absolute pose once (no pose pairs); both mounts from OpenCV",
                          MethodInput::kTargetPoses, true,
                          [method](const std::vector<PoseSample>& s, const SolverOptions& o) {
                            return SolveOpenCvRobotWorld(s, method, o);
                          },
                          nullptr, nullptr});
}

// `method` declared to depend on the length unit and / or the base frame under noise
// (MethodInfo::depends_on_length_unit, depends_on_base_frame).
MethodInfo Depends(MethodInfo method, bool on_length_unit, bool on_base_frame) {
  method.depends_on_length_unit = on_length_unit;
  method.depends_on_base_frame = on_base_frame;
  return method;
}

// `method` with the line `handeye methods` prints about its uncertainty (MethodInfo::uncertainty).
MethodInfo WithUncertainty(MethodInfo method, const char* uncertainty) {
  method.uncertainty = uncertainty;
  return method;
}

constexpr const char* kPointUncertainty =
    "1-sigma of X and of every P_B: sigma^2 (J^T J)^-1 at the optimum, sigma from the residuals "
    "(docs/METHOD_YANG2025.md section 9)";
constexpr const char* kSharedPointUncertainty =
    "1-sigma of X and of every P_B: H^-1 J^T V J H^-1 at the optimum, V a per-point noise plus an "
    "offset shared by the points of a sample, both from the residuals (docs/METHOD_YANG2025.md "
    "section 9)";

std::vector<MethodInfo> GuardAll(std::vector<MethodInfo> methods) {
  for (MethodInfo& m : methods) m = GuardedMethod(std::move(m));
  return methods;
}

}  // namespace

const std::vector<MethodInfo>& Methods() {
  static const std::vector<MethodInfo> methods = GuardAll({
      OpenCv("opencv-tsai", "Tsai-Lenz 1989 (OpenCV 4.6 cv::calibrateHandEye)", OpenCvMethod::kTsai),
      OpenCv("opencv-park", "Park-Martin 1994, Lie-group least squares (OpenCV)", OpenCvMethod::kPark),
      OpenCv("opencv-horaud", "Horaud-Dornaika 1995, quaternion rotation (OpenCV)",
             OpenCvMethod::kHoraud),
      Depends(OpenCv("opencv-andreff", "Andreff et al. 1999, linear Kronecker formulation (OpenCV)",
                     OpenCvMethod::kAndreff, "weak with few poses: prefer 15 or more"),
              true, false),
      Depends(OpenCv("opencv-daniilidis", "Daniilidis 1999, dual quaternions (OpenCV)",
                     OpenCvMethod::kDaniilidis),
              true, false),
      Depends({"visp", "ViSP 3.5 vpHandEyeCalibration: Tsai + linear translation, refined by VVS",
       kPoseInput, "uses all n(n-1)/2 pose pairs: slow beyond ~100 samples",
       MethodInput::kTargetPoses, true, [](const std::vector<PoseSample>& s, const SolverOptions& o) { return SolveVisp(s, o); },
       nullptr, nullptr}, true, false),
      WithUncertainty(FixedPoint("yang2025",
                 "Yang et al. 2025 fixed point as printed: eq. (10) + SVD + Gram-Schmidt, Z-score "
                 "screening (|Z|>3, 2 mm range), LM over (q, t)",
                 kPointInput,
                 "order-dependent with noise; the Z-score rule cannot remove two equal outliers "
                 "among 20 (docs/METHOD_YANG2025.md)",
                 &SolveYang2025), kSharedPointUncertainty),
      WithUncertainty(FixedPoint("method-b", "Yang et al. 2025 Method B: eq. (10) + SVD + LM, no screening",
                 kPointInput, "no outlier screening; order-dependent with noise", &SolveMethodB), kSharedPointUncertainty),
      FixedPoint("method-a",
                 "Yang et al. 2025 Method A (after Xu et al. 2019): Kronecker least squares of "
                 "AX = XB + LM",
                 "robot poses + fixed-point observations + target poses (cam_from_target in every "
                 "sample)",
                 "no outlier screening; the points are used only for the common residual",
                 &SolveMethodA, /*needs_target_poses=*/true),
      WithUncertainty(FixedPoint("closed-loop",
                 "fixed point, order-free: joint linear solve, SO(3) projection, noise-weighted LM "
                 "on SO(3), leave-one-out chi-square screening; every point id at once",
                 kPointInput,
                 "weights from SolverOptions::fixed_point (depth_sigma_at_1m_m, pixel_sigma_px, "
                 "focal_px); when a likelihood-ratio test rejects their proportions, levels "
                 "fitted to the residuals or equal weights, chosen by an inner 5-fold "
                 "(estimate_noise_model; --fixed-noise-levels: as given); needs 5 samples for "
                 "one point",
                 &SolveClosedLoop), kPointUncertainty),
      GridMethodInfo("grid", GridRotationFrom::kRegistration, GridPositionFrom::kTwoPoint, GridCompensation::kNone),
      GridMethodInfo("grid-directions-circle", GridRotationFrom::kDirections, GridPositionFrom::kCircle, GridCompensation::kNone),
      GridMethodInfo("grid-directions-two-point", GridRotationFrom::kDirections, GridPositionFrom::kTwoPoint, GridCompensation::kNone),
      GridMethodInfo("grid-registration-circle", GridRotationFrom::kRegistration, GridPositionFrom::kCircle, GridCompensation::kNone),
      GridMethodInfo("grid-registration-two-point", GridRotationFrom::kRegistration, GridPositionFrom::kTwoPoint, GridCompensation::kNone),
      GridMethodInfo("grid-sphere", GridRotationFrom::kRegistration, GridPositionFrom::kTwoPoint, GridCompensation::kSphere),
      GridMethodInfo("grid-linear", GridRotationFrom::kRegistration, GridPositionFrom::kTwoPoint, GridCompensation::kLinear),
      {"tsai", "Tsai-Lenz 1989 in Eigen, linear time: motion pairs by --pairs, small rotations skipped",
       kPoseInput, "pairs: all up to 200 samples, else star + consecutive refined over the absolute poses by "
       "the AX = ZB maximum likelihood (SolverOptions::motion_pairs, docs/benchmarks.md)",
       MethodInput::kTargetPoses, true, [](const std::vector<PoseSample>& s, const SolverOptions& o) { return SolveTsai(s, o); },
       nullptr, nullptr},
      {"park", "Park-Martin 1994 in Eigen, linear time: motion pairs by --pairs, small rotations skipped",
       kPoseInput, "pairs: all up to 200 samples, else star + consecutive refined over the absolute poses by "
       "the AX = ZB maximum likelihood (SolverOptions::motion_pairs, docs/benchmarks.md)",
       MethodInput::kTargetPoses, true, [](const std::vector<PoseSample>& s, const SolverOptions& o) { return SolvePark(s, o); },
       nullptr, nullptr},
      Depends(OpenCvRobotWorld("opencv-shah",
                               "Shah 2013 robot-world-hand-eye AX = ZB, Kronecker product (OpenCV "
                               "4.6 cv::calibrateRobotWorldHandEye)",
                               OpenCvRobotWorldMethod::kShah),
              false, true),
      Depends(OpenCvRobotWorld("opencv-li",
                               "Li et al. 2010 robot-world-hand-eye AX = ZB, dual quaternions and "
                               "Kronecker product (OpenCV 4.6 cv::calibrateRobotWorldHandEye)",
                               OpenCvRobotWorldMethod::kLi),
              true, true),
      WithTargetMount(WithUncertainty(
          {"robot-world",
           "ours: AX = ZB over the absolute poses, closed-form Kronecker start, maximum likelihood "
           "on SE(3) x SE(3) with the target-pose noise estimated, O(n)",
           kPoseInput,
           "estimates both mounts (the target mount is the fit's, not the consensus); the robot "
           "poses are taken as exact (docs/METHOD_ROBOT_WORLD.md)",
           MethodInput::kTargetPoses, true,
           [](const std::vector<PoseSample>& s, const SolverOptions& o) { return SolveRobotWorld(s, o); },
           nullptr, nullptr},
          "1-sigma of both mounts: the inverse Fisher information at the optimum, rotation and "
          "translation noise of the target poses estimated from the residuals "
          "(docs/METHOD_ROBOT_WORLD.md)")),
      WithUncertainty({"reprojection",
       "maximum likelihood: camera and target mounts from the reprojection error of every corner, "
       "LM from the best of tsai/park, optional Huber/Cauchy loss, 1-sigma covariance",
       "robot poses + chessboard images (every corner detected) + intrinsics",
       "needs the images: not available from pose_cPo files alone (docs/METHOD_REPROJECTION.md)",
       MethodInput::kCorners, true, nullptr, nullptr,
       [](const CornerDataset& d, const SolverOptions& o) { return SolveReprojection(d, o); }},
       "1-sigma of X: sigma^2 (J^T J)^-1 at the optimum, robot stations eliminated, pixel and robot "
       "noise estimated from the residuals (docs/METHOD_REPROJECTION.md, Uncertainty)"),
  });
  return methods;
}

const MethodInfo* FindMethod(const std::string& name) {
  for (const MethodInfo& m : Methods())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace handeye
