#include <cmath>
#include <sstream>
#include <stdexcept>

#include "handeye/sim/random.h"
#include "handeye/sim/scene.h"

namespace handeye::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void CheckSigma(double value, const char* name) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    std::ostringstream os;
    os << "invalid NoiseOptions: " << name << " must be finite and >= 0, got " << value;
    throw std::runtime_error(os.str());
  }
}

// Standard-normal draws of one sample, scaled later.
struct SampleDraws {
  Eigen::Vector3d robot_rotation, robot_translation, target_rotation, target_translation;
  std::vector<Eigen::Vector2d> pixel;
};

// R = R_true * Exp(w), t = t_true + n.
Pose Perturb(const Pose& truth, const Eigen::Vector3d& w_rad, const Eigen::Vector3d& n_m) {
  return MakePose(truth.linear() * ExpSO3(w_rad), truth.translation() + n_m);
}

}  // namespace

void AddNoise(const NoiseOptions& noise, std::mt19937_64& rng, Scene* scene) {
  if (scene == nullptr) throw std::runtime_error("AddNoise: scene is null");
  CheckSigma(noise.pixel_sigma_px, "pixel_sigma_px");
  CheckSigma(noise.target_rotation_sigma_deg, "target_rotation_sigma_deg");
  CheckSigma(noise.target_translation_sigma_m, "target_translation_sigma_m");
  CheckSigma(noise.robot_rotation_sigma_deg, "robot_rotation_sigma_deg");
  CheckSigma(noise.robot_translation_sigma_m, "robot_translation_sigma_m");
  CheckSigma(noise.outlier_rotation_deg, "outlier_rotation_deg");
  CheckSigma(noise.outlier_translation_m, "outlier_translation_m");
  const std::size_t n = scene->samples.size();
  if (noise.outlier_count < 0 || static_cast<std::size_t>(noise.outlier_count) > n) {
    std::ostringstream os;
    os << "invalid NoiseOptions: outlier_count must be in [0, " << n << "] (the number of samples), got "
       << noise.outlier_count;
    throw std::runtime_error(os.str());
  }

  // 1. Every sample's standard-normal draws, in a fixed order.
  std::vector<SampleDraws> draws(n);
  for (std::size_t i = 0; i < n; ++i) {
    SampleDraws& d = draws[i];
    d.robot_rotation = StandardNormal3(rng);
    d.robot_translation = StandardNormal3(rng);
    d.target_rotation = StandardNormal3(rng);
    d.target_translation = StandardNormal3(rng);
    d.pixel.resize(scene->samples[i].corners_px_true.size());
    for (Eigen::Vector2d& p : d.pixel) {
      const double u = StandardNormal(rng);
      const double v = StandardNormal(rng);
      p = Eigen::Vector2d(u, v);
    }
  }

  // 2. Outliers: partial Fisher-Yates over the sample indices, then a random axis and direction each.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const std::size_t k = static_cast<std::size_t>(noise.outlier_count);
  std::vector<Pose> gross(n, Pose::Identity());
  std::vector<bool> is_outlier(n, false);
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t pick = j + UniformIndex(rng, n - j);
    std::swap(order[j], order[pick]);
    const Eigen::Vector3d axis = RandomUnitVector(rng);
    const Eigen::Vector3d direction = RandomUnitVector(rng);
    const std::size_t i = order[j];
    is_outlier[i] = true;
    // Stored as (rotation to right-multiply, translation to add in the camera frame).
    gross[i] = MakePose(ExpSO3(noise.outlier_rotation_deg * kDegToRad * axis),
                        noise.outlier_translation_m * direction);
  }

  // 3. Measured fields from the true ones.
  const CameraIntrinsics& camera = scene->options.camera;
  const std::vector<Eigen::Vector3d> corners = scene->options.board.CornersInTarget();
  for (std::size_t i = 0; i < n; ++i) {
    SimSample& s = scene->samples[i];
    const SampleDraws& d = draws[i];
    s.outlier = is_outlier[i];
    s.base_from_flange =
        Perturb(s.base_from_flange_true, noise.robot_rotation_sigma_deg * kDegToRad * d.robot_rotation,
                noise.robot_translation_sigma_m * d.robot_translation);
    const Pose observed = s.outlier ? MakePose(s.cam_from_target_true.linear() * gross[i].linear(),
                                               s.cam_from_target_true.translation() +
                                                   gross[i].translation())
                                    : s.cam_from_target_true;
    s.cam_from_target =
        Perturb(observed, noise.target_rotation_sigma_deg * kDegToRad * d.target_rotation,
                noise.target_translation_sigma_m * d.target_translation);
    s.corners_px.resize(s.corners_px_true.size());
    for (std::size_t c = 0; c < s.corners_px_true.size(); ++c) {
      const Eigen::Vector2d clean =
          s.outlier ? camera.Project(observed * corners[c]) : s.corners_px_true[c];
      s.corners_px[c] = clean + noise.pixel_sigma_px * d.pixel[c];
    }
  }
  scene->noise = noise;
}

}  // namespace handeye::sim
