// Helpers shared by the subcommands: facts from flags, input errors (outputs: output.h).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "handeye/detection/chessboard.h"
#include "handeye/geometry/camera.h"
#include "handeye/geometry/setup.h"
#include "handeye/geometry/target_spec.h"
#include "handeye/io/dataset.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/reprojection_options.h"
#include "output.h"

namespace CLI {
class App;
class Option;
}

namespace handeye::cli {

// Bad input that is not a file problem (bad flag value, too few usable samples, degenerate
// motion): the tool exits 2 with this message.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "9x6" -> (9, 6): 3 to io::kMaxBoardSide per side. Throws InputError.
void ParseBoardFlag(const std::string& text, int* cols, int* rows);
// "0.0262", "0.0262m", "26.2mm" -> metres. Throws InputError.
double ParseLengthFlag(const std::string& text, const std::string& flag);
Setup ParseSetupFlag(const std::string& text);
// --target TEXT (geometry/target_spec.h ParseTargetSpec). Throws InputError naming the flag.
TargetSpec ParseTargetFlag(const std::string& text, const std::string& flag = "--target");
// "auto" | "classic" | "sb" (--detector). Throws InputError.
detection::Detector ParseDetectorFlag(const std::string& name);

// Command-line facts shared by the dataset-reading commands.
struct DatasetFlags {
  std::string dataset;
  std::string board;   // "9x6"
  std::string square;  // "0.0262" or "26.2mm"
  std::string setup;   // eye-in-hand | eye-to-hand
  std::string target;  // "circles-asym:4x11:0.02" (geometry/target_spec.h); not with board/square
  io::LoadOptions ToLoadOptions() const;
  // --setup, --board, --square and --target (--dataset is each command's own: its help says what
  // it reads).
  void Register(CLI::App* sub);
};

// Noise model of the fixed-point methods (SolverOptions::fixed_point) from the command line;
// a flag not given keeps the solver default, except the focal length, which comes from the
// dataset's intrinsics when it has some.
struct PointNoiseFlags {
  double depth_sigma_at_1m_m = -1.0;
  double pixel_sigma_px = -1.0;
  double focal_px = -1.0;
  bool fixed_noise_levels = false;  // closed-loop: no fit of the levels to the residuals
  void Register(CLI::App* sub);
  // Throws InputError for a negative or non-finite value given on the command line.
  void Apply(const std::optional<CameraIntrinsics>& camera, SolverOptions* options) const;
};

// The flags of the reprojection method (ReprojectionOptions; docs/CLI.md, docs/METHOD_REPROJECTION.md),
// one definition for `handeye calibrate` and `handeye compare`. They apply to that method only:
// giving one when the method list selects no reprojection method, or a robot noise flag together
// with --exact-robot-poses, is an input error, as is a bad value. Every message names the flag.
struct ReprojectionFlags {
  std::string loss = "none";
  double loss_scale_px = ReprojectionOptions{}.loss_scale_px;
  bool refine_intrinsics = false;
  bool exact_robot_poses = false;  // ReprojectionOptions::robot_noise off
  std::string robot_noise_model = ToString(ReprojectionOptions{}.robot_noise_model);
  std::string robot_noise_frame = ToString(ReprojectionOptions{}.robot_noise_frame);
  double robot_rotation_sigma_deg = 0.0;    // known 1-sigma per axis; 0: estimated
  double robot_translation_sigma_mm = 0.0;  // known 1-sigma per axis; 0: estimated
  double settle_fraction = ReprojectionOptions{}.settle_fraction;
  std::vector<CLI::Option*> options;        // every flag above, to see which were given
  std::vector<CLI::Option*> robot_options;  // the robot noise flags among them

  void Register(CLI::App* sub);
  // The options of the flags. `method_flag` is the command's method list flag with its value as
  // typed (e.g. "--method park,tsai"), for the message. Throws InputError (the flag named) for a
  // flag without a reprojection method among `methods`, a robot noise flag with
  // --exact-robot-poses, or a bad value.
  ReprojectionOptions Apply(const std::string& method_flag, const std::vector<const MethodInfo*>& methods) const;
  // The reprojection flags given, as typed (" --loss huber --exact-robot-poses"; empty when none):
  // for the command line a report records.
  std::string GivenText() const;
};

// True for a fixed-point method that also needs cam_from_target in every sample (Method A): its
// registry entry says so in `needs`.
bool NeedsTargetPose(const MethodInfo& method);

// "all" or a comma-separated list of registry names, in the order given. Throws InputError for an
// unknown name (listing the known ones) or an empty list.
std::vector<const MethodInfo*> SelectMethods(const std::string& list);

// Loads intrinsics from a camera.xml (ViSP) or .yaml/.yml (OpenCV) file.
CameraIntrinsics LoadIntrinsicsFile(const std::string& path);

}  // namespace handeye::cli
