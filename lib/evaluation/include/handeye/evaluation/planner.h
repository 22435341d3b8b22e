// Which poses to record next (docs/PLANNING.md): from the samples recorded so far and
// a calibration with its uncertainty, the N robot poses that most reduce the expected error of
// the hand-eye transform, among poses the robot has shown it can reach and that keep the target in
// view. The expected error is the method's own: its information matrix (reprojection: every
// corner's pixel, robot pose noise eliminated per station; fixed points: every point with the
// point noise model, the points eliminated), evaluated at the estimate with the noise levels the
// method estimated from the data. Poses are chosen greedily by D- or A-optimal design, each
// candidate scored by a low-rank (Woodbury) update of the current covariance.
//
// Frames (docs/FRAMES.md): poses are base_from_flange; X = hand_from_cam (eye-in-hand:
// flange_from_cam; eye-to-hand: base_from_cam); the world is the base (eye-in-hand) or the flange
// (eye-to-hand); points are in the world frame. Metres and radians.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/corner_types.h"
#include "handeye/geometry/fixed_point_types.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/solvers/types.h"

namespace handeye::evaluation {

// The error model the planner optimises: one of the two families that report an uncertainty.
struct PlanModel {
  enum class Kind { kReprojection, kFixedPoints };
  Kind kind = Kind::kReprojection;
  Setup setup = Setup::kEyeInHand;
  Pose hand_from_cam = Pose::Identity();     // the estimate X
  // kReprojection: the target mount W (world_from_target), the intrinsics and the model points
  // (target frame), the pixel sigma per coordinate, and the robot's pose error per axis (0: exact
  // robot poses) in the frame the method models it (hand: T * D, world: D * T).
  Pose world_from_target = Pose::Identity();
  CameraIntrinsics camera;
  std::vector<Eigen::Vector3d> points_in_target;
  double pixel_sigma_px = 0.0;
  double robot_rotation_sigma_rad = 0.0;
  double robot_translation_sigma_m = 0.0;
  RobotNoiseFrame robot_noise_frame = RobotNoiseFrame::kHand;
  // kFixedPoints: the estimated points (world frame) by id and the point noise model
  // (FixedPointOptions: depth and pixel sigma, focal length, floor), times `noise_scale` (the
  // sigma of the residuals in units of that model).
  std::vector<std::pair<int, Eigen::Vector3d>> points_in_world;
  FixedPointOptions point_noise;
  double noise_scale = 1.0;
  std::string method;       // the method whose estimate and noise levels these are
  std::string Describe() const;
};

// One recorded station as the model sees it: the robot pose and, for fixed points, the ids the
// sample saw (empty: every point of the model).
struct PlanStation {
  Pose base_from_flange = Pose::Identity();
  std::vector<int> point_ids;
};

// An axis-aligned box of flange positions in the base frame, metres.
struct PositionBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

struct PlanOptions {
  int next = 3;  // poses to propose
  enum class Criterion { kD, kA, kRandom };
  // A: minimise trace(Sigma_rot) / s_r^2 + trace(Sigma_t) / s_t^2, with (s_r, s_t) the tolerance
  // when given, else the current 1-sigma: the sum of the relative variances. D: maximise the
  // determinant of the information of X (minimise the volume of its confidence ellipsoid). Random:
  // candidates drawn uniformly from the same checked pool (the baseline the design is measured
  // against). `handeye plan` uses D without a tolerance (it needs no weighting of rotation
  // against translation, and in the Monte Carlo of docs/PLANNING.md it is at most 0.75x of random
  // on every figure) and A with one (which weighs the two errors as the user does).
  Criterion criterion = Criterion::kA;
  // Candidate poses kept after the workspace and view checks, and the draws tried to find them.
  int candidates = 2000;
  int max_draws = 400000;
  // After each greedy choice, this many poses near the chosen one (the camera turned about the
  // target's centroid and rolled, the flange moved; plan_space.h NearbyPose), with the step
  // shrinking from `refine_angle_deg` / a tenth of the target's size; a nearby pose that passes
  // the workspace and view checks and scores better replaces the choice. 0: the pool only. The
  // random criterion is never refined (it is the pool's baseline).
  int refine = 150;
  double refine_angle_deg = 10.0;
  // Flange positions: inside the convex hull of the recorded ones, or inside this box.
  std::optional<PositionBox> box;
  // Every target point must project this far inside the image (when the intrinsics are known).
  double border_px = 10.0;
  // With a tolerance, the greedy goes on (up to max_poses_for_tolerance) until both 1-sigmas are
  // within it, and PlanResult::poses_to_meet_tolerance says how many it took.
  std::optional<double> tolerance_rotation_deg;
  std::optional<double> tolerance_translation_m;
  int max_poses_for_tolerance = 60;
  std::uint64_t seed = 1;
  bool IsValid(std::string* why) const;
};

const char* ToString(PlanOptions::Criterion criterion);  // "d-optimal", "a-optimal", "random"
bool ParseCriterion(const std::string& name, PlanOptions::Criterion* criterion);  // "d", "a", "random"

// The 1-sigma of X (sqrt of the traces of the rotation and translation blocks of its covariance),
// as MountUncertainty reports it.
struct PlanSigma {
  bool observable = false;  // false: the information of X is singular (sigmas unset)
  double rotation_deg = 0.0;
  double translation_m = 0.0;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

struct PlannedPose {
  Pose base_from_flange = Pose::Identity();
  PlanSigma after;             // predicted 1-sigma with this pose and every one before it added
  double distance_m = 0.0;     // camera centre to the target's centroid
  double tilt_deg = 0.0;       // angle between the target normal and the ray to its centroid
  double min_margin_px = 0.0;  // smallest distance of a target point to the image border
};

struct PlanResult {
  PlanSigma now;  // the model at the recorded stations
  // Greedy order: options.next poses, or as many as the tolerance needs when that is more.
  std::vector<PlannedPose> poses;
  // With a tolerance: the number of greedy poses after which both 1-sigmas are within it (0: the
  // recorded data already meet it); unset when max_poses_for_tolerance were not enough.
  std::optional<int> poses_to_meet_tolerance;
  std::vector<PlanSigma> tolerance_path;  // the 1-sigma after each of those greedy poses
  int candidates = 0;     // candidate poses that passed the workspace and view checks
  int draws = 0;          // poses drawn to find them
  std::string workspace;  // how the workspace was defined (hull / box, orientation range)
  std::string view;       // what "in view" required (image, distances, tilt)
};

// The plan. `recorded` are the stations the model's information comes from (the samples the
// method used); `reachable` are every robot pose the recording holds (the workspace: all of them
// were reached, with or without a usable image). Throws std::invalid_argument for invalid options
// or a model without points, and std::runtime_error when no candidate passes the checks (the
// message says which check rejected the draws).
PlanResult PlanNextPoses(const PlanModel& model, const std::vector<PlanStation>& recorded,
                         const std::vector<Pose>& reachable, const PlanOptions& options);

// The model's 1-sigma of X at `stations` alone (no planning): what the recording predicts.
PlanSigma PredictedSigma(const PlanModel& model, const std::vector<PlanStation>& stations);

// The model of a usable `reprojection` result on the corner data it was computed from: its
// estimate, the intrinsics and model points, and the noise levels it estimated (pixel sigma; the
// robot's per-axis levels when it modelled the robot's pose error, in its frame). `stations`
// receives the samples it used. std::invalid_argument when the result is not usable or carries
// no uncertainty.
PlanModel ReprojectionPlanModel(const HandEyeResult& result, const CornerDataset& data,
                                const ReprojectionOptions& options, std::vector<PlanStation>* stations);

// The model of a usable fixed-point result (yang2025, method-b, closed-loop) on its samples: its
// estimate, every point id's position (the mean of its predictions over the samples used) and the
// point noise model of `options` (closed-loop's fitted levels, or equal weights, when it chose
// them), scaled so that the model's 1-sigma at the samples used equals the method's reported one
// (geometric mean of the rotation and translation ratios: the per-point model leaves out the error
// a sample's points share, which the method's 1-sigma includes). `camera`: the intrinsics, when
// known, for the view check. std::invalid_argument when not usable.
PlanModel FixedPointPlanModel(const HandEyeResult& result, const std::vector<FixedPointSample>& samples,
                              const SolverOptions& options, const std::optional<CameraIntrinsics>& camera,
                              std::vector<PlanStation>* stations);

}  // namespace handeye::evaluation
