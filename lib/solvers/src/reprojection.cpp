#include "handeye/solvers/reprojection.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "corner_problem.h"
#include "handeye/solvers/linear.h"
#include "handeye/solvers/validate.h"
#include "robot_noise.h"

namespace handeye {
namespace {

using corner_problem::Evaluation;
using corner_problem::State;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

InputCheck CheckCorners(const CornerDataset& data, const std::vector<PoseSample>& poses,
                        const SolverOptions& options) {
  InputCheck check;
  std::string why;
  if (!options.reprojection->IsValid(&why)) {
    check.status = SolveStatus::kInvalidInput;
    check.message = "invalid reprojection options: " + why;
    return check;
  }
  const CameraIntrinsics& c = data.camera;
  bool camera_ok = c.fx_px > 0.0 && c.fy_px > 0.0 && std::isfinite(c.fx_px) &&
                   std::isfinite(c.fy_px) && std::isfinite(c.cx_px) && std::isfinite(c.cy_px);
  for (double d : c.distortion) camera_ok = camera_ok && std::isfinite(d);
  if (!camera_ok) {
    check.status = SolveStatus::kInvalidInput;
    check.message = "camera intrinsics: focal lengths must be positive and every value finite";
    return check;
  }
  if (data.points_in_target.size() < 3) {
    check.status = SolveStatus::kInvalidInput;
    check.message = "the target model needs at least 3 points, got " +
                    std::to_string(data.points_in_target.size());
    return check;
  }
  for (const Eigen::Vector3d& q : data.points_in_target) {
    if (!q.allFinite()) {
      check.status = SolveStatus::kInvalidInput;
      check.message = "a target model point has a non-finite coordinate";
      return check;
    }
  }
  for (const CornerSample& s : data.samples) {
    if (s.point_ids.empty() && s.corners_px.size() != data.points_in_target.size()) {
      check.status = SolveStatus::kInvalidInput;
      check.message = "sample " + s.id + ": " + std::to_string(s.corners_px.size()) +
                      " corner pixels for " + std::to_string(data.points_in_target.size()) +
                      " model points (without point ids every corner must be given, in model order)";
      return check;
    }
    if (!s.point_ids.empty() && s.point_ids.size() != s.corners_px.size()) {
      check.status = SolveStatus::kInvalidInput;
      check.message = "sample " + s.id + ": " + std::to_string(s.corners_px.size()) + " corner pixels for " +
                      std::to_string(s.point_ids.size()) + " point ids";
      return check;
    }
    std::vector<bool> seen(data.points_in_target.size(), false);
    for (int id : s.point_ids) {
      if (id < 0 || static_cast<std::size_t>(id) >= data.points_in_target.size() || seen[static_cast<std::size_t>(id)]) {
        check.status = SolveStatus::kInvalidInput;
        check.message = "sample " + s.id + ": point id " + std::to_string(id) + " is not a model point or is given twice";
        return check;
      }
      seen[static_cast<std::size_t>(id)] = true;
    }
    for (std::size_t k = 0; k < s.corners_px.size(); ++k) {
      if (!s.corners_px[k].allFinite()) {
        check.status = SolveStatus::kInvalidInput;
        check.message = "sample " + s.id + ": corner " + std::to_string(k) +
                        " has a non-finite pixel (NaN or inf)";
        return check;
      }
    }
  }
  return CheckSamples(poses, options);
}


// Initialisation: the closed-form solution (park, tsai) with the lower reprojection cost. False
// when neither has every corner in front of the camera (`why` says what failed).
bool Initialise(const CornerDataset& data, const std::vector<PoseSample>& poses,
                const std::vector<Pose>& world_from_hand, const SolverOptions& options,
                State* state, std::string* init_name, std::string* why) {
  double best_cost = std::numeric_limits<double>::infinity();
  std::string init_failures;
  for (const HandEyeResult& init : {SolvePark(poses, options), SolveTsai(poses, options)}) {
    if (!init.usable()) {
      init_failures += init.method + ": " + init.message + "; ";
      continue;
    }
    State candidate{init.camera_mount(), init.target_mount(), data.camera, {}};
    const Evaluation ev =
        corner_problem::Evaluate(data, world_from_hand, candidate, *options.reprojection, {}, false);
    if (ev.ok && ev.cost < best_cost) {
      best_cost = ev.cost;
      *state = candidate;
      *init_name = init.method;
    }
  }
  if (!init_name->empty()) return true;
  *why = "no closed-form initialisation with every corner in front of the camera (" +
         init_failures + ")";
  return false;
}

std::string FitMessage(const ReprojectionOptions& o, const Evaluation& ev, const State& state,
                       const std::string& init_name) {
  std::ostringstream msg;
  msg << "maximum-likelihood reprojection fit over " << ev.corners << " corners (loss "
      << ToString(o.loss) << (o.robot_noise ? ", robot pose noise modelled" : "")
      << ", initialised by " << init_name << "), RMS "
      << std::sqrt(ev.sum_sq / static_cast<double>(ev.corners)) << " px";
  if (o.refine_intrinsics) {
    msg << "; refined intrinsics fx " << state.camera.fx_px << " fy " << state.camera.fy_px
        << " cx " << state.camera.cx_px << " cy " << state.camera.cy_px << " k1 "
        << state.camera.distortion[0] << " k2 " << state.camera.distortion[1];
  }
  return msg.str();
}

// Uncertainty: sigma^2 (J^T W J)^-1 at the optimum (the stations eliminated), sigma^2 from the
// (weighted) residuals; with robot pose noise, the noise levels estimated by EstimateRobotNoise.
void FillUncertainty(const ReprojectionOptions& o, const Evaluation& ev,
                     const corner_problem::RobotNoiseEstimate& noise, MountUncertainty* u) {
  u->dof = static_cast<int>(std::lround(noise.pixel_dof));
  if (u->dof <= 0) {
    u->message = "too few corners for a noise estimate";
    return;
  }
  const Eigen::MatrixXd information = corner_problem::Reduce(ev, 0.0).normal;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
  const double min_eig = eig.eigenvalues().minCoeff(), max_eig = eig.eigenvalues().maxCoeff();
  if (eig.info() != Eigen::Success || !(min_eig > 1e-14 * max_eig)) {
    u->message = "the information matrix is singular (a parameter is not observable)";
    return;
  }
  const double s2 = noise.pixel_variance;
  const double sigma2 = o.robot_noise ? s2 : ev.weighted_sq / u->dof;
  const Eigen::MatrixXd cov = sigma2 * eig.eigenvectors() *
                              eig.eigenvalues().cwiseInverse().asDiagonal() *
                              eig.eigenvectors().transpose();
  u->available = true;
  std::ostringstream um;
  if (o.robot_noise) {
    // Per-axis RMS levels of the robot's estimated pose error (rotation rad, translation m).
    const double r2 = noise.sigma.topLeftCorner<3, 3>().trace() / 3.0;
    const double t2 = noise.sigma.bottomRightCorner<3, 3>().trace() / 3.0;
    um << "sigma^2 (J^T J)^-1 at the optimum, robot stations eliminated; noise estimated from "
          "the residuals (robot: " << ToString(o.robot_noise_model) << ", "
       << ToString(o.robot_noise_frame) << " frame): pixel " << std::sqrt(s2)
       << " px, robot rotation " << std::sqrt(r2) * kDegPerRad << " deg, robot translation "
       << 1e3 * std::sqrt(t2) << " mm per axis (" << noise.refits << " refits"
       << (noise.converged ? "" : ", not converged") << ")";
  } else {
    um << "sigma^2 (J^T J)^-1 at the optimum, sigma from the residuals";
  }
  u->message = um.str();
  u->covariance = cov.topLeftCorner<6, 6>();
  u->rotation_sigma_deg = std::sqrt(u->covariance.topLeftCorner<3, 3>().trace()) * kDegPerRad;
  u->translation_sigma_m = std::sqrt(u->covariance.bottomRightCorner<3, 3>().trace());
  u->rotation_axis_sigma_deg = u->covariance.diagonal().head<3>().cwiseSqrt() * kDegPerRad;
  u->translation_axis_sigma_m = u->covariance.diagonal().tail<3>().cwiseSqrt();
  u->noise_sigma = std::sqrt(sigma2);
  u->noise_unit = "px";
}

}  // namespace

const char* ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone: return "none";
    case RobustLoss::kHuber: return "huber";
    case RobustLoss::kCauchy: return "cauchy";
  }
  return "unknown";
}

const char* ToString(RobotNoiseModel model) {
  switch (model) {
    case RobotNoiseModel::kIsotropic: return "isotropic";
    case RobotNoiseModel::kPerAxis: return "per-axis";
    case RobotNoiseModel::kFullCovariance: return "full-covariance";
  }
  return "unknown";
}

const char* ToString(RobotNoiseFrame frame) {
  switch (frame) {
    case RobotNoiseFrame::kHand: return "hand";
    case RobotNoiseFrame::kWorld: return "world";
  }
  return "unknown";
}

bool ParseRobustLoss(const std::string& name, RobustLoss* loss) {
  for (RobustLoss l : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    if (name == ToString(l)) {
      *loss = l;
      return true;
    }
  }
  return false;
}

bool ReprojectionOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(loss_scale_px > 0.0) || !std::isfinite(loss_scale_px))
    os << "loss_scale_px must be finite and > 0, got " << loss_scale_px;
  else if (max_iterations < 1)
    os << "max_iterations must be at least 1, got " << max_iterations;
  else if (max_noise_iterations < 1)
    os << "max_noise_iterations must be at least 1, got " << max_noise_iterations;
  else if (!(noise_tolerance > 0.0) || !std::isfinite(noise_tolerance))
    os << "noise_tolerance must be finite and > 0, got " << noise_tolerance;
  else if (!(step_tolerance > 0.0))
    os << "step_tolerance must be > 0, got " << step_tolerance;
  else if (!(robot_rotation_sigma_rad >= 0.0) || !std::isfinite(robot_rotation_sigma_rad))
    os << "robot_rotation_sigma_rad must be finite and >= 0 (0: estimated), got " << robot_rotation_sigma_rad;
  else if (!(robot_translation_sigma_m >= 0.0) || !std::isfinite(robot_translation_sigma_m))
    os << "robot_translation_sigma_m must be finite and >= 0 (0: estimated), got " << robot_translation_sigma_m;
  else if (robot_noise_model == RobotNoiseModel::kFullCovariance &&
           (robot_rotation_sigma_rad > 0.0 || robot_translation_sigma_m > 0.0))
    os << "a known robot noise level needs the isotropic or per-axis model, not full-covariance";
  else if (!(settle_fraction >= 0.0) || !std::isfinite(settle_fraction))
    os << "settle_fraction must be finite and >= 0, got " << settle_fraction;
  else
    return true;
  if (why) *why = os.str();
  return false;
}

Eigen::Matrix<double, 2, 12> ReprojectionJacobian(const CameraIntrinsics& camera,
                                                  const Pose& world_from_hand,
                                                  const Pose& hand_from_cam,
                                                  const Pose& world_from_target,
                                                  const Eigen::Vector3d& point_in_target,
                                                  Eigen::Vector2d* pixel) {
  const corner_problem::CornerJacobian c =
      corner_problem::CornerModel(camera, world_from_hand, hand_from_cam, world_from_target, point_in_target);
  if (pixel) *pixel = c.px;
  return c.d_pose;
}

Eigen::Matrix<double, 12, 12> ReprojectionNormalMatrix(const CornerDataset& data,
                                                       const Pose& hand_from_cam,
                                                       const Pose& world_from_target, Setup setup) {
  Eigen::Matrix<double, 12, 12> normal = Eigen::Matrix<double, 12, 12>::Zero();
  for (const CornerSample& s : data.samples) {
    const Pose world_from_hand =
        setup == Setup::kEyeInHand ? s.base_from_flange : s.base_from_flange.inverse();
    for (std::size_t k = 0; k < (s.point_ids.empty() ? data.points_in_target.size() : s.point_ids.size()); ++k) {
      const Eigen::Vector3d& q = data.points_in_target[s.ModelIndex(k)];
      const Eigen::Matrix<double, 2, 12> j =
          corner_problem::CornerModel(data.camera, world_from_hand, hand_from_cam, world_from_target, q).d_pose;
      normal.noalias() += j.transpose() * j;
    }
  }
  return normal;
}

HandEyeResult SolveReprojection(const CornerDataset& data, const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ReprojectionOptions& o = *options.reprojection;
  HandEyeResult result;
  std::vector<PoseSample> poses;
  poses.reserve(data.samples.size());
  for (const CornerSample& s : data.samples)
    poses.push_back({s.id, s.base_from_flange, s.cam_from_target});
  if (!BeginResult("reprojection", CheckCorners(data, poses, options), options.setup, &result))
    return result;
  std::vector<Pose> world_from_hand;
  world_from_hand.reserve(poses.size());
  for (const PoseSample& s : poses) world_from_hand.push_back(WorldFromHand(s, options.setup));

  State state;
  std::string init_name, why;
  if (!Initialise(data, poses, world_from_hand, options, &state, &init_name, &why)) {
    result.status = SolveStatus::kDegenerate;
    result.message = why;
    return result;
  }
  Evaluation ev;
  int iteration = 0;
  bool converged = corner_problem::Fit(data, world_from_hand, o, {}, &state, &ev, &iteration);
  const corner_problem::RobotNoiseEstimate noise = corner_problem::EstimateRobotNoise(
      data, world_from_hand, o, &state, &ev, &iteration, &converged);

  FinishResult(poses, state.x, converged ? SolveStatus::kConverged : SolveStatus::kMaxIterations,
               FitMessage(o, ev, state, init_name), options, &result);
  if (!result.usable()) return result;
  if (options.setup == Setup::kEyeInHand)
    result.base_from_target = state.w;
  else
    result.flange_from_target = state.w;
  result.iterations = iteration;
  ReprojectionDiagnostics& d = *result.reprojection;
  d.rms_px = std::sqrt(ev.sum_sq / static_cast<double>(ev.corners));
  d.corners = static_cast<int>(ev.corners);
  d.robot_noise = o.robot_noise;
  d.pixel_sigma_px = std::sqrt(noise.pixel_variance);
  if (o.robot_noise) {
    d.robot_rotation_sigma_rad = std::sqrt(noise.sigma.topLeftCorner<3, 3>().trace() / 3.0);
    d.robot_translation_sigma_m = std::sqrt(noise.sigma.bottomRightCorner<3, 3>().trace() / 3.0);
    d.noise_refits = noise.refits;
    d.noise_converged = noise.converged;
  }
  FillUncertainty(o, ev, noise, &result.uncertainty);
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace handeye
