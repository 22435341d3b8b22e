// The planner's candidate poses (internal to lib/evaluation; planner.h, docs/PLANNING.md):
// where the robot has shown it can go (a convex region of flange positions, a range of flange
// orientations) and what "the target in view" means for this recording (every target point in
// front of the camera and inside the image, the distance and tilt the recording shows).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "handeye/evaluation/planner.h"
#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"

namespace handeye::evaluation::plan {

// A convex region of positions: the convex hull of a point set (of any affine dimension: a flat
// set of positions is a polygon, a line of them a segment) or an axis-aligned box.
class PositionRegion {
 public:
  // Positions spread by less than `flat_m` (RMS) along a principal direction are taken as flat in
  // it: the region then has no extent there beyond +-flat_m.
  static PositionRegion Hull(const std::vector<Eigen::Vector3d>& points, double flat_m = 1e-3);
  static PositionRegion Box(const PositionBox& box);
  bool Contains(const Eigen::Vector3d& p) const;
  // Uniform in the region's bounding box (in its principal frame); callers keep what Contains.
  Eigen::Vector3d Draw(std::mt19937_64& rng) const;
  std::string Describe() const;

 private:
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes_ = Eigen::Matrix3d::Identity();  // columns: principal directions
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero(), hi_ = Eigen::Vector3d::Zero();  // extents on the axes
  int dimension_ = 3;
  double flat_m_ = 1e-3;
  // Half-spaces n . y <= d in the principal coordinates y (first `dimension_` coordinates).
  std::vector<std::pair<Eigen::Vector3d, double>> faces_;
  std::string what_;
};

// Flange orientations near the recorded ones: the rotation vector of mean^T R inside the per-axis
// range of the recorded ones (mean: their chordal mean).
class OrientationRange {
 public:
  static OrientationRange Of(const std::vector<Eigen::Matrix3d>& rotations);
  bool Contains(const Eigen::Matrix3d& r) const;
  Eigen::Matrix3d Draw(std::mt19937_64& rng) const;
  std::string Describe() const;

 private:
  Eigen::Matrix3d mean_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero(), hi_ = Eigen::Vector3d::Zero();
};

struct ViewCheck {
  bool ok = false;
  std::string why;             // when !ok: which condition failed
  double distance_m = 0.0;     // camera centre to the target centroid
  double tilt_deg = 0.0;       // target normal against the ray to the centroid (planar targets)
  double min_margin_px = 0.0;  // with intrinsics: the smallest distance of a point to the border
};

// What the recording shows of the target: its points (world frame), and for each recorded camera
// pose the distance, tilt and (without intrinsics) the directions its points were seen in.
class ViewModel {
 public:
  static ViewModel FromRecording(const std::vector<Eigen::Vector3d>& points_in_world,
                                 const std::vector<Pose>& recorded_world_from_cam,
                                 const std::optional<CameraIntrinsics>& camera, double border_px);
  ViewCheck Check(const Pose& world_from_cam) const;
  const Eigen::Vector3d& centroid() const { return centroid_; }
  double extent_m() const { return extent_m_; }
  std::string Describe() const;

 private:
  std::vector<Eigen::Vector3d> points_;
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  double extent_m_ = 0.0;                 // RMS distance of the points to their centroid
  std::optional<Eigen::Vector3d> normal_;  // planar targets: oriented to the recorded cameras' side
  std::optional<CameraIntrinsics> camera_;
  double border_px_ = 0.0;
  double max_tan_x_ = 0.0, max_tan_y_ = 0.0;  // without intrinsics: |x/z|, |y/z| seen
  double min_distance_m_ = 0.0, max_distance_m_ = 0.0, max_tilt_deg_ = 0.0;
};

struct Candidate {
  Pose base_from_flange = Pose::Identity();
  ViewCheck view;
};

struct CandidateDraws {
  std::vector<Candidate> candidates;
  int draws = 0;
  int outside_workspace = 0;
  int out_of_view = 0;
  std::string last_view_problem;
};

// Draws poses (positions in `region`, orientations from `range`, near a recorded orientation, or,
// eye-in-hand, aimed at the target) until `wanted` pass the workspace and view checks or
// `max_draws` were tried.
CandidateDraws DrawCandidates(const PositionRegion& region, const OrientationRange& range,
                              const ViewModel& view, const std::vector<Pose>& reachable,
                              const Pose& hand_from_cam, Setup setup, int wanted, int max_draws,
                              std::mt19937_64& rng);

// The camera pose in the world frame for a robot pose: WorldFromHand(T) * X.
Pose WorldFromCam(const Pose& base_from_flange, const Pose& hand_from_cam, Setup setup);
// The robot pose that puts the camera at `world_from_cam` (the inverse of WorldFromCam).
Pose FlangeForCam(const Pose& world_from_cam, const Pose& hand_from_cam, Setup setup);

// A robot pose near `base_from_flange`, for the local search around a chosen candidate: the camera
// turned about `centre` (the target's centroid) by up to `angle_rad` about a random axis, so that
// the target stays near where it was in the image, rolled about its optical axis by up to
// `angle_rad`, and the flange moved by up to `step_m` per axis. Callers check workspace and view.
Pose NearbyPose(const Pose& base_from_flange, const Pose& hand_from_cam, Setup setup, const Eigen::Vector3d& centre,
                double angle_rad, double step_m, std::mt19937_64& rng);

}  // namespace handeye::evaluation::plan
