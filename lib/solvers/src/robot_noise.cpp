// Robot pose noise of the reprojection method: estimate the pixel variance s2 and the covariance
// Sigma of the station corrections by empirical Bayes (type-II maximum likelihood). Isotropic and
// per-axis models: MacKay's fixed point s2 = sum w|e|^2 / (2N - gamma_px), and per variance group g
// (rotation and translation; or each axis) var_g = sum_i |d_ig|^2 / gamma_g, where gamma_g =
// (components of g) - tr(P_g C) is the number of those parameters the data determine (C = H^-1,
// the posterior covariance over s2) and gamma_px the rest of the 12 + 6m unknowns. Full
// covariance: the EM update Sigma = (1/m) sum_i (d_i d_i^T + s2 C_ii), same s2. Started from the
// spread of the per-image PnP poses about the pixel-only fit, an upper bound on the robot's error.
#include "robot_noise.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>

#include "handeye/solvers/reprojection.h"

namespace handeye::corner_problem {
namespace {

// Floors keep the prior finite when a variance vanishes (noise-free data): far below any real
// robot's error, and the noise-free optimum (every correction zero) does not depend on them.
constexpr double kMinVariance = 1e-30;

// Which variance each station component belongs to, and the known levels of ReprojectionOptions.
struct VarianceGroups {
  // Variance group of each station component (isotropic: rotation 0, translation 1).
  std::array<int, 6> group{0, 0, 0, 1, 1, 1};
  std::array<double, 6> fixed_variance{};  // > 0: a known level (ReprojectionOptions)

  explicit VarianceGroups(const ReprojectionOptions& o) {
    if (o.robot_noise_model == RobotNoiseModel::kPerAxis) group = {0, 1, 2, 3, 4, 5};
    for (int k = 0; k < 6; ++k) {
      const double sig = k < 3 ? o.robot_rotation_sigma_rad : o.robot_translation_sigma_m;
      fixed_variance[static_cast<std::size_t>(k)] = sig * sig;
    }
  }

  // Per-group mean of the squared spread, for the diagonal.
  Vector6d GroupMean(const Vector6d& sq) const {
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
  }
};

// The mean squared correction that would make each image's PnP pose agree with the pixel-only
// fit, per component.
Vector6d PnpSpread(const CornerDataset& data, const std::vector<Pose>& world_from_hand,
                   const State& state, RobotNoiseFrame frame) {
  Vector6d spread = Vector6d::Zero();
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    const Pose x_cam = state.x * data.samples[i].cam_from_target;
    const Pose d = frame == RobotNoiseFrame::kHand
                       ? Pose(world_from_hand[i].inverse() * state.w * x_cam.inverse())
                       : Pose(state.w * x_cam.inverse() * world_from_hand[i].inverse());
    Vector6d v;
    v << LogSO3(d.linear()), d.translation();
    spread += v.cwiseAbs2();
  }
  return spread;
}

StationPrior PriorOf(double s2, const Matrix6d& sigma) {
  StationPrior prior;
  prior.information = s2 * sigma.ldlt().solve(Matrix6d::Identity());
  prior.information = 0.5 * (prior.information + prior.information.transpose()).eval();
  return prior;
}

// One empirical-Bayes update at the fit under `prior`: the new pixel variance, its dof and Sigma.
struct Update {
  double s2 = 0.0;
  double pixel_dof = 0.0;
  Matrix6d sigma = Matrix6d::Zero();
  Eigen::MatrixXd h_inv;  // the inverse of the reduced information (over s2)
};

Update UpdateVariances(const Evaluation& ev, const State& state, const StationPrior& prior,
                       double s2, const VarianceGroups& groups, const ReprojectionOptions& o,
                       int n) {
  const int m = static_cast<int>(state.station.size());
  const Reduced h = Reduce(ev, 0.0);
  Update u;
  u.h_inv = h.normal.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  // Posterior covariance (over s2) of each station, and the sums the updates need.
  Vector6d trace = Vector6d::Zero(), sq = Vector6d::Zero();
  Matrix6d em = Matrix6d::Zero();
  double explained = 0.0;  // tr(P C) over every station: the parameters the prior determines
  for (int i = 0; i < m; ++i) {
    const Matrix6d li = h.local_inverse[i];
    const Matrix6d c = li + li * ev.cross[i].transpose() * u.h_inv * ev.cross[i] * li;
    const Vector6d& d = state.station[i];
    const Vector6d pc = (prior.information * c).diagonal();
    for (int k = 0; k < 6; ++k) {
      trace[groups.group[k]] += pc[k];
      sq[groups.group[k]] += d[k] * d[k];
    }
    explained += pc.sum();
    em += d * d.transpose() + s2 * c;
  }
  u.pixel_dof = std::max(1.0, 2.0 * static_cast<double>(ev.corners) - (n + 6.0 * m - explained));
  u.s2 = std::max(ev.weighted_sq / u.pixel_dof, kMinVariance);
  if (o.robot_noise_model == RobotNoiseModel::kFullCovariance) {
    u.sigma = em / m;
    u.sigma = 0.5 * (u.sigma + u.sigma.transpose()).eval();
  } else {
    Vector6d count = Vector6d::Zero(), diag;
    for (int k = 0; k < 6; ++k) count[groups.group[k]] += m;
    for (int k = 0; k < 6; ++k) {
      const double gamma = std::max(count[groups.group[k]] - trace[groups.group[k]], 1e-9);
      const double fixed = groups.fixed_variance[static_cast<std::size_t>(k)];
      diag[k] = fixed > 0.0 ? fixed : std::max(sq[groups.group[k]] / gamma, kMinVariance);
    }
    u.sigma = diag.asDiagonal();
  }
  return u;
}

// Whether any of the variances changed by more than the relative tolerance.
bool VariancesChanged(double s2, const Matrix6d& sigma, const Update& u,
                      const ReprojectionOptions& o) {
  const auto changed = [&](double a, double b) {
    return std::abs(a - b) > o.noise_tolerance * std::max(a, b) &&
           std::max(a, b) > 1e3 * kMinVariance;
  };
  bool any_changed = changed(s2, u.s2);
  if (o.robot_noise_model == RobotNoiseModel::kFullCovariance) {
    any_changed = any_changed || (u.sigma - sigma).norm() > o.noise_tolerance * sigma.norm();
  } else {
    for (int k = 0; k < 6; ++k)
      any_changed = any_changed || changed(sigma(k, k), u.sigma(k, k));
  }
  return any_changed;
}

// Whether X moved by less than settle_fraction of its 1-sigma between two refits: a variance that
// keeps shrinking towards zero (an exact robot) changes nothing that is reported any more.
bool Settled(const Pose& before, const Pose& after, const Update& u, double s2,
             const ReprojectionOptions& o) {
  Vector6d dx;
  dx << LogSO3(before.linear().transpose() * after.linear()),
      after.translation() - before.translation();
  const Matrix6d cov_x = s2 * u.h_inv.topLeftCorner<6, 6>();
  const double f2 = o.settle_fraction * o.settle_fraction;
  return dx.dot(cov_x.ldlt().solve(dx)) < f2;
}

}  // namespace

RobotNoiseEstimate EstimateRobotNoise(const CornerDataset& data,
                                      const std::vector<Pose>& world_from_hand,
                                      const ReprojectionOptions& o, State* state, Evaluation* ev,
                                      int* iterations, bool* converged) {
  const int n = kReprojectionPoseParams + (o.refine_intrinsics ? kReprojectionIntrinsicParams : 0);
  const int m = static_cast<int>(data.samples.size());
  RobotNoiseEstimate est;
  est.pixel_variance = ev->weighted_sq / std::max(1.0, 2.0 * static_cast<double>(ev->corners) - n);
  est.pixel_dof = 2.0 * static_cast<double>(ev->corners) - n;
  est.converged = !o.robot_noise;
  if (!o.robot_noise || !*converged) return est;
  const VarianceGroups groups(o);
  double& s2 = est.pixel_variance;
  est.sigma = groups.GroupMean(PnpSpread(data, world_from_hand, *state, o.robot_noise_frame) / m)
                  .asDiagonal();
  s2 = std::max(s2, kMinVariance);
  state->station.assign(data.samples.size(), Vector6d::Zero());
  for (; est.refits < o.max_noise_iterations && !est.converged && *converged; ++est.refits) {
    const StationPrior prior = PriorOf(s2, est.sigma);
    const Pose x_before = state->x;
    *converged = Fit(data, world_from_hand, o, prior, state, ev, iterations);
    const Update u = UpdateVariances(*ev, *state, prior, s2, groups, o, n);
    est.pixel_dof = u.pixel_dof;
    const bool any_changed = VariancesChanged(s2, est.sigma, u, o);
    const bool x_settled = est.refits > 0 && Settled(x_before, state->x, u, s2, o);
    est.converged = x_settled || !any_changed;
    s2 = u.s2;
    est.sigma = u.sigma;
  }
  // The final fit under the final estimates.
  if (*converged)
    *converged = Fit(data, world_from_hand, o, PriorOf(s2, est.sigma), state, ev, iterations);
  return est;
}

}  // namespace handeye::corner_problem
