#include "handeye/solvers/reprojection.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "handeye/solvers/linear.h"
#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Pixel of a camera-frame point with OpenCV's distortion model (CameraIntrinsics::Project), its
// derivative by the point, and by (fx, fy, cx, cy, k1, k2).
struct Projected {
  Eigen::Vector2d px;
  Eigen::Matrix<double, 2, 3> d_point;
  Eigen::Matrix<double, 2, 6> d_intrinsics;
};

Projected ProjectWithJacobian(const CameraIntrinsics& c, const Eigen::Vector3d& p) {
  const double iz = 1.0 / p.z();
  const double x = p.x() * iz, y = p.y() * iz;
  const double r2 = x * x + y * y;
  const double k1 = c.distortion[0], k2 = c.distortion[1], p1 = c.distortion[2],
               p2 = c.distortion[3], k3 = c.distortion[4];
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double d_radial = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);  // d radial / d r2
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  Eigen::Matrix2d d_distorted;  // d(xd, yd) / d(x, y)
  d_distorted(0, 0) = radial + 2.0 * x * x * d_radial + 2.0 * p1 * y + 6.0 * p2 * x;
  d_distorted(0, 1) = 2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y;
  d_distorted(1, 0) = d_distorted(0, 1);
  d_distorted(1, 1) = radial + 2.0 * y * y * d_radial + 6.0 * p1 * y + 2.0 * p2 * x;
  Eigen::Matrix<double, 2, 3> d_normalised;  // d(x, y) / d p
  d_normalised << iz, 0, -x * iz, 0, iz, -y * iz;
  Projected out;
  out.px = {c.fx_px * xd + c.cx_px, c.fy_px * yd + c.cy_px};
  out.d_point = Eigen::DiagonalMatrix<double, 2>(c.fx_px, c.fy_px) * d_distorted * d_normalised;
  out.d_intrinsics << xd, 0, 1, 0, c.fx_px * x * r2, c.fx_px * x * r2 * r2,  //
      0, yd, 0, 1, c.fy_px * y * r2, c.fy_px * y * r2 * r2;
  return out;
}

// One corner: pixel and the Jacobian by the 12 pose parameters and the 6 intrinsics.
struct CornerJacobian {
  Eigen::Vector2d px;
  Eigen::Matrix<double, 2, 12> d_pose;
  Eigen::Matrix<double, 2, 6> d_intrinsics;
  bool in_front = true;
};

CornerJacobian CornerModel(const CameraIntrinsics& camera, const Pose& world_from_hand,
                           const Pose& hand_from_cam, const Pose& world_from_target,
                           const Eigen::Vector3d& q) {
  const Eigen::Vector3d p_world = world_from_target * q;
  const Eigen::Matrix3d r_hand_t = world_from_hand.linear().transpose();
  const Eigen::Vector3d p_hand = r_hand_t * (p_world - world_from_hand.translation());
  const Eigen::Matrix3d r_x_t = hand_from_cam.linear().transpose();
  const Eigen::Vector3d p_cam = r_x_t * (p_hand - hand_from_cam.translation());
  CornerJacobian out;
  out.in_front = p_cam.z() > 0.0;
  const Projected proj = ProjectWithJacobian(camera, p_cam);
  out.px = proj.px;
  out.d_intrinsics = proj.d_intrinsics;
  Eigen::Matrix<double, 3, 12> d_cam;
  // X = (R Exp(w), t + dt): p_cam = Exp(-w) R^T (p_hand - t) -> d/dw = [p_cam]x, d/dt = -R^T.
  d_cam.block<3, 3>(0, 0) = Skew(p_cam);
  d_cam.block<3, 3>(0, 3) = -r_x_t;
  // W = (R_W Exp(v), t_W + ds): d p_world / dv = -R_W [q]x, d / ds = I.
  const Eigen::Matrix3d d_cam_d_world = r_x_t * r_hand_t;
  d_cam.block<3, 3>(0, 6) = -d_cam_d_world * world_from_target.linear() * Skew(q);
  d_cam.block<3, 3>(0, 9) = d_cam_d_world;
  out.d_pose = proj.d_point * d_cam;
  return out;
}

Pose Retract(const Pose& pose, const Eigen::Vector3d& w, const Eigen::Vector3d& dt) {
  return MakePose(pose.linear() * ExpSO3(w), pose.translation() + dt);
}

CameraIntrinsics RetractCamera(const CameraIntrinsics& c, const Eigen::Matrix<double, 6, 1>& d) {
  CameraIntrinsics out = c;
  out.fx_px += d[0];
  out.fy_px += d[1];
  out.cx_px += d[2];
  out.cy_px += d[3];
  out.distortion[0] += d[4];
  out.distortion[1] += d[5];
  return out;
}

struct State {
  Pose x, w;
  CameraIntrinsics camera;
};

// IRLS weight of a corner with squared pixel error s, and its robust cost rho(s).
void Robust(const ReprojectionOptions& o, double s, double* weight, double* rho) {
  const double c = o.loss_scale_px;
  switch (o.loss) {
    case RobustLoss::kNone:
      *weight = 1.0;
      *rho = s;
      return;
    case RobustLoss::kHuber: {
      const double e = std::sqrt(s);
      *weight = e <= c ? 1.0 : c / e;
      *rho = e <= c ? s : 2.0 * c * e - c * c;
      return;
    }
    case RobustLoss::kCauchy:
      *weight = 1.0 / (1.0 + s / (c * c));
      *rho = c * c * std::log1p(s / (c * c));
      return;
  }
}

struct Evaluation {
  bool ok = true;        // every corner in front of the camera
  double cost = 0.0;     // sum of rho
  double sum_sq = 0.0;   // sum of squared pixel errors (unweighted)
  double weighted_sq = 0.0;  // sum of weight * squared error
  std::size_t corners = 0;
  Eigen::MatrixXd normal;  // sum w J^T J
  Eigen::VectorXd gradient;  // sum w J^T e
};

Evaluation Evaluate(const CornerDataset& data, const std::vector<Pose>& world_from_hand,
                    const State& s, const ReprojectionOptions& o, bool jacobians) {
  const int n = kReprojectionPoseParams + (o.refine_intrinsics ? kReprojectionIntrinsicParams : 0);
  Evaluation ev;
  if (jacobians) {
    ev.normal = Eigen::MatrixXd::Zero(n, n);
    ev.gradient = Eigen::VectorXd::Zero(n);
  }
  Eigen::Matrix<double, 2, Eigen::Dynamic> j(2, n);
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    const CornerSample& sample = data.samples[i];
    for (std::size_t k = 0; k < data.points_in_target.size(); ++k) {
      const CornerJacobian c =
          CornerModel(s.camera, world_from_hand[i], s.x, s.w, data.points_in_target[k]);
      if (!c.in_front) {
        ev.ok = false;
        return ev;
      }
      const Eigen::Vector2d e = c.px - sample.corners_px[k];
      const double sq = e.squaredNorm();
      double weight = 1.0, rho = sq;
      Robust(o, sq, &weight, &rho);
      ev.cost += rho;
      ev.sum_sq += sq;
      ev.weighted_sq += weight * sq;
      ++ev.corners;
      if (!jacobians) continue;
      j.leftCols<12>() = c.d_pose;
      if (o.refine_intrinsics) j.rightCols<6>() = c.d_intrinsics;
      ev.normal.noalias() += weight * j.transpose() * j;
      ev.gradient.noalias() += weight * j.transpose() * e;
    }
  }
  return ev;
}

State Step(const State& s, const Eigen::VectorXd& d, bool refine_intrinsics) {
  State out;
  out.x = Retract(s.x, d.segment<3>(0), d.segment<3>(3));
  out.w = Retract(s.w, d.segment<3>(6), d.segment<3>(9));
  out.camera = refine_intrinsics ? RetractCamera(s.camera, d.segment<6>(12)) : s.camera;
  return out;
}

InputCheck CheckCorners(const CornerDataset& data, const std::vector<PoseSample>& poses,
                        const SolverOptions& options) {
  InputCheck check;
  std::string why;
  if (!options.reprojection.IsValid(&why)) {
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
    if (s.corners_px.size() != data.points_in_target.size()) {
      check.status = SolveStatus::kInvalidInput;
      check.message = "sample " + s.id + ": " + std::to_string(s.corners_px.size()) +
                      " corner pixels for " + std::to_string(data.points_in_target.size()) +
                      " model points (every corner must be detected, in model order)";
      return check;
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

}  // namespace

const char* ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone: return "none";
    case RobustLoss::kHuber: return "huber";
    case RobustLoss::kCauchy: return "cauchy";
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
  else if (!(step_tolerance > 0.0))
    os << "step_tolerance must be > 0, got " << step_tolerance;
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
  const CornerJacobian c =
      CornerModel(camera, world_from_hand, hand_from_cam, world_from_target, point_in_target);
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
    for (const Eigen::Vector3d& q : data.points_in_target) {
      const Eigen::Matrix<double, 2, 12> j =
          CornerModel(data.camera, world_from_hand, hand_from_cam, world_from_target, q).d_pose;
      normal.noalias() += j.transpose() * j;
    }
  }
  return normal;
}

HandEyeResult SolveReprojection(const CornerDataset& data, const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ReprojectionOptions& o = options.reprojection;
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

  // Initialisation: the closed-form solution with the lower reprojection cost.
  State state;
  double best_cost = std::numeric_limits<double>::infinity();
  std::string init_name, init_failures;
  for (const HandEyeResult& init : {SolvePark(poses, options), SolveTsai(poses, options)}) {
    if (!init.usable()) {
      init_failures += init.method + ": " + init.message + "; ";
      continue;
    }
    State candidate{init.camera_mount(), init.target_mount(), data.camera};
    const Evaluation ev = Evaluate(data, world_from_hand, candidate, o, false);
    if (ev.ok && ev.cost < best_cost) {
      best_cost = ev.cost;
      state = candidate;
      init_name = init.method;
    }
  }
  if (init_name.empty()) {
    result.status = SolveStatus::kDegenerate;
    result.message = "no closed-form initialisation with every corner in front of the camera (" +
                     init_failures + ")";
    return result;
  }

  const bool intr = o.refine_intrinsics;
  const int n = kReprojectionPoseParams + (intr ? kReprojectionIntrinsicParams : 0);
  Evaluation ev = Evaluate(data, world_from_hand, state, o, true);
  double lambda = 1e-4;
  bool converged = false;
  int iteration = 0;
  for (; iteration < o.max_iterations && !converged; ++iteration) {
    Eigen::MatrixXd damped = ev.normal;
    const double max_diag = ev.normal.diagonal().maxCoeff();
    bool accepted = false;
    while (!accepted && lambda < 1e12) {
      for (int p = 0; p < n; ++p)
        damped(p, p) = ev.normal(p, p) + lambda * std::max(ev.normal(p, p), 1e-12 * max_diag);
      const Eigen::VectorXd delta = damped.ldlt().solve(-ev.gradient);
      if (!delta.allFinite()) break;
      const State trial = Step(state, delta, intr);
      Evaluation trial_ev = Evaluate(data, world_from_hand, trial, o, true);
      if (trial_ev.ok && trial_ev.cost <= ev.cost) {
        // Converged when the step no longer moves the pose (radians and metres at the scale of a
        // hand-eye set-up) or the cost stops decreasing in the last digits.
        converged = delta.head<12>().lpNorm<Eigen::Infinity>() < o.step_tolerance ||
                    ev.cost - trial_ev.cost <= 1e-15 * ev.cost;
        state = trial;
        ev = std::move(trial_ev);
        lambda = std::max(lambda * 0.3, 1e-12);
        accepted = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) {
      converged = true;  // no decrease possible: at the minimum to rounding
      break;
    }
  }

  std::ostringstream msg;
  msg << "maximum-likelihood reprojection fit over " << ev.corners << " corners (loss "
      << ToString(o.loss) << ", initialised by " << init_name << "), RMS "
      << std::sqrt(ev.sum_sq / static_cast<double>(ev.corners)) << " px";
  if (intr) {
    msg << "; refined intrinsics fx " << state.camera.fx_px << " fy " << state.camera.fy_px
        << " cx " << state.camera.cx_px << " cy " << state.camera.cy_px << " k1 "
        << state.camera.distortion[0] << " k2 " << state.camera.distortion[1];
  }
  FinishResult(poses, state.x, converged ? SolveStatus::kConverged : SolveStatus::kMaxIterations,
               msg.str(), options, &result);
  if (!result.usable()) return result;
  if (options.setup == Setup::kEyeInHand)
    result.base_from_target = state.w;
  else
    result.flange_from_target = state.w;
  result.iterations = iteration;
  result.reprojection_rms_px = std::sqrt(ev.sum_sq / static_cast<double>(ev.corners));

  // Uncertainty: sigma^2 (J^T W J)^-1 at the optimum, sigma^2 from the (weighted) residuals.
  MountUncertainty& u = result.uncertainty;
  u.dof = static_cast<int>(2 * ev.corners) - n;
  if (u.dof <= 0) {
    u.message = "too few corners for a noise estimate";
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(ev.normal);
    const double min_eig = eig.eigenvalues().minCoeff(), max_eig = eig.eigenvalues().maxCoeff();
    if (eig.info() != Eigen::Success || !(min_eig > 1e-14 * max_eig)) {
      u.message = "the information matrix is singular (a parameter is not observable)";
    } else {
      const double sigma2 = ev.weighted_sq / u.dof;
      const Eigen::MatrixXd cov = sigma2 * eig.eigenvectors() *
                                  eig.eigenvalues().cwiseInverse().asDiagonal() *
                                  eig.eigenvectors().transpose();
      u.available = true;
      u.message = "sigma^2 (J^T J)^-1 at the optimum, sigma from the residuals";
      u.covariance = cov.topLeftCorner<6, 6>();
      u.rotation_sigma_deg = std::sqrt(u.covariance.topLeftCorner<3, 3>().trace()) * kDegPerRad;
      u.translation_sigma_m = std::sqrt(u.covariance.bottomRightCorner<3, 3>().trace());
      u.rotation_axis_sigma_deg =
          u.covariance.diagonal().head<3>().cwiseSqrt() * kDegPerRad;
      u.translation_axis_sigma_m = u.covariance.diagonal().tail<3>().cwiseSqrt();
      u.noise_sigma = std::sqrt(sigma2);
      u.noise_unit = "px";
    }
  }
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace handeye
