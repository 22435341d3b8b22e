#include "corner_problem.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "handeye/geometry/camera_jacobian.h"
#include "handeye/solvers/reprojection.h"

namespace handeye::corner_problem {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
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

// Right Jacobian of SO(3): Exp(a + d) = Exp(a) Exp(Jr(a) d) to first order.
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& a) {
  const double theta = a.norm();
  const Eigen::Matrix3d k = Skew(a);
  if (theta < 1e-8) return Eigen::Matrix3d::Identity() - 0.5 * k;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(theta)) / t2 * k +
         (theta - std::sin(theta)) / (t2 * theta) * k * k;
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

// The global parameters are 12 pose parameters and, when refined, 6 intrinsics: the per-corner
// products accumulate into fixed-size blocks (pose x pose, pose x intrinsics, intrinsics x
// intrinsics, and their gradient and cross parts), only the upper triangle of the symmetric
// ones, by the plain loops of AddRowPairProduct, and are assembled into Evaluation::normal once.
// A dynamic 2 x 18 product per corner spends most of its time in loop set-up; Eigen's fixed-size
// expressions, inlined in Release, are a chain of small calls at the sanitizer build's -O1, each
// with an instrumented stack frame.
struct Blocks {
  Eigen::Matrix<double, 12, 12> n_pp = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 6> n_pi = Eigen::Matrix<double, 12, 6>::Zero();
  Matrix6d n_ii = Matrix6d::Zero();
  Eigen::Matrix<double, 12, 1> g_p = Eigen::Matrix<double, 12, 1>::Zero();
  Vector6d g_i = Vector6d::Zero();
  // Of the image being accumulated: global x station.
  Eigen::Matrix<double, 12, 6> cross_p = Eigen::Matrix<double, 12, 6>::Zero();
  Matrix6d cross_i = Matrix6d::Zero();
};

// Jacobian of one corner's pixel by its image's station correction (a, b).
// Station correction in the hand frame: p_hand' = Exp(-a') R_D^T (p_hand - b), p_cam =
// R_x^T (p_hand' - t_x), with R_D <- R_D Exp(a') and Exp(a + da) = Exp(a) Exp(Jr(a) da).
// In the world frame: p_hand' = R_H^T (y - t_H), y = Exp(-a') R_D^T (p_world - b), so the
// same with y = H p_hand' in place of p_hand' and R_H^T in front.
Eigen::Matrix<double, 2, 6> StationJacobian(const CornerJacobian& c, const Pose& x,
                                            const Eigen::Matrix3d& r_x_t,
                                            const Pose& world_from_hand,
                                            const Eigen::Matrix3d& jr,
                                            const Eigen::Matrix3d& r_d_t, RobotNoiseFrame frame) {
  Eigen::Matrix<double, 2, 6> js;
  const Eigen::Matrix<double, 2, 3> d_hand = c.d_cam_point * r_x_t;
  if (frame == RobotNoiseFrame::kHand) {
    js.leftCols<3>() = d_hand * Skew(x * c.p_cam) * jr;
    js.rightCols<3>() = -d_hand * r_d_t;
  } else {
    const Eigen::Matrix<double, 2, 3> d_y = d_hand * world_from_hand.linear().transpose();
    js.leftCols<3>() = d_y * Skew(world_from_hand * (x * c.p_cam)) * jr;
    js.rightCols<3>() = -d_y * r_d_t;
  }
  return js;
}

// Adds one corner's weighted products; `js` (the station Jacobian) and the image's `local`
// blocks only when the stations are modelled.
void AddCorner(const CornerJacobian& c, const Eigen::Vector2d& e, double weight,
               bool refine_intrinsics, const Eigen::Matrix<double, 2, 6>* js, Blocks* b,
               Matrix6d* local, Vector6d* local_gradient) {
  const Eigen::Matrix<double, 2, 12> wp = weight * c.d_pose;
  AddRowPairProduct<12, 12>(wp.data(), c.d_pose.data(), b->n_pp.data(), true);
  AddRowPairProduct<12, 1>(wp.data(), e.data(), b->g_p.data(), false);
  Eigen::Matrix<double, 2, 6> wi = Eigen::Matrix<double, 2, 6>::Zero();
  if (refine_intrinsics) {
    wi = weight * c.d_intrinsics;
    AddRowPairProduct<12, 6>(wp.data(), c.d_intrinsics.data(), b->n_pi.data(), false);
    AddRowPairProduct<6, 6>(wi.data(), c.d_intrinsics.data(), b->n_ii.data(), true);
    AddRowPairProduct<6, 1>(wi.data(), e.data(), b->g_i.data(), false);
  }
  if (!js) return;
  AddRowPairProduct<12, 6>(wp.data(), js->data(), b->cross_p.data(), false);
  if (refine_intrinsics) AddRowPairProduct<6, 6>(wi.data(), js->data(), b->cross_i.data(), false);
  const Eigen::Matrix<double, 2, 6> wjs = weight * *js;
  AddRowPairProduct<6, 6>(wjs.data(), js->data(), local->data(), false);
  AddRowPairProduct<6, 1>(wjs.data(), e.data(), local_gradient->data(), false);
}

// The evaluation with its normal equations sized for the parameters (and stations) of `o`.
Evaluation EmptyEvaluation(std::size_t images, const ReprojectionOptions& o, bool stations,
                           bool jacobians) {
  const int n = kReprojectionPoseParams + (o.refine_intrinsics ? kReprojectionIntrinsicParams : 0);
  Evaluation ev;
  if (!jacobians) return ev;
  ev.normal = Eigen::MatrixXd::Zero(n, n);
  ev.gradient = Eigen::VectorXd::Zero(n);
  if (stations) {
    ev.cross.assign(images, Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(n, 6));
    ev.local.assign(images, Matrix6d::Zero());
    ev.local_gradient.assign(images, Vector6d::Zero());
  }
  return ev;
}

void Assemble(const Blocks& b, bool refine_intrinsics, Evaluation* ev) {
  ev->normal.topLeftCorner<12, 12>() = b.n_pp.selfadjointView<Eigen::Upper>();
  ev->gradient.head<12>() = b.g_p;
  if (refine_intrinsics) {
    ev->normal.topRightCorner<12, 6>() = b.n_pi;
    ev->normal.bottomLeftCorner<6, 12>() = b.n_pi.transpose();
    ev->normal.bottomRightCorner<6, 6>() = b.n_ii.selfadjointView<Eigen::Upper>();
    ev->gradient.tail<6>() = b.g_i;
  }
}

void Damp(double lambda, Eigen::Ref<Eigen::MatrixXd> m, double max_diag) {
  for (Eigen::Index p = 0; p < m.rows(); ++p)
    m(p, p) += lambda * std::max(m(p, p), 1e-12 * max_diag);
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

}  // namespace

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
  const ProjectionJacobian proj = ProjectWithJacobian(camera, p_cam);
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

Pose StationCorrection(const Vector6d& d) { return MakePose(ExpSO3(d.head<3>()), d.tail<3>()); }

// The robot pose with its station correction, in the frame of ReprojectionOptions.
Pose CorrectedHand(const Pose& world_from_hand, const Vector6d& d, RobotNoiseFrame frame) {
  const Pose c = StationCorrection(d);
  return frame == RobotNoiseFrame::kHand ? Pose(world_from_hand * c) : Pose(c * world_from_hand);
}

Evaluation Evaluate(const CornerDataset& data, const std::vector<Pose>& world_from_hand,
                    const State& s, const ReprojectionOptions& o, const StationPrior& prior,
                    bool jacobians) {
  const bool stations = !s.station.empty();
  Evaluation ev = EmptyEvaluation(data.samples.size(), o, stations, jacobians);
  Blocks blocks;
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
        blocks.cross_p.setZero();
        blocks.cross_i.setZero();
      }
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
      if (stations) {
        js = StationJacobian(c, s.x, r_x_t, world_from_hand[i], jr, r_d_t, o.robot_noise_frame);
        AddCorner(c, e, weight, o.refine_intrinsics, &js, &blocks, &ev.local[i],
                  &ev.local_gradient[i]);
      } else {
        AddCorner(c, e, weight, o.refine_intrinsics, nullptr, &blocks, nullptr, nullptr);
      }
    }
    if (stations && jacobians) {
      ev.cross[i].topRows<12>() = blocks.cross_p;
      if (o.refine_intrinsics) ev.cross[i].bottomRows<6>() = blocks.cross_i;
    }
  }
  if (jacobians) Assemble(blocks, o.refine_intrinsics, &ev);
  return ev;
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

}  // namespace handeye::corner_problem
