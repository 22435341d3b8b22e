// AX = ZB on absolute poses (robot_world.h, docs/METHOD_ROBOT_WORLD.md): the closed-form start and
// the maximum-likelihood fit with its noise levels and covariance. Every loop over the stations
// accumulates fixed-size sums, so time is O(n) and no memory grows with n beyond the residuals.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "handeye/solvers/robot_world.h"

namespace handeye {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Vector12d = Eigen::Matrix<double, 12, 1>;
using Jacobian = Eigen::Matrix<double, 3, 12>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Inverse of the left Jacobian of SO(3): Log(Exp(d) Exp(e)) = e + Jl^-1(e) d to first order.
Eigen::Matrix3d InverseLeftJacobian(const Eigen::Vector3d& e) {
  const double theta = e.norm();
  const Eigen::Matrix3d k = Skew(e);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * k + (1.0 / 12.0) * k * k;
  const double c = 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * k + c * k * k;
}

// The RMS camera-to-target distance: the length scale of the translation tolerances and floors.
double LengthScale(const std::vector<Pose>& cam_from_target) {
  double sum = 0.0;
  for (const Pose& c : cam_from_target) sum += c.translation().squaredNorm();
  const double scale = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, cam_from_target.size())));
  return scale > 0.0 ? scale : 1.0;
}

// One station's residual and, when asked, its Jacobian by (w, dt, v, ds).
struct StationTerms {
  Eigen::Vector3d e_r, e_t;
  Jacobian j_r, j_t;
};

StationTerms Station(const Pose& hand, const Pose& cam, const Eigen::Matrix3d& r_x_t,
                     const Eigen::Vector3d& t_x, const Pose& w, bool jacobians,
                     bool zero_residual = false) {
  StationTerms s;
  const Eigen::Matrix3d m = r_x_t * hand.linear().transpose();  // world -> camera rotation
  const Eigen::Matrix3d r_p = m * w.linear();
  const Eigen::Vector3d t_p = m * (w.translation() - hand.translation()) - r_x_t * t_x;
  s.e_r = zero_residual ? Eigen::Vector3d::Zero() : LogSO3(r_p.transpose() * cam.linear());
  s.e_t = zero_residual ? Eigen::Vector3d::Zero() : Eigen::Vector3d(cam.translation() - t_p);
  if (!jacobians) return s;
  const Eigen::Matrix3d jinv = InverseLeftJacobian(s.e_r);
  s.j_r.setZero();
  s.j_r.block<3, 3>(0, 0) = jinv * r_p.transpose();
  s.j_r.block<3, 3>(0, 6) = -jinv;
  s.j_t.setZero();
  s.j_t.block<3, 3>(0, 0) = -Skew(t_p);
  s.j_t.block<3, 3>(0, 3) = r_x_t;
  s.j_t.block<3, 3>(0, 9) = -m;
  return s;
}

// The noise variances of the model: the rotation residual's per axis, the translation residual's
// along each camera axis (x, y, z of the camera frame, where PnP's depth error is larger).
struct Variances {
  double r = 0.0;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// Sums over every station at (X, W): the rotation residuals as one group, the translation residuals
// per camera axis, each with its unweighted normal matrix and gradient.
struct Sums {
  double ssr_r = 0.0;                                // sum |e_r|^2
  Eigen::Vector3d ssr_t = Eigen::Vector3d::Zero();   // sum e_t(k)^2 per camera axis
  Matrix12d n_r = Matrix12d::Zero();                 // sum J_r^T J_r
  std::array<Matrix12d, 3> n_t{Matrix12d::Zero(), Matrix12d::Zero(), Matrix12d::Zero()};
  Vector12d g_r = Vector12d::Zero();                 // sum J_r^T e_r
  std::array<Vector12d, 3> g_t{Vector12d::Zero(), Vector12d::Zero(), Vector12d::Zero()};
  double Cost(const Variances& v) const { return ssr_r / v.r + (ssr_t.array() / v.t.array()).sum(); }
  Matrix12d Normal(const Variances& v) const {
    Matrix12d m = n_r / v.r;
    for (int k = 0; k < 3; ++k) m += n_t[k] / v.t[k];
    return m;
  }
  Vector12d Gradient(const Variances& v) const {
    Vector12d g = g_r / v.r;
    for (int k = 0; k < 3; ++k) g += g_t[k] / v.t[k];
    return g;
  }
};

Sums Accumulate(const std::vector<Pose>& hands, const std::vector<Pose>& cams, const Pose& x,
                const Pose& w, bool jacobians) {
  Sums sums;
  const Eigen::Matrix3d r_x_t = x.linear().transpose();
  for (std::size_t i = 0; i < hands.size(); ++i) {
    const StationTerms s = Station(hands[i], cams[i], r_x_t, x.translation(), w, jacobians);
    sums.ssr_r += s.e_r.squaredNorm();
    sums.ssr_t += s.e_t.cwiseAbs2();
    if (!jacobians) continue;
    // lazyProduct: coefficient-wise, not Eigen's blocked GEMM, which costs more than the 12x12
    // product itself at this size.
    sums.n_r.noalias() += s.j_r.transpose().lazyProduct(s.j_r);
    sums.g_r.noalias() += s.j_r.transpose().lazyProduct(s.e_r);
    for (int k = 0; k < 3; ++k) {
      sums.n_t[k].noalias() += s.j_t.row(k).transpose().lazyProduct(s.j_t.row(k));
      sums.g_t[k].noalias() += s.j_t.row(k).transpose() * s.e_t[k];
    }
  }
  return sums;
}

void Retract(const Vector12d& d, Pose* x, Pose* w) {
  *x = MakePose(x->linear() * ExpSO3(d.segment<3>(0)), x->translation() + d.segment<3>(3));
  *w = MakePose(w->linear() * ExpSO3(d.segment<3>(6)), w->translation() + d.segment<3>(9));
}

// Levenberg-Marquardt at fixed weights from (x, w) (updated). Returns whether it converged.
bool Minimise(const std::vector<Pose>& hands, const std::vector<Pose>& cams, const Variances& v,
              double length, const RobotWorldOptions& o, Pose* x, Pose* w,
              Sums* sums, int* iterations) {
  *sums = Accumulate(hands, cams, *x, *w, true);
  double lambda = 1e-6;
  for (int it = 0; it < o.max_iterations; ++it) {
    ++*iterations;
    const Matrix12d normal = sums->Normal(v);
    const Vector12d gradient = sums->Gradient(v);
    const double cost = sums->Cost(v);
    const double max_diag = normal.diagonal().maxCoeff();
    bool accepted = false;
    while (!accepted && lambda < 1e12) {
      Matrix12d damped = normal;
      for (int p = 0; p < 12; ++p) damped(p, p) += lambda * std::max(normal(p, p), 1e-12 * max_diag);
      const Vector12d delta = damped.ldlt().solve(-gradient);
      if (!delta.allFinite()) return false;
      Pose tx = *x, tw = *w;
      Retract(delta, &tx, &tw);
      const Sums trial = Accumulate(hands, cams, tx, tw, false);
      if (trial.Cost(v) <= cost) {
        const double rot_step = std::max(delta.segment<3>(0).lpNorm<Eigen::Infinity>(),
                                         delta.segment<3>(6).lpNorm<Eigen::Infinity>());
        const double trans_step = std::max(delta.segment<3>(3).lpNorm<Eigen::Infinity>(),
                                           delta.segment<3>(9).lpNorm<Eigen::Infinity>());
        const bool small = rot_step < o.step_tolerance && trans_step < o.step_tolerance * length;
        const bool flat = cost - trial.Cost(v) <= 1e-15 * cost;
        *x = tx;
        *w = tw;
        *sums = Accumulate(hands, cams, *x, *w, true);
        lambda = std::max(lambda * 0.3, 1e-12);
        accepted = true;
        if (small || flat) return true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) return true;  // no decrease possible: at the minimum to rounding
  }
  return false;
}

}  // namespace

bool RobotWorldOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (max_iterations < 1)
    os << "max_iterations must be at least 1, got " << max_iterations;
  else if (max_noise_iterations < 1)
    os << "max_noise_iterations must be at least 1, got " << max_noise_iterations;
  else if (!(step_tolerance > 0.0) || !std::isfinite(step_tolerance))
    os << "step_tolerance must be finite and > 0, got " << step_tolerance;
  else if (!(noise_tolerance > 0.0) || !std::isfinite(noise_tolerance))
    os << "noise_tolerance must be finite and > 0, got " << noise_tolerance;
  else if (!(rotation_sigma_rad >= 0.0) || !std::isfinite(rotation_sigma_rad) ||
           !(translation_sigma_m >= 0.0) || !std::isfinite(translation_sigma_m))
    os << "rotation_sigma_rad and translation_sigma_m must be finite and >= 0 (0: estimated)";
  else if ((rotation_sigma_rad > 0.0) != (translation_sigma_m > 0.0))
    os << "give both known noise levels (rotation_sigma_rad and translation_sigma_m) or neither";
  else
    return true;
  if (why) *why = os.str();
  return false;
}

std::string RobotWorldNoiseText(const RobotWorldFit& fit) {
  std::ostringstream os;
  os << fit.rotation_sigma_rad * 180.0 / 3.14159265358979323846 << " deg per axis and ";
  if (fit.translation_per_axis)
    os << "(" << 1e3 * fit.translation_axis_sigma_m.x() << ", " << 1e3 * fit.translation_axis_sigma_m.y()
       << ", " << 1e3 * fit.translation_axis_sigma_m.z() << ") mm along the camera x, y, z";
  else
    os << 1e3 * fit.translation_sigma_m << " mm per axis";
  os << " (" << (fit.noise_estimated ? "estimated from the residuals" : "given") << ")";
  return os.str();
}

bool RobotWorldClosedForm(const std::vector<Pose>& world_from_hand,
                          const std::vector<Pose>& cam_from_target, Pose* hand_from_cam,
                          Pose* world_from_target, std::string* why) {
  const std::size_t n = world_from_hand.size();
  if (n < 3 || cam_from_target.size() != n) {
    *why = "the closed form needs at least 3 stations with a robot and a target pose each";
    return false;
  }
  // S = sum R_C^T (x) R_H: S vec(R) = vec(sum R_H R R_C) (vec column-major).
  Eigen::Matrix<double, 9, 9> s = Eigen::Matrix<double, 9, 9>::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Matrix3d& rh = world_from_hand[k].linear();
    const Eigen::Matrix3d& rc = cam_from_target[k].linear();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s.block<3, 3>(3 * i, 3 * j) += rc(j, i) * rh;
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>> svd(s, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (!(sv[0] > 0.0) || !(sv[1] < sv[0] * (1.0 - 1e-9))) {
    std::ostringstream os;
    os << "the rotations do not determine the mounts: the two largest singular values of the "
          "Kronecker sum are "
       << sv[0] << " and " << sv[1];
    *why = os.str();
    return false;
  }
  Eigen::Matrix3d r_x = Eigen::Map<const Eigen::Matrix3d>(svd.matrixV().col(0).data());
  if (r_x.determinant() < 0.0) r_x = -r_x;
  r_x = ProjectToSO3(r_x);
  Eigen::Matrix3d sum_w = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    sum_w += world_from_hand[k].linear() * r_x * cam_from_target[k].linear();
  const Eigen::Matrix3d r_w = ProjectToSO3(sum_w);
  // [R_H, -I] (t_X, t_W) = -(R_H R_X t_C + t_H), normal equations.
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  Vector6d rhs = Vector6d::Zero();
  Eigen::Matrix3d sum_rh = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Matrix3d& rh = world_from_hand[k].linear();
    const Eigen::Vector3d b =
        -(rh * (r_x * cam_from_target[k].translation()) + world_from_hand[k].translation());
    sum_rh += rh;
    rhs.head<3>() += rh.transpose() * b;
    rhs.tail<3>() -= b;
  }
  const double dn = static_cast<double>(n);
  normal.topLeftCorner<3, 3>() = dn * Eigen::Matrix3d::Identity();
  normal.bottomRightCorner<3, 3>() = dn * Eigen::Matrix3d::Identity();
  normal.topRightCorner<3, 3>() = -sum_rh.transpose();
  normal.bottomLeftCorner<3, 3>() = -sum_rh;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(normal);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()[0] > 1e-9 * eig.eigenvalues()[5])) {
    *why = "the robot rotations do not determine the translations (every rotation the same)";
    return false;
  }
  const Vector6d t = eig.eigenvectors() *
                     (eig.eigenvectors().transpose() * rhs).cwiseQuotient(eig.eigenvalues());
  *hand_from_cam = MakePose(r_x, t.head<3>());
  *world_from_target = MakePose(r_w, t.tail<3>());
  return true;
}

namespace {

// How the translation noise is modelled, by the number of stations n (docs/METHOD_ROBOT_WORLD.md):
// every level on its own needs more residuals of its kind than the parameters it determines, or
// the fit can zero that kind of residual and its level collapses.
enum class TranslationLevels {
  kPooled,     // n <= 4: one common scale for rotation and translation (3 n <= 12 parameters)
  kIsotropic,  // one translation level for the three camera axes (and for known levels)
  kPerAxis,    // n >= kPerAxisMinStations: one level per camera axis
};

// Per camera axis, n residuals against the 12 parameters: with few stations the iterated levels
// feed back (a small level weighs its axis up, the fit follows it, the level shrinks further).
// Measured over 1000 seeded trials per n (isotropic 0.5 mm noise): the smallest per-axis level was
// 0.025 of the true one at n = 7, 0.10 at 8, 0.20 at 10 and 12 (what sampling alone gives), so
// per-axis levels from 10 stations on (tests/solvers/robot_world_test.cpp checks n = 10 and 12).
constexpr int kPerAxisMinStations = 10;

TranslationLevels LevelsFor(std::size_t n, bool known) {
  if (known) return TranslationLevels::kIsotropic;
  if (3 * n <= 12) return TranslationLevels::kPooled;
  return n >= static_cast<std::size_t>(kPerAxisMinStations) ? TranslationLevels::kPerAxis
                                                             : TranslationLevels::kIsotropic;
}

// The noise levels and where the fit stands after the refits.
struct Levels {
  Variances v;
  TranslationLevels model = TranslationLevels::kIsotropic;
  bool lm_converged = false, settled = false;
};

// The variances re-estimated from the residuals at the current fit, with the leverage correction:
// a group's level is its sum of squares over its residual count less gamma = tr(F^-1 F_group),
// the number of the 12 parameters that group determines (the gammas sum to 12).
Variances ReestimatedLevels(const Sums& sums, const Variances& v, TranslationLevels model, double dn,
                            double floor_r, double floor_t) {
  Variances next;
  if (model == TranslationLevels::kPooled) {
    const double scale = sums.Cost(v) / (6.0 * dn - 12.0);
    next.r = std::max(scale * v.r, floor_r);
    next.t = (scale * v.t).cwiseMax(floor_t);
    return next;
  }
  Eigen::LDLT<Matrix12d> ldlt(sums.Normal(v));
  const double gamma_r = std::clamp((ldlt.solve(sums.n_r / v.r)).trace(), 0.0, 12.0);
  next.r = std::max(sums.ssr_r / std::max(1.0, 3.0 * dn - gamma_r), floor_r);
  if (model == TranslationLevels::kIsotropic) {
    const double level = sums.ssr_t.sum() / std::max(1.0, 3.0 * dn - (12.0 - gamma_r));
    next.t = Eigen::Vector3d::Constant(std::max(level, floor_t));
    return next;
  }
  for (int k = 0; k < 3; ++k) {
    const double gamma = std::clamp((ldlt.solve(sums.n_t[k] / v.t[k])).trace(), 0.0, 12.0);
    next.t[k] = std::max(sums.ssr_t[k] / std::max(1.0, dn - gamma), floor_t);
  }
  return next;
}

bool LevelsChanged(const Variances& a, const Variances& b, double tolerance) {
  if (std::abs(a.r - b.r) > tolerance * std::max(a.r, b.r)) return true;
  for (int k = 0; k < 3; ++k)
    if (std::abs(a.t[k] - b.t[k]) > tolerance * std::max(a.t[k], b.t[k])) return true;
  return false;
}

// LM under the current levels, then the levels re-estimated from the residuals, until they settle
// (or once, for known levels). Updates x, w and sums.
Levels FitWithLevels(const std::vector<Pose>& hands, const std::vector<Pose>& cams,
                     const RobotWorldOptions& o, double length, Pose* x, Pose* w, Sums* sums,
                     RobotWorldFit* fit) {
  const double dn = static_cast<double>(hands.size());
  // Floors keep the weights finite on noise-free data (1e-15 rad, 1e-15 of the length scale);
  // the noise-free optimum does not depend on them.
  const double floor_r = 1e-30, floor_t = 1e-30 * length * length;
  const bool known = o.rotation_sigma_rad > 0.0;
  *sums = Accumulate(hands, cams, *x, *w, false);
  Levels l;
  l.model = LevelsFor(hands.size(), known);
  // The start: the closed form's residuals, one translation level (the pooled mode keeps the
  // ratio of these two).
  l.v.r = known ? o.rotation_sigma_rad * o.rotation_sigma_rad : std::max(sums->ssr_r / (3.0 * dn), floor_r);
  l.v.t = Eigen::Vector3d::Constant(known ? o.translation_sigma_m * o.translation_sigma_m
                                          : std::max(sums->ssr_t.sum() / (3.0 * dn), floor_t));
  l.settled = known;
  for (fit->refits = 0; fit->refits < (known ? 1 : o.max_noise_iterations); ++fit->refits) {
    l.lm_converged = Minimise(hands, cams, l.v, length, o, x, w, sums, &fit->iterations);
    if (known) break;
    const Variances next = ReestimatedLevels(*sums, l.v, l.model, dn, floor_r, floor_t);
    const bool changed = LevelsChanged(next, l.v, o.noise_tolerance);
    l.v = next;
    if (!changed) {
      l.settled = true;
      ++fit->refits;
      break;
    }
  }
  return l;
}

// The per-station model residuals and the message of a successful fit.
void DescribeFit(const std::vector<Pose>& hands, const std::vector<Pose>& cams, RobotWorldFit* fit) {
  const std::size_t n = hands.size();
  fit->residuals.clear();
  fit->residuals.reserve(n);
  const Eigen::Matrix3d r_x_t = fit->hand_from_cam.linear().transpose();
  for (std::size_t i = 0; i < n; ++i) {
    const StationTerms s =
        Station(hands[i], cams[i], r_x_t, fit->hand_from_cam.translation(), fit->world_from_target, false);
    Vector6d r;
    r << s.e_r, s.e_t;
    fit->residuals.push_back(r);
  }
  std::ostringstream msg;
  msg << "maximum likelihood over " << n << " absolute poses, noise " << RobotWorldNoiseText(*fit)
      << ", " << fit->iterations
      << " iterations, " << fit->refits << " noise refits" << (fit->converged ? "" : ", not converged");
  fit->message = msg.str();
}

}  // namespace

RobotWorldFit FitRobotWorld(const std::vector<Pose>& world_from_hand,
                            const std::vector<Pose>& cam_from_target, const Pose& hand_from_cam,
                            const Pose& world_from_target, const RobotWorldOptions& o) {
  RobotWorldFit fit;
  fit.hand_from_cam = hand_from_cam;
  fit.world_from_target = world_from_target;
  const std::size_t n = world_from_hand.size();
  std::string why;
  if (!o.IsValid(&why)) {
    fit.message = "invalid robot-world options: " + why;
    return fit;
  }
  if (n < 3 || cam_from_target.size() != n) {
    fit.message = "the fit needs at least 3 stations with a robot and a target pose each";
    return fit;
  }
  Pose x = hand_from_cam, w = world_from_target;
  Sums sums;
  const Levels l = FitWithLevels(world_from_hand, cam_from_target, o, LengthScale(cam_from_target),
                                 &x, &w, &sums, &fit);
  // The covariance at the optimum under the final levels.
  sums = Accumulate(world_from_hand, cam_from_target, x, w, true);
  // Observability is judged on the information scaled to unit diagonal (free of the units of
  // rotation and translation and of the two levels' ratio).
  const Matrix12d information = sums.Normal(l.v);
  const Vector12d d = information.diagonal().cwiseMax(0.0).cwiseSqrt().cwiseInverse();
  Eigen::SelfAdjointEigenSolver<Matrix12d> eig(d.asDiagonal() * information * d.asDiagonal());
  if (eig.info() != Eigen::Success || !d.allFinite() || !(eig.eigenvalues()[0] > 1e-12) ||
      !IsFinite(x) || !IsFinite(w)) {
    fit.message = "the information matrix of the fit is singular (a parameter is not observable)";
    return fit;
  }
  fit.covariance = d.asDiagonal() *
                   (eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                    eig.eigenvectors().transpose()) *
                   d.asDiagonal();
  fit.ok = true;
  fit.converged = l.lm_converged && l.settled;
  fit.hand_from_cam = x;
  fit.world_from_target = w;
  fit.rotation_sigma_rad = std::sqrt(l.v.r);
  fit.translation_sigma_m = std::sqrt(l.v.t.mean());
  fit.translation_axis_sigma_m = l.v.t.cwiseSqrt();
  fit.translation_per_axis = l.model == TranslationLevels::kPerAxis;
  fit.noise_estimated = !(o.rotation_sigma_rad > 0.0);
  fit.dof = static_cast<int>(6 * n) - 12;
  DescribeFit(world_from_hand, cam_from_target, &fit);
  return fit;
}

Matrix12d RobotWorldInformation(const std::vector<Pose>& world_from_hand, const Pose& hand_from_cam,
                                const Pose& world_from_target, double rotation_sigma_rad,
                                double translation_sigma_m) {
  Matrix12d n_r = Matrix12d::Zero(), n_t = Matrix12d::Zero();
  const Eigen::Matrix3d r_x_t = hand_from_cam.linear().transpose();
  for (const Pose& hand : world_from_hand) {
    const StationTerms s = Station(hand, Pose::Identity(), r_x_t, hand_from_cam.translation(),
                                   world_from_target, true, /*zero_residual=*/true);
    n_r.noalias() += s.j_r.transpose().lazyProduct(s.j_r);
    n_t.noalias() += s.j_t.transpose().lazyProduct(s.j_t);
  }
  return n_r / (rotation_sigma_rad * rotation_sigma_rad) +
         n_t / (translation_sigma_m * translation_sigma_m);
}

}  // namespace handeye
