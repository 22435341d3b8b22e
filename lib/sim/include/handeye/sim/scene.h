// Synthetic hand-eye scenes with exact ground truth, and a separate noise/outlier model
// (docs/SIMULATION.md). Frames and names: docs/FRAMES.md (x_in_b = b_from_a * x_in_a), metres and
// radians inside, degrees only in option names ending in _deg.
//
// A scene is made in two steps: SynthesizeScene draws the noise-free truth (measured fields equal
// the true ones), AddNoise then fills the measured fields from the true ones. Every function that
// draws takes the generator by reference; nothing here seeds or owns a generator, and nothing prints.
// Invalid options and constraints that cannot be met throw std::runtime_error with a message that
// names the option or the constraint.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::sim {

// Defaults of SceneOptions, exposed so that callers (CLI, docs, tests) can name them.
// 640x480, fx = fy = 600 px, principal point at the image centre, no distortion: close to an Intel
// RealSense D4xx colour stream at 640x480.
CameraIntrinsics DefaultCamera();
// 9x6 inner corners, 25 mm squares: the common printed OpenCV/ViSP chessboard.
BoardSpec DefaultBoard();
// A chessboard in the frame of `target` (target_spec.h) whose inner corners span the target's
// printed pattern (PatternExtent, from its min corner clipped at the origin to its max corner):
// the scene's view constraints then keep the whole target in the image. A chessboard is itself.
BoardSpec EnvelopeBoard(const TargetSpec& target);
// A realistic, deliberately non-trivial mount: t = (0.03, -0.05, 0.04) m,
// R = Rz(90 deg) * Ry(-3 deg) * Rx(5 deg). No axis is aligned and no component is zero, so a solver
// that transposes or mixes up frames cannot pass by accident.
Pose DefaultFlangeFromCam();
// Board lying on the table 0.5 m in front of the robot, printed face up: R = Rz(20 deg) * Rx(180 deg)
// (the target z axis points down into the table, away from a camera above it, as in OpenCV's and
// ViSP's chessboard frame), t = (0.5, 0, 0) m (the first inner corner).
Pose DefaultBaseFromTarget();
// Eye-to-hand: camera fixed 0.9 m above the table, looking down and slightly tilted:
// R = Rz(-90 deg) * Rx(170 deg), t = (0.6, 0.1, 0.9) m.
Pose DefaultBaseFromCam();
// Eye-to-hand: board on the flange, printed face outward (target z = -flange z), its centre about
// 2 cm out along the flange axis: R = Rz(4 deg) * Rx(180 deg), t = (-0.10, 0.05, 0.02) m.
Pose DefaultFlangeFromTarget();

struct SceneOptions {
  // Which transform is the unknown: eye-in-hand (camera on the flange) or eye-to-hand (camera fixed).
  Setup setup = Setup::kEyeInHand;
  // Number of robot stations. 20 is a typical calibration session (ViSP tutorials, seed 000).
  int samples = 20;
  // Camera model used for projection and for the in-image constraint.
  CameraIntrinsics camera = DefaultCamera();
  // Calibration board; its inner corners are the observed points.
  BoardSpec board = DefaultBoard();

  // Eye-in-hand truth: camera mount and fixed board pose.
  Pose flange_from_cam = DefaultFlangeFromCam();
  Pose base_from_target = DefaultBaseFromTarget();
  // Eye-to-hand truth: fixed camera and board mount on the flange.
  Pose base_from_cam = DefaultBaseFromCam();
  Pose flange_from_target = DefaultFlangeFromTarget();

  // Distance from the camera centre to the board centre, metres. 0.3-0.6 m keeps the default board
  // (0.2 x 0.125 m) large in the default image while leaving room for tilt and roll.
  double min_distance_m = 0.3;
  double max_distance_m = 0.6;
  // Angle between the ray from the camera centre to the board centre and the board normal, degrees.
  // Drawn uniformly in [0, max_tilt_deg]. 35 deg gives well-spread rotations while corner detection
  // stays reliable (foreshortening below about 20 %).
  double max_tilt_deg = 35.0;
  // Rotation of the camera about its optical axis, relative to the board x axis, degrees; drawn
  // uniformly in [-max_roll_deg, max_roll_deg]. 180 deg: any roll, the strongest rotation spread.
  double max_roll_deg = 180.0;
  // The optical axis passes through a point of the board plane whose offset from the board centre is
  // uniform in [-max_aim_offset_m, max_aim_offset_m] along each board axis, metres. 0.03 m moves the
  // board around the image instead of always centring it, as a human operator would.
  double max_aim_offset_m = 0.03;
  // Every corner must project inside [border_px, width_px - 1 - border_px] x
  // [border_px, height_px - 1 - border_px] (pixel centres at integers). 10 px leaves room for the
  // corner detector's search window.
  double border_px = 10.0;
  // Rejection sampling: draws tried per sample before giving up with std::runtime_error. 10000 is
  // far more than a feasible scene needs (typically under 10) and still fails fast (milliseconds).
  int max_attempts_per_sample = 10000;
};

struct NoiseOptions {
  // iid Gaussian added to each corner coordinate (u and v), pixels.
  double pixel_sigma_px = 0.0;
  // Pose-level noise on the measured cam_from_target, for solver tests that skip PnP:
  // R = R_true * Exp(w), w ~ N(0, sigma^2 I3) (radians, per axis), t = t_true + n, n ~ N(0, sigma^2 I3)
  // (camera frame, metres).
  double target_rotation_sigma_deg = 0.0;
  double target_translation_sigma_m = 0.0;
  // Noise on the measured base_from_flange (robot repeatability), same model: R = R_true * Exp(w)
  // (w in the flange frame), t = t_true + n (base frame).
  double robot_rotation_sigma_deg = 0.0;
  double robot_translation_sigma_m = 0.0;
  // Number of samples, chosen uniformly without replacement, whose measured cam_from_target and
  // corners get a gross error. Must be in [0, samples].
  int outlier_count = 0;
  // Magnitude of that error: rotation by exactly outlier_rotation_deg about a uniformly random axis
  // (right-multiplied), translation by exactly outlier_translation_m in a uniformly random direction
  // (camera frame). The outlier's corners are the projection of the board under the erroneous pose.
  double outlier_rotation_deg = 5.0;
  double outlier_translation_m = 0.02;
};

struct SimSample {
  std::string id;  // "1", "2", ... (1-based, like ViSP file names)
  Pose base_from_flange_true = Pose::Identity();  // true robot pose
  Pose base_from_flange = Pose::Identity();       // measured robot pose (with robot noise)
  Pose cam_from_target_true = Pose::Identity();   // true target pose in the camera
  Pose cam_from_target = Pose::Identity();        // measured: pose-level noise and outlier error
  // Projections of BoardSpec::CornersInTarget() (same order), noise-free and measured.
  std::vector<Eigen::Vector2d> corners_px_true;
  std::vector<Eigen::Vector2d> corners_px;
  bool outlier = false;  // true when AddNoise gave this sample a gross error
};

struct Scene {
  SceneOptions options;
  NoiseOptions noise;  // what AddNoise last applied (all zero after synthesis)
  std::vector<SimSample> samples;
  // Ground truth. Eye-in-hand: flange_from_cam and base_from_target (base_from_cam and
  // flange_from_target are left at identity: they are not constant). Eye-to-hand: base_from_cam and
  // flange_from_target (the other pair at identity). Same convention as HandEyeResult.
  Pose flange_from_cam = Pose::Identity();
  Pose base_from_target = Pose::Identity();
  Pose base_from_cam = Pose::Identity();
  Pose flange_from_target = Pose::Identity();
};

// The unknown of the setup: flange_from_cam (eye-in-hand) or base_from_cam (eye-to-hand).
Pose HandEyeTruth(const Scene& scene);

// Geometry of one view, as the constraints of SceneOptions define it. Exposed for diagnostics.
struct ViewGeometry {
  double distance_m = 0.0;     // camera centre to board centre
  double tilt_deg = 0.0;       // ray to the board centre vs board normal
  double min_margin_px = 0.0;  // smallest distance of a corner to the image edge (negative: outside)
  bool all_in_front = false;   // every corner has z > 0 in the camera frame
};
ViewGeometry MeasureView(const SceneOptions& options, const Pose& cam_from_target);
// Empty when cam_from_target satisfies every constraint of `options`, otherwise which one failed.
std::string ViewViolation(const SceneOptions& options, const Pose& cam_from_target);

// Throws std::runtime_error naming the first invalid option (bad counts, min > max, non-finite or
// non-rotation poses, invalid board or camera). The synthesizers call it first.
void ValidateSceneOptions(const SceneOptions& options);

// Draws `options.samples` camera/board relative poses that satisfy the distance, tilt, roll,
// aim-offset and in-image constraints (rejection sampling, at most max_attempts_per_sample draws per
// sample; throws std::runtime_error saying which constraint rejected the draws), and derives the
// robot poses from the truth so that, to rounding,
//   eye-in-hand: base_from_flange * flange_from_cam * cam_from_target == base_from_target
//   eye-to-hand: base_from_cam * cam_from_target == base_from_flange * flange_from_target.
// Independent draws of tilt direction and roll give rotations about well-spread axes.
// Measured fields equal the true ones; Scene::noise is all zero.
Scene SynthesizeScene(const SceneOptions& options, std::mt19937_64& rng);

// Fills the measured fields (base_from_flange, cam_from_target, corners_px, outlier) from the true
// ones; never touches the true fields, so calling it twice with the same generator state gives the
// same scene. Draw order: per sample, robot rotation, robot translation, target rotation, target
// translation, then pixel noise; then the outliers. Standard normals are drawn even for a zero sigma,
// so for a fixed generator state the noise scales linearly with sigma and does not depend on the
// outlier options. Throws std::runtime_error on negative/non-finite sigmas or a bad outlier_count.
void AddNoise(const NoiseOptions& noise, std::mt19937_64& rng, Scene* scene);

// Degenerate motions, for solver tests. Every relative robot rotation
// inverse(base_from_flange_i) * base_from_flange_j has its axis along +-axis (flange frame): the
// flange turns about one direction by angles uniform in [-max_tilt_deg, max_tilt_deg] about a line
// through the board centre, at distances drawn as in SynthesizeScene, subject to the same view
// constraints. `axis` need not be normalised; a zero or non-finite axis throws.
Scene SynthesizeSingleAxisScene(const SceneOptions& options, const Eigen::Vector3d& axis,
                                std::mt19937_64& rng);
// Every robot rotation is the same (pure translations of the flange); the board centre moves over
// the field of view and the distance range, subject to the same view constraints.
Scene SynthesizePureTranslationScene(const SceneOptions& options, std::mt19937_64& rng);

}  // namespace handeye::sim
