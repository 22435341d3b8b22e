// closed-loop (docs/METHOD_YANG2025.md): the order-free joint linear solve, the noise-weighted LM
// on SO(3), the leave-one-out chi-square screening, and the check of the point noise model
// against the residuals, as the named steps of one small class.
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "closed_loop_diagnostics.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/statistics.h"
#include "handeye/solvers/validate.h"
#include "point_noise_model.h"
#include "point_problem.h"
#include "point_uncertainty.h"
#include "shared_error.h"

namespace handeye {
namespace {

using point_problem::FitResult;
using point_problem::Problem;

// The weightings closed-loop can end with (PointNoiseModelCheck::weighting): the configured
// levels, the three levels fitted to the residuals, or equal weights with one level.
enum class NoiseWeighting { kConfigured, kFitted, kIsotropic };

const char* WeightingName(NoiseWeighting w) {
  switch (w) {
    case NoiseWeighting::kConfigured: return "configured";
    case NoiseWeighting::kFitted: return "fitted";
    case NoiseWeighting::kIsotropic: return "isotropic";
  }
  return "unknown";
}

// The screening never leaves fewer samples than one point needs for the linear solve.
constexpr std::size_t kMinAccepted = 5;

// Every sample's leave-one-out chi-square in one screening iteration, and the robust location and
// scale (median, 1.4826 MAD) of the statistics per dof of the tested samples in the fit.
struct SampleStatistics {
  std::vector<double> stat, threshold;
  std::vector<int> dof;
  double median = 0.0, robust_sigma = 0.0;

  double RobustZ(std::size_t i) const {
    const double v = stat[i] / dof[i];
    return robust_sigma > 0.0 ? (v - median) / robust_sigma
                              : (v > median ? std::numeric_limits<double>::infinity() : 0.0);
  }
  // An outlier: above its chi-square threshold and, when sample_robust_z > 0, also far from the
  // other samples' statistics.
  bool Outlying(std::size_t i, double sample_robust_z) const {
    return stat[i] > threshold[i] && (sample_robust_z <= 0.0 || RobustZ(i) > sample_robust_z);
  }
};

// PointNoiseModelCheck::message after the configured proportions were rejected.
std::string RejectionMessage(const PointNoiseModelCheck& nm, const char* best,
                             const Eigen::Vector3d& theta) {
  std::ostringstream os;
  os.precision(3);
  os << "the configured noise proportions do not fit the residuals (likelihood ratio "
     << nm.lr_statistic << " > " << nm.threshold << ", 2 dof); 5-fold prediction error:";
  for (const auto& [kind, e] : nm.candidates) os << " " << kind << " " << 1e3 * e << " mm";
  os << " (fitted worse by " << nm.weighting_z << " standard errors, paired; equal weights above "
     << nm.weighting_threshold;
  if (nm.shared_error_tested)
    os << (nm.shared_error_detected ? ": " : ", ") << "an error shared by a sample's points "
       << (nm.shared_error_detected ? "detected" : "not detected") << ", "
       << nm.shared_error_statistic << (nm.shared_error_detected ? " > " : " <= ")
       << nm.shared_error_threshold << ", " << nm.shared_error_dof << " dof";
  os << ")";
  os << "; " << best << ", levels " << point_problem::DescribeLevels(theta);
  return os.str();
}

class ClosedLoop {
 public:
  ClosedLoop(const std::vector<FixedPointSample>& samples, const SolverOptions& options)
      : start_(std::chrono::steady_clock::now()),
        samples_(samples),
        options_(options),
        fp_(options.fixed_point),
        model_(options),
        in_(samples.size(), true) {
    result_.method = "closed-loop";
    result_.setup = options.setup;
  }

  HandEyeResult Solve();

 private:
  HandEyeResult Fail(SolveStatus status, const std::string& message);
  std::vector<std::size_t> Accepted() const;
  // Fits the problem of the accepted samples under the noise model in use, from x_; x_ follows
  // unless the fit is degenerate (then false).
  bool Refit();
  // The leave-one-out chi-square screening under the noise model in use: removes the worst
  // outlying sample, re-admits removed samples that are no longer outlying, refits, until nothing
  // changes. With allow_removal false it only re-admits. False when a refit is degenerate.
  bool Screen(bool allow_removal);
  SampleStatistics Measure(std::map<int, double>* threshold_cache) const;
  // One screening iteration: records it in result_ and applies it; true when a sample changed.
  bool ScreeningStep(bool allow_removal, std::map<int, double>* threshold_cache);
  // The noise model in use (model_) with the squared levels theta.
  void UseLevels(const Eigen::Vector3d& theta);
  // The levels of one weighting at its own fit, from theta (updated): kFitted all three by
  // maximum likelihood (alternating with the fit until they settle), kIsotropic one level.
  bool Levels(NoiseWeighting weighting, Eigen::Vector3d* theta);
  bool FittedLevels(Eigen::Vector3d* theta);
  bool IsotropicLevel(Eigen::Vector3d* theta);
  // After the configured proportions are rejected: chooses the weighting by the inner 5-fold,
  // re-admits under it and refits. False on a degenerate refit (result_ says why).
  bool ReplaceNoiseModel(const Eigen::Vector3d& theta_fitted, std::string* model_note);
  HandEyeResult Finish(const std::string& model_note);

  const std::chrono::steady_clock::time_point start_;
  const std::vector<FixedPointSample>& samples_;
  const SolverOptions& options_;
  const FixedPointOptions& fp_;
  SolverOptions model_;   // the noise model in use: the configured one, or the levels fitted
  std::vector<bool> in_;  // per sample: in the fit
  Pose x_ = Pose::Identity();
  Problem problem_;
  FitResult fit_;
  int total_iterations_ = 0;
  HandEyeResult result_;
};

HandEyeResult ClosedLoop::Fail(SolveStatus status, const std::string& message) {
  result_.status = status;
  result_.message = message;
  return result_;
}

std::vector<std::size_t> ClosedLoop::Accepted() const {
  std::vector<std::size_t> a;
  for (std::size_t i = 0; i < samples_.size(); ++i)
    if (in_[i]) a.push_back(i);
  return a;
}

bool ClosedLoop::Refit() {
  problem_ = point_problem::BuildProblem(samples_, Accepted(), model_);
  fit_ = point_problem::Fit(problem_, point_problem::InitialState(problem_, x_), fp_);
  total_iterations_ += fit_.iterations;
  if (fit_.status == SolveStatus::kDegenerate) return false;
  x_ = point_problem::HandFromCam(fit_.state);
  return true;
}

SampleStatistics ClosedLoop::Measure(std::map<int, double>* threshold_cache) const {
  const std::size_t n = samples_.size();
  SampleStatistics s;
  s.stat.assign(n, 0.0);
  s.threshold.assign(n, 0.0);
  s.dof.assign(n, 0);
  std::vector<double> per_dof;  // stat / dof of the tested samples in the fit
  for (std::size_t i = 0; i < n; ++i) {
    // Leave-one-out by deletion diagnostics on the current fit (no refit per sample); a sample
    // without which X is not determined cannot be tested (dof stays 0).
    if (!point_problem::DeletionChiSquare(samples_, i, in_[i], problem_, fit_, model_, &s.stat[i],
                                          &s.dof[i])) {
      s.stat[i] = 0.0;
      s.dof[i] = 0;
    }
    auto cached = threshold_cache->find(s.dof[i]);
    if (cached == threshold_cache->end())
      cached = threshold_cache
                   ->emplace(s.dof[i], s.dof[i] > 0
                                           ? ChiSquareQuantile(s.dof[i], fp_.outlier_false_alarm)
                                           : 0.0)
                   .first;
    s.threshold[i] = cached->second;
    if (in_[i] && s.dof[i] > 0) per_dof.push_back(s.stat[i] / s.dof[i]);
  }
  if (!per_dof.empty()) {
    s.median = Median(per_dof);
    s.robust_sigma = RobustSigma(per_dof, s.median);
  }
  return s;
}

bool ClosedLoop::ScreeningStep(bool allow_removal, std::map<int, double>* threshold_cache) {
  const std::size_t n = samples_.size();
  const std::size_t accepted = Accepted().size();
  const SampleStatistics s = Measure(threshold_cache);
  ScreeningIteration record;
  record.rule = "chi-square";
  double worst_excess = 0.0;
  std::size_t worst = n;
  std::vector<std::size_t> readmit;
  for (std::size_t i = 0; i < n; ++i) {
    ScreeningSample ss;
    ss.id = samples_[i].id;
    ss.p_in_base = point_problem::FirstPointInWorld(samples_[i], x_, options_.setup);
    ss.statistic = s.stat[i];
    ss.dof = s.dof[i];
    ss.threshold = s.threshold[i];
    ss.accepted = in_[i];
    record.samples.push_back(ss);
    if (s.dof[i] == 0) continue;
    const bool outlying = s.Outlying(i, fp_.sample_robust_z);
    if (allow_removal && in_[i] && outlying && s.stat[i] / s.threshold[i] > worst_excess) {
      worst_excess = s.stat[i] / s.threshold[i];
      worst = i;
    }
    if (!in_[i] && !outlying) readmit.push_back(i);
  }
  if (worst < n && accepted <= kMinAccepted) {
    result_.warnings.push_back("chi-square screening stopped: removing sample " +
                               samples_[worst].id + " would leave fewer than 5 samples");
    worst = n;
  }
  if (worst < n) {
    std::ostringstream why;
    why << "chi-square screening iteration " << result_.screening.size() + 1
        << ": leave-one-out chi2 = " << s.stat[worst] << " > " << s.threshold[worst] << " ("
        << s.dof[worst] << " dof, false-alarm rate " << fp_.outlier_false_alarm << ")";
    if (fp_.sample_robust_z > 0.0)
      why << ", robust z among the samples " << s.RobustZ(worst) << " > " << fp_.sample_robust_z;
    record.removed.push_back({samples_[worst].id, why.str()});
    in_[worst] = false;
  }
  for (std::size_t i : readmit) {
    record.readmitted.push_back(samples_[i].id);
    in_[i] = true;
  }
  result_.screening.push_back(record);
  return !record.removed.empty() || !record.readmitted.empty();
}

bool ClosedLoop::Screen(bool allow_removal) {
  std::map<int, double> threshold_cache;  // chi-square quantile by dof
  for (int it = 0; it < fp_.max_screening_iterations; ++it) {
    if (!ScreeningStep(allow_removal, &threshold_cache)) break;
    if (!Refit()) return false;
  }
  return true;
}

void ClosedLoop::UseLevels(const Eigen::Vector3d& theta) {
  model_.fixed_point.depth_sigma_at_1m_m = std::sqrt(theta(0));
  model_.fixed_point.pixel_sigma_px = std::sqrt(theta(1));
  model_.fixed_point.sigma_floor_m = std::sqrt(theta(2));
}

bool ClosedLoop::FittedLevels(Eigen::Vector3d* t) {
  PointNoiseModelCheck& nm = result_.noise_model;
  *t = point_problem::RefitNoiseLevels(problem_, fit_, fp_, *t);
  for (int r = 0; r < 10; ++r) {
    UseLevels(*t);
    if (!Refit()) return false;
    const Eigen::Vector3d fitted = point_problem::RefitNoiseLevels(problem_, fit_, fp_, *t);
    const double change = (fitted - *t).cwiseAbs().maxCoeff() / fitted.maxCoeff();
    *t = fitted;
    if (change < 1e-3) break;
  }
  nm.depth_sigma_at_1m_m = std::sqrt((*t)(0));
  nm.pixel_sigma_px = std::sqrt((*t)(1));
  nm.isotropic_sigma_m = std::sqrt((*t)(2));
  nm.residuals = 3 * static_cast<int>(problem_.obs.size());
  // At the candidates' fit only: it decides the weighting (ReplaceNoiseModel).
  if (!nm.shared_error_tested)
    point_problem::TestSharedError(problem_, fit_, fp_.noise_model_false_alarm, &nm);
  return true;
}

bool ClosedLoop::IsotropicLevel(Eigen::Vector3d* t) {
  const Eigen::Vector3d theta0 = point_problem::ConfiguredTheta(fp_);
  UseLevels(Eigen::Vector3d(0.0, 0.0, theta0(2)));
  if (!Refit()) return false;
  double sq = 0.0;
  for (const point_problem::Observation& o : problem_.obs)
    sq += (point_problem::Predict(o, fit_.state) - o.p_in_cam).squaredNorm();
  const double dof = 3.0 * problem_.obs.size() - 6.0 - 3.0 * problem_.num_slots();
  *t = Eigen::Vector3d(0.0, 0.0, std::max(sq / dof, theta0(2)));
  return true;
}

bool ClosedLoop::Levels(NoiseWeighting weighting, Eigen::Vector3d* theta) {
  return weighting == NoiseWeighting::kFitted ? FittedLevels(theta) : IsotropicLevel(theta);
}

bool ClosedLoop::ReplaceNoiseModel(const Eigen::Vector3d& theta_fitted, std::string* model_note) {
  PointNoiseModelCheck& nm = result_.noise_model;
  nm.estimated = true;
  // The fitted levels unless equal weights predict held-out samples better by more than the
  // samples resolve: a paired 5-fold comparison, equal weights chosen when the fitted weighting's
  // per-sample squared prediction error is higher by more than noise_weighting_z standard errors
  // (each fit from the same start). The configured proportions are not a candidate: the test has
  // just rejected them. Each candidate starts from the fit under the configured levels (kept, not
  // refitted).
  const Pose x_start = x_;
  const Problem problem_start = problem_;
  const FitResult fit_start = fit_;
  std::map<NoiseWeighting, std::map<std::size_t, double>> per_sample;
  std::map<NoiseWeighting, Eigen::Vector3d> theta_of;
  std::vector<NoiseWeighting> kinds;
  for (const NoiseWeighting kind : {NoiseWeighting::kFitted, NoiseWeighting::kIsotropic}) {
    x_ = x_start;
    problem_ = problem_start;
    fit_ = fit_start;
    Eigen::Vector3d t = theta_fitted;
    if (!Levels(kind, &t)) continue;
    theta_of[kind] = t;
    UseLevels(t);
    const double e = point_problem::InnerPredictionError(samples_, Accepted(), x_start, model_,
                                                         &per_sample[kind]);
    nm.candidates.emplace_back(WeightingName(kind), e);
    kinds.push_back(kind);
  }
  if (nm.candidates.empty()) {
    Fail(SolveStatus::kDegenerate, fit_.message);
    return false;
  }
  NoiseWeighting best = kinds.front();
  nm.weighting_threshold = nm.shared_error_detected ? 0.0 : fp_.noise_weighting_z;
  if (nm.candidates.size() == 2) {
    nm.weighting_z =
        PairedZ(per_sample[NoiseWeighting::kIsotropic], per_sample[NoiseWeighting::kFitted]);
    if (!std::isfinite(nm.candidates[0].second) || nm.weighting_z > nm.weighting_threshold)
      best = kinds[1];
  }
  nm.weighting = WeightingName(best);
  // Re-admit, under the chosen weighting, samples the rejected proportions removed; remove none:
  // the per-point levels fitted here leave out any error shared by a sample's points (one depth
  // frame, one PnP pose), and a screening under them removed good samples of the bundled
  // simulation (3 of 20), whose points come from noisy board poses. When a sample comes back, the
  // chosen weighting's levels are fitted again at the new residuals.
  Eigen::Vector3d theta = theta_of[best];
  UseLevels(theta);
  x_ = x_start;
  const std::size_t rounds_before = result_.screening.size();
  bool ok = Refit() && Screen(false);
  bool readmitted = false;
  for (std::size_t r = rounds_before; r < result_.screening.size(); ++r)
    readmitted = readmitted || !result_.screening[r].readmitted.empty();
  if (ok && readmitted) {
    ok = Levels(best, &theta);
    if (ok) {
      UseLevels(theta);
      ok = Refit();
    }
  }
  if (!ok) {
    Fail(fit_.status, fit_.message);
    return false;
  }
  nm.message = RejectionMessage(nm, WeightingName(best), theta);
  *model_note = std::string(", ") + WeightingName(best) + " noise weighting (" +
                point_problem::DescribeLevels(theta) + ")";
  return true;
}

HandEyeResult ClosedLoop::Finish(const std::string& model_note) {
  const std::vector<std::size_t> accepted = Accepted();
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (in_[i]) continue;
    std::string reason = "chi-square screening";
    for (const ScreeningIteration& r : result_.screening)
      for (const RejectedSample& rej : r.removed)
        if (rej.id == samples_[i].id) reason = rej.reason;
    result_.rejected.push_back({samples_[i].id, reason});
  }
  result_.iterations = total_iterations_;
  result_.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  FinishFixedPointResult(samples_, accepted, x_, fit_.status,
                         "closed-loop: " + std::to_string(accepted.size()) + " of " +
                             std::to_string(samples_.size()) + " samples, weighted LM on SO(3)" +
                             model_note,
                         options_, &result_);
  if (result_.usable())
    point_problem::FillUncertainty(problem_, fit_, "x the noise model", 1.0, &result_,
                                   fp_.shared_sample_error);
  return result_;
}

HandEyeResult ClosedLoop::Solve() {
  const InputCheck check = CheckPointSamples(samples_, options_);
  if (!check.ok()) return Fail(check.status, check.message);
  const LinearFixedPointEstimate lin =
      SolveJointLinear(samples_, point_problem::AllIndices(samples_.size()), options_);
  if (lin.status != SolveStatus::kConverged) return Fail(lin.status, lin.message);
  x_ = MakePose(ProjectToSO3(lin.rotation_raw), lin.translation_m);
  if (!Refit() || !Screen(true)) return Fail(fit_.status, fit_.message);
  std::string model_note;
  if (fp_.estimate_noise_model) {
    Eigen::Vector3d theta;
    result_.noise_model = point_problem::CheckNoiseModel(problem_, fit_, fp_, &theta);
    PointNoiseModelCheck& nm = result_.noise_model;
    if (nm.tested && nm.lr_statistic > nm.threshold) {
      if (!ReplaceNoiseModel(theta, &model_note)) return result_;
    } else if (nm.tested) {
      std::ostringstream os;
      os.precision(3);
      os << "the configured noise proportions fit the residuals (likelihood ratio "
         << nm.lr_statistic << " <= " << nm.threshold << ", 2 dof; common scale "
         << nm.configured_scale << ")";
      nm.message = os.str();
    }
  }
  return Finish(model_note);
}

}  // namespace

HandEyeResult SolveClosedLoop(const std::vector<FixedPointSample>& samples,
                              const SolverOptions& options) {
  return ClosedLoop(samples, options).Solve();
}

}  // namespace handeye
