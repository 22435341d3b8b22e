// handeye simulate: a synthetic dataset in the ViSP layout, plus dataset.yaml and truth.yaml.
#include <cmath>
#include <filesystem>
#include <optional>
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
#include "handeye/io/points.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/truth.h"
#include "handeye/sim/render.h"
#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"

#include <opencv2/imgcodecs.hpp>

namespace handeye::cli {
namespace {

struct SimulateArgs {
  OutputFlags output;
  std::uint64_t seed = 1;
  int samples = 20;
  std::string setup = "eye-in-hand";
  double noise_px = 0.0;
  double robot_noise_deg = 0.0;
  double robot_noise_mm = 0.0;
  double target_noise_deg = 0.0;
  double target_noise_mm = 0.0;
  int outliers = 0;
  // --scenario yang2025 (seed 000's fixed-point experiment) and its own options.
  std::string scenario;
  int test_samples = 20;
  std::string points = "all";
  double depth_noise = 0.005;
  bool noise_px_given = false, outliers_given = false, samples_given = false;
  // --images: rendered colour images and aligned depth frames instead of measured poses/points.
  bool images = false;
  int depth_frames = -1;         // -1: scenario default (yang2025 5, seed 000; plain 0)
  double depth_scale = -1;       // -1: scenario default (yang2025 0.0001 = D405; plain 0.001)
  double depth_holes = 0.01;
  std::string depth_format = "png16";  // png16 | tiff (float depth map) | xyz (float XYZ cloud)
  std::string depth_unit = "m";        // tiff, xyz: m | mm
  double image_noise_dn = 0.0;
  double blur_px = 0.0;
  bool lighting = false;
  double image_scale = 1.0;
  double k1 = 0.0;
  std::string target;  // --target (plain scene): the rendered target, one-line form
};

// Rendering settings of --images, and what they mean for dataset.yaml.
struct RenderPlan {
  sim::ImageRenderOptions image;
  sim::DepthRenderOptions depth;
  int depth_frames = 0;
  bool lighting = false;
  bool xyz = false;  // float depth frames written as organized XYZ clouds
};

RenderPlan MakeRenderPlan(const SimulateArgs& a, int default_frames, double default_scale) {
  RenderPlan p;
  p.depth_frames = a.depth_frames >= 0 ? a.depth_frames : default_frames;
  p.depth.scale_m_per_unit = a.depth_scale > 0 ? a.depth_scale : default_scale;
  p.depth.noise_fraction_at_half_m = a.depth_noise;
  p.depth.hole_fraction = a.depth_holes;
  p.image.noise_sigma_dn = a.image_noise_dn;
  p.image.blur_sigma_px = a.blur_px;
  p.lighting = a.lighting;
  if (p.depth_frames < 0 || p.depth_frames > 100) throw InputError("--depth-frames must be 0..100");
  if (a.depth_format != "png16" && a.depth_format != "tiff" && a.depth_format != "xyz")
    throw InputError("--depth-format must be png16, tiff or xyz, got '" + a.depth_format + "'");
  if (a.depth_unit != "m" && a.depth_unit != "mm") throw InputError("--depth-unit must be m or mm, got '" + a.depth_unit + "'");
  if (a.depth_format != "png16") {
    p.depth.format = sim::DepthRenderOptions::Format::kFloat32;
    p.depth.float_unit_m = a.depth_unit == "m" ? 1.0 : 0.001;
    p.xyz = a.depth_format == "xyz";
  }
  try {
    sim::ValidateRenderOptions(p.image);
    sim::ValidateDepthOptions(p.depth);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  return p;
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) throw std::runtime_error("cannot write " + path.string());
}

// Float TIFF, LZW (lossless; OpenCV's default for 3-channel float TIFF is the lossy SGILOG).
void WriteFloatTiff(const std::filesystem::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image, {cv::IMWRITE_TIFF_COMPRESSION, 5}))
    throw std::runtime_error("cannot write " + path.string());
}

// image-<id>.png and depth-<id>_<k>.png (k = 1..frames; .tif for float depth and XYZ frames) of
// one sample, rendered at the true pose.
void RenderSample(const std::filesystem::path& dir, const std::string& id, const CameraIntrinsics& camera,
                  const TargetSpec& target, const Pose& cam_from_target, const RenderPlan& plan,
                  std::mt19937_64& rng) {
  sim::ImageRenderOptions image = plan.image;
  if (plan.lighting) image.lighting = sim::DrawLighting(sim::LightingRange{}, rng);
  WritePng(dir / ("image-" + id + ".png"), sim::RenderTargetImage(camera, target, cam_from_target, image, rng));
  const bool as_float = plan.depth.format == sim::DepthRenderOptions::Format::kFloat32;
  for (int k = 1; k <= plan.depth_frames; ++k) {
    const cv::Mat depth = sim::RenderDepthImage(camera, cam_from_target, plan.depth, rng);
    const std::filesystem::path path = dir / ("depth-" + id + "_" + std::to_string(k) + (as_float ? ".tif" : ".png"));
    if (as_float) WriteFloatTiff(path, plan.xyz ? sim::DepthToXyz(camera, depth) : depth);
    else WritePng(path, depth);
  }
}

// depth: of dataset.yaml for the frames of `plan`: the 16-bit scale or the float unit.
void SetDepthUnit(const RenderPlan& plan, io::Manifest* manifest) {
  if (plan.depth.format == sim::DepthRenderOptions::Format::kFloat32) manifest->depth_float_unit_m = plan.depth.float_unit_m;
  else manifest->depth_scale_m_per_unit = plan.depth.scale_m_per_unit;
}

// The rendering draws from its own generator, so a dataset with --images has exactly the poses of
// the same command without it.
std::mt19937_64 RenderRng(std::uint64_t seed) { return std::mt19937_64(seed ^ 0x9E3779B97F4A7C15ULL); }

std::string RenderFlags(const SimulateArgs& a, const RenderPlan& p, bool depth = true) {
  std::ostringstream os;
  os << " --images";
  if (depth)
    os << " --depth-frames " << p.depth_frames << " --depth-scale " << p.depth.scale_m_per_unit
       << " --depth-holes " << p.depth.hole_fraction << " --depth-noise " << p.depth.noise_fraction_at_half_m;
  if (depth && a.depth_format != "png16") os << " --depth-format " << a.depth_format << " --depth-unit " << a.depth_unit;
  if (a.image_noise_dn > 0) os << " --image-noise-dn " << a.image_noise_dn;
  if (a.blur_px > 0) os << " --blur-px " << a.blur_px;
  if (a.lighting) os << " --lighting";
  if (a.image_scale != 1.0) os << " --image-scale " << a.image_scale;
  if (a.k1 != 0.0) os << " --k1 " << a.k1;
  return os.str();
}

// Camera of --image-scale and --k1: the image resized by the factor (pixel centres kept), k1 set.
CameraIntrinsics ScaledCamera(const CameraIntrinsics& camera, const SimulateArgs& a) {
  if (!(a.image_scale > 0.05 && a.image_scale <= 4)) throw InputError("--image-scale must be in (0.05, 4]");
  if (!std::isfinite(a.k1) || std::abs(a.k1) > 1) throw InputError("--k1 must be in [-1, 1]");
  CameraIntrinsics c = camera.Scaled(a.image_scale);
  c.distortion[0] = a.k1;
  return c;
}

// The canonical command that reproduces this dataset (recorded in dataset.yaml and truth.yaml).
std::string CommandLine(const SimulateArgs& a) {
  std::ostringstream os;
  os << "handeye simulate --out " << std::filesystem::path(a.output.out).filename().string() << " --seed "
     << a.seed << " --samples " << a.samples << " --setup " << a.setup;
  if (a.noise_px > 0) os << " --noise-px " << a.noise_px;
  if (a.robot_noise_deg > 0) os << " --robot-noise-deg " << a.robot_noise_deg;
  if (a.robot_noise_mm > 0) os << " --robot-noise-mm " << a.robot_noise_mm;
  if (a.target_noise_deg > 0) os << " --target-noise-deg " << a.target_noise_deg;
  if (a.target_noise_mm > 0) os << " --target-noise-mm " << a.target_noise_mm;
  if (a.outliers > 0) os << " --outliers " << a.outliers;
  if (!a.target.empty()) os << " --target " << a.target;
  return os.str();
}

// One point dataset: pose_fPe_<i>.yaml, pose_cPo_<i>.yaml, points_<i>.txt (ids "t3" -> "3").
// With a render plan: pose_fPe_<i>.yaml, image-<i>.png and depth frames instead, rendered at the
// true pose of `truth` (same order as `samples`).
void WritePointSamples(const std::filesystem::path& dir, const std::vector<FixedPointSample>& samples,
                       const io::Manifest& manifest, const CameraIntrinsics& camera,
                       const RenderPlan* plan = nullptr, const std::vector<FixedPointSample>* truth = nullptr,
                       const BoardSpec* board = nullptr, std::mt19937_64* rng = nullptr) {
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const FixedPointSample& s = samples[i];
    const std::string id = s.id.front() == 't' ? s.id.substr(1) : s.id;
    io::WriteVispPoseYaml((dir / ("pose_fPe_" + id + ".yaml")).string(), s.base_from_flange);
    if (plan) {
      RenderSample(dir, id, camera, TargetSpec::Chessboard(*board), *(*truth)[i].cam_from_target, *plan, *rng);
      continue;
    }
    if (s.cam_from_target) io::WriteVispPoseYaml((dir / ("pose_cPo_" + id + ".yaml")).string(), *s.cam_from_target);
    io::WriteFileAtomic((dir / ("points_" + id + ".txt")).string(),
                        io::FormatPointsTxt(s.points, "id X Y Z [m], camera frame (handeye simulate --scenario yang2025)"));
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
  std::optional<RenderPlan> plan;
  if (args.images) {
    plan = MakeRenderPlan(args, 5, 1e-4);  // seed 000: 5 depth readings; D405 depth scale
    o.camera = ScaledCamera(o.camera, args);
    if (o.camera.HasDistortion())
      throw InputError("--scenario yang2025 uses an undistorted camera (seed 000 eq. 2); drop --k1");
    o.outlier_count = 0;  // gross errors come from the images themselves, not from a model
  }
  sim::Yang2025Scene scene;
  try {
    std::mt19937_64 rng(args.seed);
    scene = sim::SynthesizeYang2025(o, rng);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::ostringstream cmd;
  cmd << "handeye simulate --scenario yang2025 --out " << fs::path(args.output.out).filename().string() << " --seed "
      << args.seed << " --samples " << o.train_samples << " --test-samples " << o.test_samples << " --points "
      << args.points << " --noise-px " << o.pixel_sigma_px << " --depth-noise " << o.depth_noise_fraction
      << " --outliers " << o.outlier_count;
  if (plan) cmd << RenderFlags(args, *plan);
  io::Manifest manifest;
  manifest.name = fs::path(args.output.out).filename().string();
  manifest.description = "made by: " + cmd.str();
  manifest.board = o.board;
  manifest.setup = Setup::kEyeInHand;
  manifest.points_scale_to_m = 1.0;
  manifest.camera_file = "camera.xml";
  if (plan) {
    manifest.points_scale_to_m.reset();
    SetDepthUnit(*plan, &manifest);
  }
  io::Truth truth;
  truth.setup = Setup::kEyeInHand;
  truth.flange_from_cam = scene.flange_from_cam;
  truth.base_from_target = scene.base_from_target;
  truth.description = manifest.description;
  for (const auto& [id, p] : scene.points_in_base) truth.points_in_base.push_back({id, p});

  OutputFolder staged(args.output, RunInputs{});
  const fs::path dir(staged.path());
  std::mt19937_64 render_rng = RenderRng(args.seed);
  const RenderPlan* p = plan ? &*plan : nullptr;
  WritePointSamples(dir, scene.train, manifest, o.camera, p, &scene.train_true, &o.board, &render_rng);
  io::WriteTruthYaml((dir / "truth.yaml").string(), truth);
  if (!scene.test.empty()) {
    io::Manifest test_manifest = manifest;
    test_manifest.name += "/test";
    test_manifest.description = "test samples (never outliers) of: " + cmd.str();
    WritePointSamples(dir / "test", scene.test, test_manifest, o.camera, p, &scene.test_true, &o.board, &render_rng);
    io::WriteTruthYaml((dir / "test" / "truth.yaml").string(), truth);
  }
  std::string outliers;
  for (const std::string& id : scene.outlier_ids) outliers += (outliers.empty() ? "" : ", ") + id;
  staged.Commit();
  out << "wrote " << scene.train.size() << " training samples and " << scene.test.size()
      << " test samples (yang2025, " << o.point_ids.size() << " points each, seed " << args.seed << ") to "
      << args.output.out << "\n";
  if (!outliers.empty()) out << "outlier samples: " << outliers << "\n";
  return kExitOk;
}

// Every noise flag: a finite, non-negative level below what any real measurement has (a corner
// off by more than 100 px, a robot off by more than 1 m or 180 deg is no calibration), so that a
// huge value is a usage error rather than non-finite corners deep inside the simulation.
void CheckNoiseFlags(const SimulateArgs& args) {
  const struct {
    const char* flag;
    double value, max;
  } levels[] = {{"--noise-px", args.noise_px, 100.0},
                {"--robot-noise-deg", args.robot_noise_deg, 180.0},
                {"--robot-noise-mm", args.robot_noise_mm, 1000.0},
                {"--target-noise-deg", args.target_noise_deg, 180.0},
                {"--target-noise-mm", args.target_noise_mm, 1000.0}};
  for (const auto& l : levels) {
    if (!(l.value >= 0.0) || !(l.value <= l.max)) {
      std::ostringstream os;
      os << l.flag << " must be a noise level from 0 to " << l.max << "; got " << l.value;
      throw InputError(os.str());
    }
  }
}

int Run(const SimulateArgs& args, std::ostream& out) {
  namespace fs = std::filesystem;
  if (!args.scenario.empty() && !args.target.empty())
    throw InputError("--target is for the plain scene; --scenario " + args.scenario + " has its own chessboard");
  CheckNoiseFlags(args);
  CheckFolderOutput(args.output, RunInputs{});  // a simulation: no input files
  if (args.scenario == "yang2025") return RunYang2025(args, out);
  if (args.scenario == "jia2024") {
    if (!args.images)
      return RunSimulateJia2024(args.output, args.seed, args.noise_px_given ? args.noise_px : -1.0, out);
    // Seed 002's industrial camera has no depth stream; the corner noise comes from the images.
    if (args.depth_frames > 0) throw InputError("--scenario jia2024 has no depth camera; drop --depth-frames");
    if (args.noise_px_given) throw InputError("--images renders the true views: the corner noise comes from the images; drop --noise-px");
    if (args.k1 != 0.0) throw InputError("--scenario jia2024 uses an undistorted camera; drop --k1");
    SimulateArgs no_depth = args;
    no_depth.depth_frames = 0;
    const RenderPlan plan = MakeRenderPlan(no_depth, 0, 1e-3);
    std::mt19937_64 render_rng = RenderRng(args.seed);
    Jia2024Images images;
    images.scale_camera = [&](const CameraIntrinsics& c) { return ScaledCamera(c, args); };
    images.render = [&](const std::string& dir, const std::string& id, const CameraIntrinsics& camera,
                        const BoardSpec& board, const Pose& cam_from_target) {
      RenderSample(dir, id, camera, TargetSpec::Chessboard(board), cam_from_target, plan, render_rng);
    };
    images.flags = RenderFlags(args, plan, /*depth=*/false);
    return RunSimulateJia2024(args.output, args.seed, -1.0, out, &images);
  }
  if (!args.scenario.empty())
    throw InputError("--scenario must be yang2025 or jia2024 (or absent for the chessboard scene); got '" + args.scenario + "'");
  if (args.samples < 3) throw InputError("--samples must be at least 3; got " + std::to_string(args.samples));
  if (args.outliers < 0 || args.outliers > args.samples)
    throw InputError("--outliers must be between 0 and --samples");

  sim::SceneOptions scene_options;
  scene_options.setup = ParseSetupFlag(args.setup);
  scene_options.samples = args.samples;
  // --target: the scene places the views around a chessboard as large as the target's pattern
  // (sim::EnvelopeBoard), in the target's own frame; the images show the target.
  const TargetSpec target = args.target.empty() ? TargetSpec::Chessboard(scene_options.board) : ParseTargetFlag(args.target);
  if (!args.target.empty()) {
    scene_options.board = sim::EnvelopeBoard(target);
    if (target.type != TargetType::kChessboard && args.noise_px > 0)
      throw InputError("--noise-px models chessboard corners; with --target " + args.target +
                       " render the images (--images) and let the noise come from them");
  }
  std::optional<RenderPlan> plan;
  if (args.images) {
    plan = MakeRenderPlan(args, 0, 1e-3);
    scene_options.camera = ScaledCamera(scene_options.camera, args);
    if (args.noise_px > 0 || args.target_noise_deg > 0 || args.target_noise_mm > 0 || args.outliers > 0)
      throw InputError("--images renders the true views: the target-pose and corner noise come from the "
                       "images (--image-noise-dn, --blur-px, --lighting); drop --noise-px, --target-noise-*, --outliers");
  }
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

  OutputFolder staged(args.output, RunInputs{});
  const fs::path dir(staged.path());
  std::mt19937_64 render_rng = RenderRng(args.seed);
  for (const sim::SimSample& s : scene.samples) {
    io::WriteVispPoseYaml((dir / ("pose_fPe_" + s.id + ".yaml")).string(), s.base_from_flange);
    if (plan) {
      RenderSample(dir, s.id, scene.options.camera, target, s.cam_from_target_true, *plan, render_rng);
      continue;
    }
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
  manifest.name = fs::path(args.output.out).filename().string();
  manifest.description = "made by: " + CommandLine(args) + (plan ? RenderFlags(args, *plan) : std::string());
  if (target.type == TargetType::kChessboard) manifest.board = target.AsBoard();
  else manifest.target = target;
  manifest.setup = scene.options.setup;
  manifest.camera_file = "camera.xml";
  if (plan && plan->depth_frames > 0) SetDepthUnit(*plan, &manifest);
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
      << ", seed " << args.seed << ") to " << args.output.out << "\n";
  return kExitOk;
}

}  // namespace

Runner AddSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Write a synthetic dataset with ground truth (truth.yaml)");
  args->output.Register(sub, "simulate", "Output folder (ViSP layout + dataset.yaml + truth.yaml)");
  sub->add_option("--seed", args->seed, "Random seed (same seed, same dataset)");
  sub->add_option("--samples", args->samples, "Number of robot stations")->check(CLI::Range(3, 100000));
  sub->add_option("--setup", args->setup, "eye-in-hand | eye-to-hand");
  sub->add_option("--noise-px", args->noise_px, "Corner pixel noise sigma [px]; target poses then come from PnP");
  sub->add_option("--robot-noise-deg", args->robot_noise_deg, "Robot pose rotation noise sigma per axis [deg]");
  sub->add_option("--robot-noise-mm", args->robot_noise_mm, "Robot pose translation noise sigma per axis [mm]");
  sub->add_option("--target-noise-deg", args->target_noise_deg, "Pose-level target rotation noise sigma [deg]");
  sub->add_option("--target-noise-mm", args->target_noise_mm, "Pose-level target translation noise sigma [mm]");
  sub->add_option("--outliers", args->outliers, "Number of samples with a gross target-pose error");
  sub->add_option("--scenario", args->scenario, "yang2025: seed 000's fixed-point experiment (point files + test/ folder); jia2024: seed 002's grid plan (+ spread/ session)");
  sub->add_option("--test-samples", args->test_samples, "yang2025: test samples written to OUT/test (default 20)")->check(CLI::Range(0, 100000));
  sub->add_option("--points", args->points, "yang2025: 'all' inner corners (default) or 'single' (corner 0)");
  sub->add_option("--depth-noise", args->depth_noise, "yang2025: depth noise sigma as a fraction of the range at 0.5 m (default 0.005)");
  sub->add_flag("--images", args->images, "Render colour images (image-<i>.png) and depth frames (depth-<i>_<k>.png) at the true views instead of writing measured poses");
  sub->add_option("--depth-frames", args->depth_frames, "--images: depth frames per sample (yang2025 default 5, plain scene 0)");
  sub->add_option("--depth-scale", args->depth_scale, "--images: metres per depth unit (yang2025 default 0.0001 = D405, plain 0.001)");
  sub->add_option("--depth-holes", args->depth_holes, "--images: fraction of depth pixels without a measurement (default 0.01)");
  sub->add_option("--depth-format", args->depth_format,
                  "--images: png16 (16-bit PNG, default), tiff (32-bit float depth map, NaN = no data) or xyz "
                  "(organized XYZ cloud, 3-channel float TIFF)");
  sub->add_option("--depth-unit", args->depth_unit, "--depth-format tiff or xyz: m (default) or mm");
  sub->add_option("--image-noise-dn", args->image_noise_dn, "--images: sensor noise sigma, 8-bit units (default 0)");
  sub->add_option("--blur-px", args->blur_px, "--images: Gaussian blur sigma [px] (default 0)");
  sub->add_flag("--lighting", args->lighting, "--images: random gain, offset, gradient and tint per image");
  sub->add_option("--image-scale", args->image_scale, "--images: resize the camera (e.g. 0.5: D405 1280x720 -> 640x360)");
  sub->add_option("--k1", args->k1, "--images: radial distortion k1 of the rendered camera (plain scene)");
  sub->add_option("--target", args->target,
                  "Plain scene: the target, one line (circles-asym:4x11:0.02, charuco:DICT_5X5_100:8x11:0.03:0.022, ...; "
                  "docs/DETECTION.md); default chessboard:9x6:0.025");
  return [args, sub](std::ostream& out, std::ostream&) {
    args->noise_px_given = sub->count("--noise-px") > 0;
    args->outliers_given = sub->count("--outliers") > 0;
    args->samples_given = sub->count("--samples") > 0;
    return Run(*args, out);
  };
}

}  // namespace handeye::cli
