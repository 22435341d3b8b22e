// handeye simulate: a synthetic dataset in the ViSP layout, plus dataset.yaml and truth.yaml.
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/detection/target_pose.h"
#include "handeye/io/camera_files.h"
#include "handeye/io/file_util.h"
#include "handeye/io/manifest.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"
#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"

namespace handeye::cli {
namespace {

struct SimulateArgs {
  std::string out;
  std::uint64_t seed = 1;
  int samples = 20;
  std::string setup = "eye-in-hand";
  double noise_px = 0.0;
  double robot_noise_deg = 0.0;
  double robot_noise_mm = 0.0;
  double target_noise_deg = 0.0;
  double target_noise_mm = 0.0;
  int outliers = 0;
  bool force = false;
  // --scenario yang2025 (seed 000's fixed-point experiment) and its own options.
  std::string scenario;
  int test_samples = 20;
  std::string points = "all";
  double depth_noise = 0.005;
  bool noise_px_given = false, outliers_given = false, samples_given = false;
};

// The canonical command that reproduces this dataset (recorded in dataset.yaml and truth.yaml).
std::string CommandLine(const SimulateArgs& a) {
  std::ostringstream os;
  os << "handeye simulate --out " << std::filesystem::path(a.out).filename().string() << " --seed "
     << a.seed << " --samples " << a.samples << " --setup " << a.setup;
  if (a.noise_px > 0) os << " --noise-px " << a.noise_px;
  if (a.robot_noise_deg > 0) os << " --robot-noise-deg " << a.robot_noise_deg;
  if (a.robot_noise_mm > 0) os << " --robot-noise-mm " << a.robot_noise_mm;
  if (a.target_noise_deg > 0) os << " --target-noise-deg " << a.target_noise_deg;
  if (a.target_noise_mm > 0) os << " --target-noise-mm " << a.target_noise_mm;
  if (a.outliers > 0) os << " --outliers " << a.outliers;
  return os.str();
}

std::string PointsText(const FixedPointSample& s) {
  std::string text = "# id X Y Z [m], camera frame (handeye simulate --scenario yang2025)\n";
  for (const PointObservation& p : s.points)
    text += std::to_string(p.point_id) + " " + io::FormatDouble(p.p_in_cam.x()) + " " +
            io::FormatDouble(p.p_in_cam.y()) + " " + io::FormatDouble(p.p_in_cam.z()) + "\n";
  return text;
}

// One point dataset: pose_fPe_<i>.yaml, pose_cPo_<i>.yaml, points_<i>.txt (ids "t3" -> "3").
void WritePointSamples(const std::filesystem::path& dir, const std::vector<FixedPointSample>& samples,
                       const io::Manifest& manifest, const CameraIntrinsics& camera) {
  std::filesystem::create_directories(dir);
  for (const FixedPointSample& s : samples) {
    const std::string id = s.id.front() == 't' ? s.id.substr(1) : s.id;
    io::WriteVispPoseYaml((dir / ("pose_fPe_" + id + ".yaml")).string(), s.base_from_flange);
    if (s.cam_from_target) io::WriteVispPoseYaml((dir / ("pose_cPo_" + id + ".yaml")).string(), *s.cam_from_target);
    io::WriteFileAtomic((dir / ("points_" + id + ".txt")).string(), PointsText(s));
  }
  io::WriteVispCameraXml((dir / "camera.xml").string(), camera);
  io::WriteFileAtomic((dir / "dataset.yaml").string(), io::FormatManifest(manifest));
}

int RunYang2025(const SimulateArgs& args, std::ostream& out) {
  namespace fs = std::filesystem;
  if (!args.setup.empty() && args.setup != "eye-in-hand")
    throw InputError("--scenario yang2025 is eye-in-hand only; got --setup " + args.setup);
  sim::Yang2025Options o;
  if (args.samples_given) o.train_samples = args.samples;
  o.test_samples = args.test_samples;
  if (args.points == "all") o.point_ids = sim::AllCornerIds(o.board);
  else if (args.points == "0" || args.points == "single") o.point_ids = {0};
  else throw InputError("--points must be 'all' (every inner corner) or 'single' (corner 0); got '" + args.points + "'");
  if (args.noise_px_given) o.pixel_sigma_px = args.noise_px;
  if (args.outliers_given) o.outlier_count = args.outliers;
  o.depth_noise_fraction = args.depth_noise;
  sim::Yang2025Scene scene;
  try {
    std::mt19937_64 rng(args.seed);
    scene = sim::SynthesizeYang2025(o, rng);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::ostringstream cmd;
  cmd << "handeye simulate --scenario yang2025 --out " << fs::path(args.out).filename().string() << " --seed "
      << args.seed << " --samples " << o.train_samples << " --test-samples " << o.test_samples << " --points "
      << args.points << " --noise-px " << o.pixel_sigma_px << " --depth-noise " << o.depth_noise_fraction
      << " --outliers " << o.outlier_count;
  io::Manifest manifest;
  manifest.name = fs::path(args.out).filename().string();
  manifest.description = "made by: " + cmd.str();
  manifest.board = o.board;
  manifest.setup = Setup::kEyeInHand;
  manifest.points_scale_to_m = 1.0;
  manifest.camera_file = "camera.xml";
  io::Truth truth;
  truth.setup = Setup::kEyeInHand;
  truth.flange_from_cam = scene.flange_from_cam;
  truth.base_from_target = scene.base_from_target;
  truth.description = manifest.description;
  for (const auto& [id, p] : scene.points_in_base) truth.points_in_base.push_back({id, p});

  StagedDir staged(args.out);
  const fs::path dir(staged.path());
  WritePointSamples(dir, scene.train, manifest, o.camera);
  io::WriteTruthYaml((dir / "truth.yaml").string(), truth);
  if (!scene.test.empty()) {
    io::Manifest test_manifest = manifest;
    test_manifest.name += "/test";
    test_manifest.description = "test samples (never outliers) of: " + cmd.str();
    WritePointSamples(dir / "test", scene.test, test_manifest, o.camera);
    io::WriteTruthYaml((dir / "test" / "truth.yaml").string(), truth);
  }
  std::string outliers;
  for (const std::string& id : scene.outlier_ids) outliers += (outliers.empty() ? "" : ", ") + id;
  staged.Commit();
  out << "wrote " << scene.train.size() << " training samples and " << scene.test.size()
      << " test samples (yang2025, " << o.point_ids.size() << " points each, seed " << args.seed << ") to "
      << args.out << "\n";
  if (!outliers.empty()) out << "outlier samples: " << outliers << "\n";
  return kExitOk;
}

int Run(const SimulateArgs& args, std::ostream& out) {
  namespace fs = std::filesystem;
  if (fs::exists(args.out) && !fs::is_empty(args.out) && !args.force)
    throw InputError("output " + args.out + " exists and is not empty; pass --force to replace it");
  if (args.scenario == "yang2025") return RunYang2025(args, out);
  if (args.scenario == "jia2024")
    return RunSimulateJia2024(args.out, args.seed, args.noise_px_given ? args.noise_px : -1.0, args.force, out);
  if (!args.scenario.empty())
    throw InputError("--scenario must be yang2025 or jia2024 (or absent for the chessboard scene); got '" + args.scenario + "'");
  if (args.samples < 3) throw InputError("--samples must be at least 3; got " + std::to_string(args.samples));
  for (double v : {args.noise_px, args.robot_noise_deg, args.robot_noise_mm, args.target_noise_deg,
                   args.target_noise_mm})
    if (!(v >= 0.0)) throw InputError("noise levels must be non-negative numbers");
  if (args.outliers < 0 || args.outliers > args.samples)
    throw InputError("--outliers must be between 0 and --samples");

  sim::SceneOptions scene_options;
  scene_options.setup = ParseSetupFlag(args.setup);
  scene_options.samples = args.samples;
  sim::NoiseOptions noise;
  noise.pixel_sigma_px = args.noise_px;
  noise.robot_rotation_sigma_deg = args.robot_noise_deg;
  noise.robot_translation_sigma_m = args.robot_noise_mm / 1000.0;
  noise.target_rotation_sigma_deg = args.target_noise_deg;
  noise.target_translation_sigma_m = args.target_noise_mm / 1000.0;
  noise.outlier_count = args.outliers;

  std::mt19937_64 rng(args.seed);
  sim::Scene scene;
  try {
    scene = sim::SynthesizeScene(scene_options, rng);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  sim::AddNoise(noise, rng, &scene);

  StagedDir staged(args.out);
  const fs::path dir(staged.path());
  for (const sim::SimSample& s : scene.samples) {
    io::WriteVispPoseYaml((dir / ("pose_fPe_" + s.id + ".yaml")).string(), s.base_from_flange);
    // With pixel noise the target pose is what a user would get: PnP on the noisy corners.
    // Without it, the pose-level value (exact, or with the pose-level noise asked for).
    Pose cam_from_target = s.cam_from_target;
    if (noise.pixel_sigma_px > 0.0) {
      const detection::TargetPoseEstimate est =
          detection::EstimateTargetPose(s.corners_px, scene.options.board, scene.options.camera);
      if (!est.ok) throw std::runtime_error("PnP failed on simulated sample " + s.id + ": " + est.reason);
      cam_from_target = est.cam_from_target;
      if (s.outlier) cam_from_target = cam_from_target * s.cam_from_target_true.inverse() * s.cam_from_target;
    }
    io::WriteVispPoseYaml((dir / ("pose_cPo_" + s.id + ".yaml")).string(), cam_from_target);
  }
  io::WriteVispCameraXml((dir / "camera.xml").string(), scene.options.camera);
  io::Manifest manifest;
  manifest.name = fs::path(args.out).filename().string();
  manifest.description = "made by: " + CommandLine(args);
  manifest.board = scene.options.board;
  manifest.setup = scene.options.setup;
  manifest.camera_file = "camera.xml";
  io::WriteFileAtomic((dir / "dataset.yaml").string(), io::FormatManifest(manifest));
  io::Truth truth;
  truth.setup = scene.options.setup;
  truth.flange_from_cam = scene.flange_from_cam;
  truth.base_from_target = scene.base_from_target;
  truth.base_from_cam = scene.base_from_cam;
  truth.flange_from_target = scene.flange_from_target;
  truth.description = manifest.description;
  io::WriteTruthYaml((dir / "truth.yaml").string(), truth);
  staged.Commit();
  out << "wrote " << scene.samples.size() << " samples (" << ToString(scene.options.setup)
      << ", seed " << args.seed << ") to " << args.out << "\n";
  return kExitOk;
}

}  // namespace

Runner AddSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Write a synthetic dataset with ground truth (truth.yaml)");
  sub->add_option("--out", args->out, "Output folder (ViSP layout + dataset.yaml + truth.yaml)")->required();
  sub->add_option("--seed", args->seed, "Random seed (same seed, same dataset)");
  sub->add_option("--samples", args->samples, "Number of robot stations")->check(CLI::Range(3, 100000));
  sub->add_option("--setup", args->setup, "eye-in-hand | eye-to-hand");
  sub->add_option("--noise-px", args->noise_px, "Corner pixel noise sigma [px]; target poses then come from PnP");
  sub->add_option("--robot-noise-deg", args->robot_noise_deg, "Robot pose rotation noise sigma per axis [deg]");
  sub->add_option("--robot-noise-mm", args->robot_noise_mm, "Robot pose translation noise sigma per axis [mm]");
  sub->add_option("--target-noise-deg", args->target_noise_deg, "Pose-level target rotation noise sigma [deg]");
  sub->add_option("--target-noise-mm", args->target_noise_mm, "Pose-level target translation noise sigma [mm]");
  sub->add_option("--outliers", args->outliers, "Number of samples with a gross target-pose error");
  sub->add_flag("--force", args->force, "Replace a non-empty output folder");
  sub->add_option("--scenario", args->scenario, "yang2025: seed 000's fixed-point experiment (point files + test/ folder); jia2024: seed 002's grid plan (+ spread/ session)");
  sub->add_option("--test-samples", args->test_samples, "yang2025: test samples written to OUT/test (default 20)")->check(CLI::Range(0, 100000));
  sub->add_option("--points", args->points, "yang2025: 'all' inner corners (default) or 'single' (corner 0)");
  sub->add_option("--depth-noise", args->depth_noise, "yang2025: depth noise sigma as a fraction of the range at 0.5 m (default 0.005)");
  return [args, sub](std::ostream& out, std::ostream&) {
    args->noise_px_given = sub->count("--noise-px") > 0;
    args->outliers_given = sub->count("--outliers") > 0;
    args->samples_given = sub->count("--samples") > 0;
    return Run(*args, out);
  };
}

}  // namespace handeye::cli
