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
  Eigen::Matrix<double, 2, 3> d_cam_point;  // d pixel / d p_cam
  Eigen::Vector3d p_cam;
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
  out.d_cam_point = proj.d_point;
  out.p_cam = p_cam;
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

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Right Jacobian of SO(3): Exp(a + d) = Exp(a) Exp(Jr(a) d) to first order.
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& a) {
  const double theta = a.norm();
  const Eigen::Matrix3d k = Skew(a);
  if (theta < 1e-8) return Eigen::Matrix3d::Identity() - 0.5 * k;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(theta)) / t2 * k +
         (theta - std::sin(theta)) / (t2 * theta) * k * k;
}

// The unknowns. `station` (robot pose noise model only): per image, the correction
// (a [rad], b [m]) of its robot pose, world_from_hand_i -> world_from_hand_i * (Exp(a), b).
struct State {
  Pose x, w;
  CameraIntrinsics camera;
  std::vector<Vector6d> station;
};

// Gaussian prior on the station corrections d = (a, b) in cost units (px^2): cost += d^T P d with
// P = sigma_px^2 Sigma^-1, Sigma the covariance of the robot's pose error (diagonal for the
// isotropic and per-axis models).
struct StationPrior {
  Matrix6d information = Matrix6d::Zero();
};

Pose StationCorrection(const Vector6d& d) { return MakePose(ExpSO3(d.head<3>()), d.tail<3>()); }

// The robot pose with its station correction, in the frame of ReprojectionOptions.
Pose CorrectedHand(const Pose& world_from_hand, const Vector6d& d, RobotNoiseFrame frame) {
  const Pose c = StationCorrection(d);
  return frame == RobotNoiseFrame::kHand ? Pose(world_from_hand * c) : Pose(c * world_from_hand);
}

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

// Cost, and (half) gradient and Gauss-Newton matrix of the global parameters (X, W, intrinsics),
// with, when the stations are modelled, the per-image blocks that the Schur complement needs:
// cross = sum w J_g^T J_s, local = sum w J_s^T J_s + prior, local_gradient = sum w J_s^T e + prior.
struct Evaluation {
  bool ok = true;        // every corner in front of the camera
  double cost = 0.0;     // sum of rho, plus the station prior
  double sum_sq = 0.0;   // sum of squared pixel errors (unweighted)
  double weighted_sq = 0.0;  // sum of weight * squared error
  std::size_t corners = 0;
  Eigen::MatrixXd normal;  // sum w J^T J
  Eigen::VectorXd gradient;  // sum w J^T e
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6>> cross;
  std::vector<Matrix6d> local;
  std::vector<Vector6d> local_gradient;
};

// out += x^T y for a 2 x A matrix x and a 2 x B matrix y (column-major data; out A x B,
// column-major), only out(a, b) with a <= b when `upper`: the per-corner accumulation of Evaluate,
// as plain loops (see there).
template <int A, int B>
inline void AddRowPairProduct(const double* x, const double* y, double* out, bool upper) {
  for (int b = 0; b < B; ++b) {
    const double y0 = y[2 * b], y1 = y[2 * b + 1];
    const int rows = upper ? b + 1 : A;
    for (int a = 0; a < rows; ++a) out[b * A + a] += x[2 * a] * y0 + x[2 * a + 1] * y1;
  }
}

Evaluation Evaluate(const CornerDataset& data, const std::vector<Pose>& world_from_hand,
                    const State& s, const ReprojectionOptions& o, const StationPrior& prior,
                    bool jacobians) {
  const int n = kReprojectionPoseParams + (o.refine_intrinsics ? kReprojectionIntrinsicParams : 0);
  const bool stations = !s.station.empty();
  Evaluation ev;
  if (jacobians) {
    ev.normal = Eigen::MatrixXd::Zero(n, n);
    ev.gradient = Eigen::VectorXd::Zero(n);
    if (stations) {
      ev.cross.assign(data.samples.size(), Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(n, 6));
      ev.local.assign(data.samples.size(), Matrix6d::Zero());
      ev.local_gradient.assign(data.samples.size(), Vector6d::Zero());
    }
  }
  // The global parameters are 12 pose parameters and, when refined, 6 intrinsics: the per-corner
  // products accumulate into fixed-size blocks (pose x pose, pose x intrinsics, intrinsics x
  // intrinsics, and their gradient and cross parts), only the upper triangle of the symmetric
  // ones, by the plain loops of AddRowPairProduct, and are assembled into ev.normal once. A
  // dynamic 2 x 18 product per corner spent most of its time in loop set-up; Eigen's fixed-size
  // expressions, inlined in Release, are a chain of small calls at the sanitizer build's -O1,
  // each with an instrumented stack frame.
  using Matrix12d = Eigen::Matrix<double, 12, 12>;
  using Matrix12x6 = Eigen::Matrix<double, 12, 6>;
  Matrix12d n_pp = Matrix12d::Zero();
  Matrix12x6 n_pi = Matrix12x6::Zero(), cross_p = Matrix12x6::Zero();
  Matrix6d n_ii = Matrix6d::Zero(), cross_i = Matrix6d::Zero();
  Eigen::Matrix<double, 12, 1> g_p = Eigen::Matrix<double, 12, 1>::Zero();
  Vector6d g_i = Vector6d::Zero();
  Eigen::Matrix<double, 2, 6> js;
  const Eigen::Matrix3d r_x_t = s.x.linear().transpose();
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    const CornerSample& sample = data.samples[i];
    Pose hand = world_from_hand[i];
    Eigen::Matrix3d jr = Eigen::Matrix3d::Identity(), r_d_t = Eigen::Matrix3d::Identity();
    if (stations) {
      const Vector6d& st = s.station[i];
      hand = CorrectedHand(hand, st, o.robot_noise_frame);
      jr = RightJacobianSO3(st.head<3>());
      r_d_t = StationCorrection(st).linear().transpose();
      ev.cost += st.dot(prior.information * st);
      if (jacobians) {
        ev.local[i] = prior.information;
        ev.local_gradient[i] = prior.information * st;
      }
    }
    if (stations && jacobians) {
      cross_p.setZero();
      cross_i.setZero();
    }
    for (std::size_t k = 0; k < sample.corners_px.size(); ++k) {
      const CornerJacobian c = CornerModel(s.camera, hand, s.x, s.w, data.points_in_target[sample.ModelIndex(k)]);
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
      const Eigen::Matrix<double, 2, 12> wp = weight * c.d_pose;
      AddRowPairProduct<12, 12>(wp.data(), c.d_pose.data(), n_pp.data(), true);
      AddRowPairProduct<12, 1>(wp.data(), e.data(), g_p.data(), false);
      Eigen::Matrix<double, 2, 6> wi = Eigen::Matrix<double, 2, 6>::Zero();
      if (o.refine_intrinsics) {
        wi = weight * c.d_intrinsics;
        AddRowPairProduct<12, 6>(wp.data(), c.d_intrinsics.data(), n_pi.data(), false);
        AddRowPairProduct<6, 6>(wi.data(), c.d_intrinsics.data(), n_ii.data(), true);
        AddRowPairProduct<6, 1>(wi.data(), e.data(), g_i.data(), false);
      }
      if (!stations) continue;
      // Station correction in the hand frame: p_hand' = Exp(-a') R_D^T (p_hand - b), p_cam =
      // R_x^T (p_hand' - t_x), with R_D <- R_D Exp(a') and Exp(a + da) = Exp(a) Exp(Jr(a) da).
      // In the world frame: p_hand' = R_H^T (y - t_H), y = Exp(-a') R_D^T (p_world - b), so the
      // same with y = H p_hand' in place of p_hand' and R_H^T in front.
      const Eigen::Matrix<double, 2, 3> d_hand = c.d_cam_point * r_x_t;
      if (o.robot_noise_frame == RobotNoiseFrame::kHand) {
        js.leftCols<3>() = d_hand * Skew(s.x * c.p_cam) * jr;
        js.rightCols<3>() = -d_hand * r_d_t;
      } else {
        const Eigen::Matrix<double, 2, 3> d_y = d_hand * world_from_hand[i].linear().transpose();
        js.leftCols<3>() = d_y * Skew(world_from_hand[i] * (s.x * c.p_cam)) * jr;
        js.rightCols<3>() = -d_y * r_d_t;
      }
      AddRowPairProduct<12, 6>(wp.data(), js.data(), cross_p.data(), false);
      if (o.refine_intrinsics) AddRowPairProduct<6, 6>(wi.data(), js.data(), cross_i.data(), false);
      const Eigen::Matrix<double, 2, 6> wjs = weight * js;
      AddRowPairProduct<6, 6>(wjs.data(), js.data(), ev.local[i].data(), false);
      AddRowPairProduct<6, 1>(wjs.data(), e.data(), ev.local_gradient[i].data(), false);
    }
    if (stations && jacobians) {
      ev.cross[i].topRows<12>() = cross_p;
      if (o.refine_intrinsics) ev.cross[i].bottomRows<6>() = cross_i;
    }
  }
  if (jacobians) {
    ev.normal.topLeftCorner<12, 12>() = n_pp.selfadjointView<Eigen::Upper>();
    ev.gradient.head<12>() = g_p;
    if (o.refine_intrinsics) {
      ev.normal.topRightCorner<12, 6>() = n_pi;
      ev.normal.bottomLeftCorner<6, 12>() = n_pi.transpose();
      ev.normal.bottomRightCorner<6, 6>() = n_ii.selfadjointView<Eigen::Upper>();
      ev.gradient.tail<6>() = g_i;
    }
  }
  return ev;
}

// The Gauss-Newton matrix of the global parameters with the stations eliminated (Schur
// complement): normal - sum cross local^-1 cross^T, and the matching gradient. `damping`
// (Marquardt, relative to the diagonal) is applied to both blocks before the elimination.
struct Reduced {
  Eigen::MatrixXd normal;
  Eigen::VectorXd gradient;
  std::vector<Matrix6d> local_inverse;
};

void Damp(double lambda, Eigen::Ref<Eigen::MatrixXd> m, double max_diag) {
  for (Eigen::Index p = 0; p < m.rows(); ++p)
    m(p, p) += lambda * std::max(m(p, p), 1e-12 * max_diag);
}

Reduced Reduce(const Evaluation& ev, double lambda) {
  Reduced r;
  r.normal = ev.normal;
  r.gradient = ev.gradient;
  const double max_diag = ev.normal.diagonal().maxCoeff();
  if (lambda > 0.0) Damp(lambda, r.normal, max_diag);
  for (std::size_t i = 0; i < ev.local.size(); ++i) {
    Eigen::MatrixXd local = ev.local[i];
    if (lambda > 0.0) Damp(lambda, local, local.diagonal().maxCoeff());
    const Matrix6d inv = local.ldlt().solve(Eigen::MatrixXd::Identity(6, 6));
    r.local_inverse.push_back(inv);
    r.normal.noalias() -= ev.cross[i] * inv * ev.cross[i].transpose();
    r.gradient.noalias() -= ev.cross[i] * (inv * ev.local_gradient[i]);
  }
  return r;
}

// The state after the global step `dg`, the stations following by back-substitution.
State Step(const State& s, const Eigen::VectorXd& dg, const Evaluation& ev, const Reduced& reduced,
           bool refine_intrinsics) {
  State out;
  out.x = Retract(s.x, dg.segment<3>(0), dg.segment<3>(3));
  out.w = Retract(s.w, dg.segment<3>(6), dg.segment<3>(9));
  out.camera = refine_intrinsics ? RetractCamera(s.camera, dg.segment<6>(12)) : s.camera;
  out.station = s.station;
  for (std::size_t i = 0; i < out.station.size(); ++i)
    out.station[i] -= reduced.local_inverse[i] *
                      (ev.local_gradient[i] + ev.cross[i].transpose() * dg);
  return out;
}

// Levenberg-Marquardt from `state` (updated) to the minimum of the cost under `prior`; `ev` is
// the evaluation at the returned state. Returns whether it converged (else max_iterations).
bool Fit(const CornerDataset& data, const std::vector<Pose>& world_from_hand,
         const ReprojectionOptions& o, const StationPrior& prior, State* state, Evaluation* ev,
         int* iterations) {
  *ev = Evaluate(data, world_from_hand, *state, o, prior, true);
  double lambda = 1e-4;
  bool converged = false;
  int iteration = 0;
  for (; iteration < o.max_iterations && !converged; ++iteration) {
    bool accepted = false;
    while (!accepted && lambda < 1e12) {
      const Reduced reduced = Reduce(*ev, lambda);
      const Eigen::VectorXd delta = reduced.normal.ldlt().solve(-reduced.gradient);
      if (!delta.allFinite()) break;
      const State trial = Step(*state, delta, *ev, reduced, o.refine_intrinsics);
      Evaluation trial_ev = Evaluate(data, world_from_hand, trial, o, prior, true);
      if (trial_ev.ok && trial_ev.cost <= ev->cost) {
        // Converged when the step no longer moves the pose (radians and metres at the scale of a
        // hand-eye set-up) or the cost stops decreasing in the last digits.
        converged = delta.head<12>().lpNorm<Eigen::Infinity>() < o.step_tolerance ||
                    ev->cost - trial_ev.cost <= 1e-15 * ev->cost;
        *state = trial;
        *ev = std::move(trial_ev);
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
  *iterations += iteration;
  return converged;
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
    for (std::size_t k = 0; k < (s.point_ids.empty() ? data.points_in_target.size() : s.point_ids.size()); ++k) {
      const Eigen::Vector3d& q = data.points_in_target[s.ModelIndex(k)];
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
    State candidate{init.camera_mount(), init.target_mount(), data.camera, {}};
    const Evaluation ev = Evaluate(data, world_from_hand, candidate, o, {}, false);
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
  const int m = static_cast<int>(data.samples.size());
  Evaluation ev;
  int iteration = 0;
  bool converged = Fit(data, world_from_hand, o, {}, &state, &ev, &iteration);

  // Robot pose noise: estimate the pixel variance s2 and the covariance Sigma of the station
  // corrections by empirical Bayes (type-II maximum likelihood). Isotropic and per-axis models:
  // MacKay's fixed point s2 = sum w|e|^2 / (2N - gamma_px), and per variance group g (rotation and
  // translation; or each axis) var_g = sum_i |d_ig|^2 / gamma_g, where gamma_g = (components of g)
  // - tr(P_g C) is the number of those parameters the data determine (C = H^-1, the posterior
  // covariance over s2) and gamma_px the rest of the 12 + 6m unknowns. Full covariance: the EM
  // update Sigma = (1/m) sum_i (d_i d_i^T + s2 C_ii), same s2. Started from the spread of the
  // per-image PnP poses about the pixel-only fit, an upper bound on the robot's error.
  double s2 = ev.weighted_sq / std::max(1.0, 2.0 * static_cast<double>(ev.corners) - n);
  double pixel_dof = 2.0 * static_cast<double>(ev.corners) - n;
  Matrix6d sigma = Matrix6d::Zero();  // covariance of the robot's pose error (rad, m)
  StationPrior prior;
  int noise_iterations = 0;
  bool noise_converged = !o.robot_noise;
  // Floors keep the prior finite when a variance vanishes (noise-free data): far below any
  // real robot's error, and the noise-free optimum (every correction zero) does not depend on them.
  constexpr double kMinVariance = 1e-30;
  const bool full = o.robot_noise_model == RobotNoiseModel::kFullCovariance;
  // Variance group of each station component (isotropic: rotation 0, translation 1).
  std::array<int, 6> group{0, 0, 0, 1, 1, 1};
  if (o.robot_noise_model == RobotNoiseModel::kPerAxis) group = {0, 1, 2, 3, 4, 5};
  std::array<double, 6> fixed_variance{};  // > 0: a known level (ReprojectionOptions)
  for (int k = 0; k < 6; ++k) {
    const double sig = k < 3 ? o.robot_rotation_sigma_rad : o.robot_translation_sigma_m;
    fixed_variance[static_cast<std::size_t>(k)] = sig * sig;
  }
  const auto set_prior = [&]() {
    prior.information = s2 * sigma.ldlt().solve(Matrix6d::Identity());
    prior.information = 0.5 * (prior.information + prior.information.transpose()).eval();
  };
  if (o.robot_noise && converged) {
    Vector6d spread = Vector6d::Zero();
    for (std::size_t i = 0; i < data.samples.size(); ++i) {
      // The correction that would make image i's PnP pose agree with the pixel-only fit.
      const Pose x_cam = state.x * data.samples[i].cam_from_target;
      const Pose d = o.robot_noise_frame == RobotNoiseFrame::kHand
                         ? Pose(world_from_hand[i].inverse() * state.w * x_cam.inverse())
                         : Pose(state.w * x_cam.inverse() * world_from_hand[i].inverse());
      Vector6d v;
      v << LogSO3(d.linear()), d.translation();
      spread += v.cwiseAbs2();
    }
    // Per-group mean of the squared spread, on the diagonal.
    const auto group_mean = [&](const Vector6d& sq) {
      Vector6d sum = Vector6d::Zero(), count = Vector6d::Zero(), out;
      for (int k = 0; k < 6; ++k) {
        sum[group[k]] += sq[k];
        count[group[k]] += 1.0;
      }
      for (int k = 0; k < 6; ++k) {
        const double fixed = fixed_variance[static_cast<std::size_t>(k)];
        out[k] = fixed > 0.0 ? fixed : std::max(sum[group[k]] / count[group[k]], kMinVariance);
      }
      return out;
    };
    sigma = group_mean(spread / m).asDiagonal();
    s2 = std::max(s2, kMinVariance);
    state.station.assign(data.samples.size(), Vector6d::Zero());
    for (; noise_iterations < o.max_noise_iterations && !noise_converged && converged;
         ++noise_iterations) {
      set_prior();
      const Pose x_before = state.x;
      converged = Fit(data, world_from_hand, o, prior, &state, &ev, &iteration);
      const Reduced h = Reduce(ev, 0.0);
      const Eigen::MatrixXd h_inv = h.normal.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
      // Posterior covariance (over s2) of each station, and the sums the updates need.
      Vector6d trace = Vector6d::Zero(), sq = Vector6d::Zero();
      Matrix6d em = Matrix6d::Zero();
      double explained = 0.0;  // tr(P C) over every station: the parameters the prior determines
      for (int i = 0; i < m; ++i) {
        const Matrix6d li = h.local_inverse[i];
        const Matrix6d c = li + li * ev.cross[i].transpose() * h_inv * ev.cross[i] * li;
        const Vector6d& d = state.station[i];
        const Vector6d pc = (prior.information * c).diagonal();
        for (int k = 0; k < 6; ++k) {
          trace[group[k]] += pc[k];
          sq[group[k]] += d[k] * d[k];
        }
        explained += pc.sum();
        em += d * d.transpose() + s2 * c;
      }
      pixel_dof = std::max(1.0, 2.0 * static_cast<double>(ev.corners) - (n + 6.0 * m - explained));
      const double s2_new = std::max(ev.weighted_sq / pixel_dof, kMinVariance);
      Matrix6d sigma_new;
      if (full) {
        sigma_new = em / m;
        sigma_new = 0.5 * (sigma_new + sigma_new.transpose()).eval();
      } else {
        Vector6d count = Vector6d::Zero(), diag;
        for (int k = 0; k < 6; ++k) count[group[k]] += m;
        for (int k = 0; k < 6; ++k) {
          const double gamma = std::max(count[group[k]] - trace[group[k]], 1e-9);
          const double fixed = fixed_variance[static_cast<std::size_t>(k)];
          diag[k] = fixed > 0.0 ? fixed : std::max(sq[group[k]] / gamma, kMinVariance);
        }
        sigma_new = diag.asDiagonal();
      }
      const auto changed = [&](double a, double b) {
        return std::abs(a - b) > o.noise_tolerance * std::max(a, b) && std::max(a, b) > 1e3 * kMinVariance;
      };
      bool any_changed = changed(s2, s2_new);
      if (full) {
        any_changed = any_changed || (sigma_new - sigma).norm() > o.noise_tolerance * sigma.norm();
      } else {
        for (int k = 0; k < 6; ++k) any_changed = any_changed || changed(sigma(k, k), sigma_new(k, k));
      }
      // Also done when the refit moved X by less than settle_fraction of its 1-sigma: a variance
      // that keeps shrinking towards zero (an exact robot) changes nothing that is reported any more.
      Vector6d dx;
      dx << LogSO3(x_before.linear().transpose() * state.x.linear()),
          state.x.translation() - x_before.translation();
      const Matrix6d cov_x = s2 * h_inv.topLeftCorner<6, 6>();
      const double f2 = o.settle_fraction * o.settle_fraction;
      const bool x_settled = noise_iterations > 0 && dx.dot(cov_x.ldlt().solve(dx)) < f2;
      noise_converged = x_settled || !any_changed;
      s2 = s2_new;
      sigma = sigma_new;
    }
    // The final fit under the final estimates.
    set_prior();
    if (converged) converged = Fit(data, world_from_hand, o, prior, &state, &ev, &iteration);
  }
  // Per-axis RMS levels of the robot's estimated pose error (rotation rad, translation m).
  const double r2 = sigma.topLeftCorner<3, 3>().trace() / 3.0;
  const double t2 = sigma.bottomRightCorner<3, 3>().trace() / 3.0;

  std::ostringstream msg;
  msg << "maximum-likelihood reprojection fit over " << ev.corners << " corners (loss "
      << ToString(o.loss) << (o.robot_noise ? ", robot pose noise modelled" : "")
      << ", initialised by " << init_name << "), RMS "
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

  // Uncertainty: sigma^2 (J^T W J)^-1 at the optimum (the stations eliminated), sigma^2 from the
  // (weighted) residuals; with robot pose noise, the noise levels estimated above.
  MountUncertainty& u = result.uncertainty;
  u.dof = static_cast<int>(std::lround(pixel_dof));
  if (u.dof <= 0) {
    u.message = "too few corners for a noise estimate";
  } else {
    const Eigen::MatrixXd information = Reduce(ev, 0.0).normal;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
    const double min_eig = eig.eigenvalues().minCoeff(), max_eig = eig.eigenvalues().maxCoeff();
    if (eig.info() != Eigen::Success || !(min_eig > 1e-14 * max_eig)) {
      u.message = "the information matrix is singular (a parameter is not observable)";
    } else {
      const double sigma2 = o.robot_noise ? s2 : ev.weighted_sq / u.dof;
      const Eigen::MatrixXd cov = sigma2 * eig.eigenvectors() *
                                  eig.eigenvalues().cwiseInverse().asDiagonal() *
                                  eig.eigenvectors().transpose();
      u.available = true;
      std::ostringstream um;
      if (o.robot_noise) {
        um << "sigma^2 (J^T J)^-1 at the optimum, robot stations eliminated; noise estimated from "
              "the residuals (robot: " << ToString(o.robot_noise_model) << ", " << ToString(o.robot_noise_frame)
           << " frame): pixel " << std::sqrt(s2) << " px, robot rotation "
           << std::sqrt(r2) * kDegPerRad << " deg, robot translation " << 1e3 * std::sqrt(t2)
           << " mm per axis (" << noise_iterations << " refits"
           << (noise_converged ? "" : ", not converged") << ")";
      } else {
        um << "sigma^2 (J^T J)^-1 at the optimum, sigma from the residuals";
      }
      u.message = um.str();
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
