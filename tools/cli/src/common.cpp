#include "common.h"

#include <sstream>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "handeye/io/camera_files.h"
#include "handeye/io/error.h"
#include "handeye/io/plausibility.h"
#include "handeye/io/text_scan.h"

namespace handeye::cli {
namespace fs = std::filesystem;

namespace {

// A flag's value for a message: at most 60 characters.
std::string Shown(const std::string& text) {
  return text.size() <= 60 ? text : text.substr(0, 60) + "... (" + std::to_string(text.size()) + " characters)";
}

}  // namespace

void ParseBoardFlag(const std::string& text, int* cols, int* rows) {
  long c = 0, r = 0;
  if (!io::ScanBoardSize(text, &c, &r))
    throw InputError("--board must be COLSxROWS inner corners, e.g. 9x6; got '" + Shown(text) + "'");
  // OpenCV's chessboard detectors need more than 2 corners per side; more than io::kMaxBoardSide is
  // no printed board.
  if (c < 3 || r < 3 || c > io::kMaxBoardSide || r > io::kMaxBoardSide)
    throw InputError("--board needs 3 to " + std::to_string(io::kMaxBoardSide) + " inner corners per side; got '" + Shown(text) + "'");
  *cols = static_cast<int>(c);
  *rows = static_cast<int>(r);
}

double ParseLengthFlag(const std::string& text, const std::string& flag) {
  double value = 0.0;
  std::string unit;
  // A length has no sign: "-3" is refused as a malformed length, as "3-" is.
  const std::size_t first = text.find_first_not_of(" \t");
  const bool signed_value = first != std::string::npos && (text[first] == '-' || text[first] == '+');
  if (signed_value || !io::ScanLength(text, {"m", "mm"}, true, &value, &unit))
    throw InputError(flag + " must be a length such as 0.0262 (metres) or 26.2mm; got '" + Shown(text) + "'");
  if (unit == "mm") value /= 1000.0;
  if (!(std::isfinite(value) && value > 0.0))
    throw InputError(flag + " must be positive; got '" + Shown(text) + "'");
  return value;
}

Setup ParseSetupFlag(const std::string& text) {
  const auto setup = ParseSetup(text);
  if (!setup) throw InputError("--setup must be eye-in-hand or eye-to-hand; got '" + text + "'");
  return *setup;
}

TargetSpec ParseTargetFlag(const std::string& text, const std::string& flag) {
  TargetSpec t;
  std::string why;
  if (!ParseTargetSpec(text, &t, &why)) throw InputError(flag + ": " + why);
  return t;
}

io::LoadOptions DatasetFlags::ToLoadOptions() const {
  io::LoadOptions o;
  if (!target.empty()) {
    if (!board.empty() || !square.empty())
      throw InputError("--target describes the whole target: give it or --board/--square, not both (--target " + target + ")");
    o.target = ParseTargetFlag(target);
  }
  if (!board.empty()) {
    int c = 0, r = 0;
    ParseBoardFlag(board, &c, &r);
    o.board_cols = c;
    o.board_rows = r;
  }
  if (!square.empty()) o.square_m = ParseLengthFlag(square, "--square");
  if (!setup.empty()) o.setup = ParseSetupFlag(setup);
  return o;
}

void DatasetFlags::Register(CLI::App* sub) {
  sub->add_option("--setup", setup, "eye-in-hand | eye-to-hand (default: dataset.yaml, else eye-in-hand)");
  sub->add_option("--board", board, "Chessboard inner corners COLSxROWS, e.g. 9x6");
  sub->add_option("--square", square, "Chessboard square size, metres (0.0262) or with unit (26.2mm)");
  sub->add_option("--target", target,
                  "Any target in one line, instead of --board/--square: chessboard:9x6:0.025, circles:7x5:0.03, "
                  "circles-asym:4x11:0.02[:light-on-dark], charuco:DICT_5X5_100:8x11:0.03:0.022, apriltag:tag36h11:0.05, "
                  "apriltag:tag36h11:6x6:0.04:0.012 (docs/DETECTION.md)");
}

void PointNoiseFlags::Register(CLI::App* sub) {
  sub->add_option("--depth-sigma-1m", depth_sigma_at_1m_m,
                  "Fixed-point methods: depth noise sigma at 1 m [m], grows with range squared (default 0.01)");
  sub->add_option("--pixel-sigma", pixel_sigma_px, "Fixed-point methods: corner pixel noise sigma [px] (default 0.3)");
  sub->add_option("--focal-px", focal_px,
                  "Fixed-point methods: focal length [px] of the depth deprojection (default: the dataset's fx, else 650)");
  sub->add_flag("--fixed-noise-levels", fixed_noise_levels,
                "closed-loop: weight with the noise levels as given; by default they are fitted to the residuals "
                "when a likelihood-ratio test rejects their proportions (docs/METHOD_YANG2025.md section 11)");
}

void PointNoiseFlags::Apply(const std::optional<CameraIntrinsics>& camera, SolverOptions* options) const {
  auto check = [](double v, const char* flag) {
    if (!(std::isfinite(v) && v >= 0.0) && v != -1.0)
      throw InputError(std::string(flag) + " must be a non-negative number");
  };
  check(depth_sigma_at_1m_m, "--depth-sigma-1m");
  check(pixel_sigma_px, "--pixel-sigma");
  check(focal_px, "--focal-px");
  if (focal_px == 0.0) throw InputError("--focal-px must be positive");
  if (depth_sigma_at_1m_m >= 0.0) options->fixed_point->depth_sigma_at_1m_m = depth_sigma_at_1m_m;
  if (pixel_sigma_px >= 0.0) options->fixed_point->pixel_sigma_px = pixel_sigma_px;
  if (focal_px > 0.0) options->fixed_point->focal_px = focal_px;
  else if (camera && camera->fx_px > 0.0) options->fixed_point->focal_px = camera->fx_px;
  if (fixed_noise_levels) options->fixed_point->estimate_noise_model = false;
}

void ReprojectionFlags::Register(CLI::App* sub) {
  options = {
      sub->add_option("--loss", loss, "reprojection: robust loss none | huber | cauchy (default none: maximum likelihood)"),
      sub->add_option("--loss-scale", loss_scale_px, "reprojection: scale of the robust loss, pixels (default 1)"),
      sub->add_flag("--refine-intrinsics", refine_intrinsics, "reprojection: also refine fx, fy, cx, cy, k1, k2"),
      sub->add_flag("--exact-robot-poses", exact_robot_poses,
                    "reprojection: take the robot poses as exact (pixel noise only; default: robot pose noise estimated)")};
  robot_options = {
      sub->add_option("--robot-noise-model", robot_noise_model,
                      "reprojection: covariance of the robot's pose error: isotropic (one rotation and one translation "
                      "level) | per-axis (one level per axis) | full-covariance (6x6, correlations included); default isotropic"),
      sub->add_option("--robot-noise-frame", robot_noise_frame,
                      "reprojection: frame of the robot pose correction: hand (about the flange) | world (about the base "
                      "origin); default hand"),
      sub->add_option("--robot-rotation-sigma-deg", robot_rotation_sigma_deg,
                      "reprojection: known robot rotation accuracy, 1-sigma per axis, degrees (default 0: estimated from "
                      "the data; isotropic and per-axis models)"),
      sub->add_option("--robot-translation-sigma-mm", robot_translation_sigma_mm,
                      "reprojection: known robot translation accuracy, 1-sigma per axis, millimetres (default 0: "
                      "estimated from the data; isotropic and per-axis models)"),
      sub->add_option("--settle-fraction", settle_fraction,
                      "reprojection: stop the noise refits once X moves by less than this fraction of its 1-sigma "
                      "(default 0.01; 0: refit until the noise levels converge)")};
  options.insert(options.end(), robot_options.begin(), robot_options.end());
}

namespace {

// The names of the given flags among `list`, comma-separated.
std::string GivenNames(const std::vector<CLI::Option*>& list) {
  std::string names;
  for (const CLI::Option* o : list)
    if (o->count() > 0) names += (names.empty() ? "" : ", ") + o->get_name();
  return names;
}

}  // namespace

std::string ReprojectionFlags::GivenText() const {
  std::string text;
  for (const CLI::Option* o : options) {
    if (o->count() == 0) continue;
    text += " " + o->get_name();
    if (o->get_type_size_max() > 0 && !o->results().empty()) text += " " + o->results().back();
  }
  return text;
}

ReprojectionOptions ReprojectionFlags::Apply(const std::string& method_flag,
                                             const std::vector<const MethodInfo*>& methods) const {
  const std::string given = GivenNames(options);
  const bool any_reprojection = std::any_of(methods.begin(), methods.end(), [](const MethodInfo* m) {
    return m->input == MethodInput::kCorners;
  });
  if (!given.empty() && !any_reprojection)
    throw InputError(given + ": appl" + (given.find(',') == std::string::npos ? "ies" : "y") +
                     " only to the reprojection method, and " + method_flag + " selects none (add reprojection to " +
                     method_flag.substr(0, method_flag.find(' ')) + ")");
  const std::string robot_given = GivenNames(robot_options);
  if (exact_robot_poses && !robot_given.empty())
    throw InputError(robot_given + ": the robot pose noise model is off with --exact-robot-poses (give one or the other)");
  ReprojectionOptions o;
  if (!ParseRobustLoss(loss, &o.loss)) throw InputError("--loss " + loss + ": expected none, huber or cauchy");
  const auto check_value = [](const std::string& flag, double v, const std::string& what) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << flag << " " << v << ": must be a finite number >= 0 (" << what << ")";
      throw InputError(os.str());
    }
  };
  if (!(loss_scale_px > 0.0) || !std::isfinite(loss_scale_px)) {
    std::ostringstream os;
    os << "--loss-scale " << loss_scale_px << ": must be a finite number of pixels > 0";
    throw InputError(os.str());
  }
  o.loss_scale_px = loss_scale_px;
  o.refine_intrinsics = refine_intrinsics;
  o.robot_noise = !exact_robot_poses;
  // The names are the library's ToString, so the flag and result.json spell them alike.
  bool model_ok = false, frame_ok = false;
  for (RobotNoiseModel m : {RobotNoiseModel::kIsotropic, RobotNoiseModel::kPerAxis, RobotNoiseModel::kFullCovariance}) {
    if (robot_noise_model != ToString(m)) continue;
    o.robot_noise_model = m;
    model_ok = true;
  }
  if (!model_ok)
    throw InputError("--robot-noise-model " + robot_noise_model + ": expected isotropic, per-axis or full-covariance");
  for (RobotNoiseFrame f : {RobotNoiseFrame::kHand, RobotNoiseFrame::kWorld}) {
    if (robot_noise_frame != ToString(f)) continue;
    o.robot_noise_frame = f;
    frame_ok = true;
  }
  if (!frame_ok) throw InputError("--robot-noise-frame " + robot_noise_frame + ": expected hand or world");
  check_value("--robot-rotation-sigma-deg", robot_rotation_sigma_deg, "degrees per axis; 0: estimated from the data");
  check_value("--robot-translation-sigma-mm", robot_translation_sigma_mm, "millimetres per axis; 0: estimated from the data");
  check_value("--settle-fraction", settle_fraction, "a fraction of the 1-sigma of X; 0: refit until the noise levels converge");
  if (o.robot_noise_model == RobotNoiseModel::kFullCovariance &&
      (robot_rotation_sigma_deg > 0.0 || robot_translation_sigma_mm > 0.0))
    throw InputError(std::string(robot_rotation_sigma_deg > 0.0 ? "--robot-rotation-sigma-deg" : "--robot-translation-sigma-mm") +
                     ": a known robot noise level needs --robot-noise-model isotropic or per-axis, not full-covariance "
                     "(which estimates its 6x6 covariance from the data)");
  constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
  o.robot_rotation_sigma_rad = robot_rotation_sigma_deg * kRadPerDeg;
  o.robot_translation_sigma_m = robot_translation_sigma_mm / 1000.0;
  o.settle_fraction = settle_fraction;
  std::string why;
  if (!o.IsValid(&why)) throw InputError("reprojection options: " + why);
  return o;
}

bool NeedsTargetPose(const MethodInfo& method) {
  return method.input == MethodInput::kFixedPoints && method.needs_target_poses;
}

std::vector<const MethodInfo*> SelectMethods(const std::string& list) {
  std::vector<const MethodInfo*> methods;
  if (list == "all") {
    // The grid methods need planned motions (pure translations, rotations about flange axes):
    // named explicitly, never part of "all".
    for (const MethodInfo& m : Methods())
      if (!m.needs_plan) methods.push_back(&m);
    return methods;
  }
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const MethodInfo* m = FindMethod(name);
    if (!m) {
      std::string known;
      for (const MethodInfo& k : Methods()) known += " " + k.name;
      throw InputError("unknown method '" + name + "'; known methods:" + known + " (or 'all')");
    }
    methods.push_back(m);
  }
  if (methods.empty()) throw InputError("--method is empty");
  return methods;
}

detection::Detector ParseDetectorFlag(const std::string& name) {
  if (name == "auto") return detection::Detector::kAuto;
  if (name == "classic") return detection::Detector::kClassic;
  if (name == "sb") return detection::Detector::kSectorBased;
  throw InputError("--detector must be auto, classic or sb; got '" + name + "'");
}

CameraIntrinsics LoadIntrinsicsFile(const std::string& path) { return io::ReadCameraFile(path); }

}  // namespace handeye::cli
