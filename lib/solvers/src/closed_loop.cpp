// closed-loop (docs/METHOD_YANG2025.md): the order-free joint linear solve, the noise-weighted LM
// on SO(3), the leave-one-out chi-square screening of every observation and of every sample, and
// the check of the point noise model against the residuals, as the named steps of one small class.
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "closed_loop_diagnostics.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/statistics.h"
#include "handeye/solvers/validate.h"
#include "point_noise_model.h"
#include "point_problem.h"
#include "point_screening.h"
#include "point_uncertainty.h"
#include "shared_error.h"

namespace handeye {
namespace {

using point_problem::FitResult;
using point_problem::Problem;

// The screening never leaves fewer samples than one point needs for the linear solve.
constexpr std::size_t kMinAccepted = 5;

// Every sample's leave-one-out chi-square in one screening iteration, and the robust location and
// scale (median, 1.4826 MAD) of the statistics per dof of the tested samples in the fit; with
// samples of several points, every observation's too (`points`).
struct SampleStatistics {
  std::vector<double> stat, threshold;
  std::vector<int> dof;
  double median = 0.0, robust_sigma = 0.0;
  point_problem::PointLevel points;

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

// NoiseLevelTest::message after the configured proportions were rejected.
std::string RejectionMessage(const FixedPointDiagnostics& d, const Eigen::Vector3d& theta) {
  const NoiseLevelTest& levels = d.noise_levels;
  const SharedErrorTest& shared = d.shared_error;
  const WeightingChoice& choice = d.weighting;
  std::ostringstream os;
  os.precision(3);
  os << "the configured noise proportions do not fit the residuals (likelihood ratio "
     << levels.lr_statistic << " > " << levels.threshold << ", 2 dof); 5-fold prediction error:";
  for (const auto& [kind, e] : choice.candidates)
    os << " " << ToString(kind) << " " << 1e3 * e << " mm";
  os << " (fitted worse by " << choice.z << " standard errors, paired; equal weights above "
     << choice.threshold;
  if (shared.tested)
    os << (shared.detected ? ": " : ", ") << "an error shared by a sample's points "
       << (shared.detected ? "detected" : "not detected") << ", " << shared.statistic
       << (shared.detected ? " > " : " <= ") << shared.threshold << ", " << shared.dof << " dof";
  os << ")";
  os << "; " << ToString(choice.weighting) << ", levels " << point_problem::DescribeLevels(theta);
  return os.str();
}

class ClosedLoop {
 public:
  ClosedLoop(const std::vector<FixedPointSample>& samples, const SolverOptions& options)
      : start_(std::chrono::steady_clock::now()),
        samples_(samples),
        options_(options),
        fp_(*options.fixed_point),
        model_(options),
        in_(samples.size(), true),
        clean_(samples) {
    result_.method = "closed-loop";
    result_.setup = options.setup;
    result_.fixed_point.mutable_get();
    std::size_t observations = 0;
    for (const FixedPointSample& s : samples) {
      point_in_.emplace_back(s.points.size(), true);
      observations += s.points.size();
      screen_points_ = screen_points_ || (fp_.screen_points && s.points.size() >= 3);
    }
    if (screen_points_) point_threshold_ =
        point_problem::PointThreshold(fp_.outlier_false_alarm, observations);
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
  SampleStatistics Measure() const;
  // The point-level statistics of every observation of the samples in the fit, into s->points.
  void MeasurePoints(const std::vector<std::vector<double>>& clean_stats,
                     SampleStatistics* s) const;
  // A sample in the fit with points the point test flags is tested on its other points: a bad
  // depth or pixel is the point test's, and the sample test asks whether the rest of the sample
  // (its pose) is wrong too.
  void LeaveOutFlaggedPoints(SampleStatistics* s) const;
  // One screening iteration: records it in result_ and applies it; true when a sample or an
  // observation changed. Every observation is tested, then every sample on its observations the
  // point test does not flag; an iteration that removes a sample changes no observation.
  bool ScreeningStep(bool allow_removal);
  bool PointStep(const SampleStatistics& s, bool allow_removal, ScreeningIteration* record);
  // clean_: the input samples without the observations removed (point_in_).
  void UpdateClean();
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
  FixedPointDiagnostics& diagnostics() { return *result_.fixed_point; }

  const std::chrono::steady_clock::time_point start_;
  const std::vector<FixedPointSample>& samples_;
  const SolverOptions& options_;
  const FixedPointOptions& fp_;
  SolverOptions model_;   // the noise model in use: the configured one, or the levels fitted
  std::vector<bool> in_;  // per sample: in the fit
  // Per sample and point (index in its points): in the fit when the sample is. clean_ holds the
  // samples with only those points, which every fit, test and report of the method uses.
  std::vector<std::vector<bool>> point_in_;
  std::vector<FixedPointSample> clean_;
  // Whether the observations are screened one by one (some sample has three points or more), and
  // their threshold.
  bool screen_points_ = false;
  double point_threshold_ = 0.0;
  Pose x_ = Pose::Identity();
  Problem problem_;
  FitResult fit_;
  int total_iterations_ = 0;
  HandEyeResult result_;
};

HandEyeResult ClosedLoop::Fail(SolveStatus status, const std::string& message) {
  result_.status = status;
  result_.message = message;
  return std::move(result_);
}

std::vector<std::size_t> ClosedLoop::Accepted() const {
  std::vector<std::size_t> a;
  for (std::size_t i = 0; i < samples_.size(); ++i)
    if (in_[i]) a.push_back(i);
  return a;
}

bool ClosedLoop::Refit() {
  problem_ = point_problem::BuildProblem(clean_, Accepted(), model_);
  fit_ = point_problem::Fit(problem_, point_problem::InitialState(problem_, x_), fp_);
  total_iterations_ += fit_.iterations;
  if (fit_.status == SolveStatus::kDegenerate) return false;
  x_ = point_problem::HandFromCam(fit_.state);
  return true;
}

SampleStatistics ClosedLoop::Measure() const {
  const std::size_t n = samples_.size();
  SampleStatistics s;
  s.stat.assign(n, 0.0);
  s.threshold.assign(n, 0.0);
  s.dof.assign(n, 0);
  std::vector<double> per_dof;  // stat / dof of the tested samples in the fit
  std::vector<std::vector<double>> clean_stats(screen_points_ ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    // Leave-one-out by deletion diagnostics on the current fit (no refit per sample); a sample
    // without which X is not determined cannot be tested (dof stays 0). Its points' own
    // statistics come from the same pass.
    std::vector<double>* point_stats = screen_points_ && in_[i] ? &clean_stats[i] : nullptr;
    if (!point_problem::DeletionChiSquare(clean_, i, in_[i], problem_, fit_, model_, &s.stat[i],
                                          &s.dof[i], point_stats)) {
      s.stat[i] = 0.0;
      s.dof[i] = 0;
    }
  }
  if (screen_points_) {
    MeasurePoints(clean_stats, &s);
    LeaveOutFlaggedPoints(&s);
  }
  for (std::size_t i = 0; i < n; ++i) {
    // The level per sample is outlier_false_alarm over the sample's points: a false alarm costs
    // every point of the sample, so a good sample loses outlier_false_alarm good observations on
    // average whatever its size (one point: the level itself).
    s.threshold[i] = s.dof[i] > 0 ? ChiSquareQuantile(s.dof[i], fp_.outlier_false_alarm / (s.dof[i] / 3)) : 0.0;
    if (in_[i] && s.dof[i] > 0) per_dof.push_back(s.stat[i] / s.dof[i]);
  }
  if (!per_dof.empty()) {
    s.median = Median(per_dof);
    s.robust_sigma = RobustSigma(per_dof, s.median);
  }
  return s;
}

void ClosedLoop::LeaveOutFlaggedPoints(SampleStatistics* s) const {
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (!in_[i]) continue;
    const std::vector<std::size_t> flagged =
        point_problem::FlaggedPoints(s->points, i, point_in_[i], fp_.point_robust_z);
    if (flagged.empty()) continue;
    // The flagged points by their index in clean_[i].points.
    std::vector<bool> skip_input(samples_[i].points.size(), false), skip;
    for (std::size_t j : flagged) skip_input[j] = true;
    for (std::size_t j = 0; j < samples_[i].points.size(); ++j)
      if (point_in_[i][j]) skip.push_back(skip_input[j]);
    if (!point_problem::DeletionChiSquare(clean_, i, true, problem_, fit_, model_, &s->stat[i],
                                          &s->dof[i], nullptr, &skip)) {
      s->stat[i] = 0.0;
      s->dof[i] = 0;
    }
  }
}

void ClosedLoop::MeasurePoints(const std::vector<std::vector<double>>& clean_stats,
                               SampleStatistics* s) const {
  point_problem::PointLevel& level = s->points;
  level.threshold = point_threshold_;
  level.stat.resize(samples_.size());
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const std::vector<PointObservation>& points = samples_[i].points;
    level.stat[i].assign(points.size(), -1.0);
    if (!in_[i]) continue;
    // The points in the fit, in clean_ order, then the removed ones against the fit.
    std::size_t k = 0;
    for (std::size_t j = 0; j < points.size(); ++j) {
      level.stat[i][j] =
          point_in_[i][j] ? clean_stats[i][k++]
                          : point_problem::OutOfFitPointChiSquare(samples_[i], i, points[j],
                                                                  problem_, fit_, model_);
      if (level.stat[i][j] >= 0.0) ++level.tested;
    }
  }
  level.Summarise(point_in_);
}

void ClosedLoop::UpdateClean() {
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    clean_[i].points.clear();
    for (std::size_t j = 0; j < samples_[i].points.size(); ++j)
      if (point_in_[i][j]) clean_[i].points.push_back(samples_[i].points[j]);
  }
}

bool ClosedLoop::PointStep(const SampleStatistics& s, bool allow_removal,
                           ScreeningIteration* record) {
  const point_problem::PointLevel& level = s.points;
  const point_problem::PointChanges changes = point_problem::DecidePoints(
      level, samples_, in_, point_in_, allow_removal, fp_.point_robust_z);
  if (changes.empty()) return false;
  auto screened = [&](std::size_t i, std::size_t j) {
    ScreenedPoint p;
    p.sample_id = samples_[i].id;
    p.point_id = samples_[i].points[j].point_id;
    p.statistic = level.stat[i][j];
    p.threshold = level.threshold;
    p.robust_z = level.RobustZ(i, j);
    return p;
  };
  for (const auto& [i, j] : changes.removed) {
    ScreenedPoint p = screened(i, j);
    std::ostringstream why;
    why << "chi-square screening iteration " << diagnostics().screening.size() + 1
        << ": point deletion chi2 = " << p.statistic << " > " << p.threshold
        << " (3 dof, false-alarm rate " << fp_.outlier_false_alarm << " over the observations)";
    if (fp_.point_robust_z > 0.0)
      why << ", robust z among the sample's points " << p.robust_z << " > " << fp_.point_robust_z;
    p.reason = why.str();
    record->removed_points.push_back(p);
    point_in_[i][j] = false;
  }
  for (const auto& [i, j] : changes.readmitted) {
    record->readmitted_points.push_back(screened(i, j));
    point_in_[i][j] = true;
  }
  UpdateClean();
  return true;
}

bool ClosedLoop::ScreeningStep(bool allow_removal) {
  const std::size_t n = samples_.size();
  const std::size_t accepted = Accepted().size();
  const SampleStatistics s = Measure();
  ScreeningIteration record;
  record.rule = ScreeningRule::kChiSquare;
  for (std::size_t i = 0; i < n; ++i) {
    ScreeningSample ss;
    ss.id = samples_[i].id;
    ss.p_in_base = point_problem::FirstPointInWorld(samples_[i], x_, options_.setup);
    ss.statistic = s.stat[i];
    ss.dof = s.dof[i];
    ss.threshold = s.threshold[i];
    ss.accepted = in_[i];
    record.samples.push_back(ss);
  }
  double worst_excess = 0.0;
  std::size_t worst = n;
  std::vector<std::size_t> readmit;
  for (std::size_t i = 0; i < n; ++i) {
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
    why << "chi-square screening iteration " << diagnostics().screening.size() + 1
        << ": leave-one-out chi2 = " << s.stat[worst] << " > " << s.threshold[worst] << " ("
        << s.dof[worst] << " dof, false-alarm rate " << fp_.outlier_false_alarm << ")";
    if (fp_.sample_robust_z > 0.0)
      why << ", robust z among the samples " << s.RobustZ(worst) << " > " << fp_.sample_robust_z;
    record.removed.push_back({samples_[worst].id, why.str()});
    in_[worst] = false;
  }
  // The observations change only when no sample is removed: a sample whose pose is wrong moves
  // the fit, and with it every other sample's points.
  if (screen_points_) {
    record.point_threshold = s.points.threshold;
    record.points_tested = s.points.tested;
    if (worst == n) PointStep(s, allow_removal, &record);
  }
  for (std::size_t i : readmit) {
    record.readmitted.push_back(samples_[i].id);
    in_[i] = true;
  }
  diagnostics().screening.push_back(record);
  return !record.removed.empty() || !record.readmitted.empty() ||
         !record.removed_points.empty() || !record.readmitted_points.empty();
}

bool ClosedLoop::Screen(bool allow_removal) {
  for (int it = 0; it < fp_.max_screening_iterations; ++it) {
    if (!ScreeningStep(allow_removal)) break;
    if (!Refit()) return false;
  }
  return true;
}

void ClosedLoop::UseLevels(const Eigen::Vector3d& theta) {
  model_.fixed_point->depth_sigma_at_1m_m = std::sqrt(theta(0));
  model_.fixed_point->pixel_sigma_px = std::sqrt(theta(1));
  model_.fixed_point->sigma_floor_m = std::sqrt(theta(2));
}

bool ClosedLoop::FittedLevels(Eigen::Vector3d* t) {
  NoiseLevelTest& levels = diagnostics().noise_levels;
  *t = point_problem::RefitNoiseLevels(problem_, fit_, fp_, *t);
  for (int r = 0; r < 10; ++r) {
    UseLevels(*t);
    if (!Refit()) return false;
    const Eigen::Vector3d fitted = point_problem::RefitNoiseLevels(problem_, fit_, fp_, *t);
    const double change = (fitted - *t).cwiseAbs().maxCoeff() / fitted.maxCoeff();
    *t = fitted;
    if (change < 1e-3) break;
  }
  levels.depth_sigma_at_1m_m = std::sqrt((*t)(0));
  levels.pixel_sigma_px = std::sqrt((*t)(1));
  levels.isotropic_sigma_m = std::sqrt((*t)(2));
  levels.residuals = 3 * static_cast<int>(problem_.obs.size());
  // At the candidates' fit only: it decides the weighting (ReplaceNoiseModel).
  if (!diagnostics().shared_error.tested)
    point_problem::TestSharedError(problem_, fit_, fp_.noise_model_false_alarm,
                                   &diagnostics().shared_error);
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
  FixedPointDiagnostics& d = diagnostics();
  WeightingChoice& choice = d.weighting;
  d.noise_levels.estimated = true;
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
    const double e = point_problem::InnerPredictionError(clean_, Accepted(), x_start, model_,
                                                         &per_sample[kind]);
    choice.candidates.emplace_back(kind, e);
    kinds.push_back(kind);
  }
  if (choice.candidates.empty()) {
    Fail(SolveStatus::kDegenerate, fit_.message);
    return false;
  }
  NoiseWeighting best = kinds.front();
  choice.threshold = d.shared_error.detected ? 0.0 : fp_.noise_weighting_z;
  if (choice.candidates.size() == 2) {
    choice.z = PairedZ(per_sample[NoiseWeighting::kIsotropic], per_sample[NoiseWeighting::kFitted]);
    if (!std::isfinite(choice.candidates[0].second) || choice.z > choice.threshold)
      best = kinds[1];
  }
  choice.weighting = best;
  // Re-admit, under the chosen weighting, samples the rejected proportions removed; remove none:
  // the per-point levels fitted here leave out any error shared by a sample's points (one depth
  // frame, one PnP pose), and a screening under them removed good samples of the bundled
  // simulation (3 of 20), whose points come from noisy board poses. When a sample comes back, the
  // chosen weighting's levels are fitted again at the new residuals.
  Eigen::Vector3d theta = theta_of[best];
  UseLevels(theta);
  x_ = x_start;
  const std::size_t rounds_before = d.screening.size();
  bool ok = Refit() && Screen(false);
  bool readmitted = false;
  for (std::size_t r = rounds_before; r < d.screening.size(); ++r)
    readmitted = readmitted || !d.screening[r].readmitted.empty() || !d.screening[r].readmitted_points.empty();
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
  d.noise_levels.message = RejectionMessage(d, theta);
  *model_note = std::string(", ") + ToString(best) + " noise weighting (" +
                point_problem::DescribeLevels(theta) + ")";
  return true;
}

HandEyeResult ClosedLoop::Finish(const std::string& model_note) {
  const std::vector<std::size_t> accepted = Accepted();
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (in_[i]) continue;
    std::string reason = "chi-square screening";
    for (const ScreeningIteration& r : diagnostics().screening)
      for (const RejectedSample& rej : r.removed)
        if (rej.id == samples_[i].id) reason = rej.reason;
    result_.rejected.push_back({samples_[i].id, reason});
  }
  // The observations left out of the samples kept, each with its last removal.
  std::map<std::pair<std::string, int>, ScreenedPoint> last_removal;
  for (const ScreeningIteration& r : diagnostics().screening)
    for (const ScreenedPoint& p : r.removed_points) last_removal[{p.sample_id, p.point_id}] = p;
  for (std::size_t i : accepted)
    for (std::size_t j = 0; j < samples_[i].points.size(); ++j)
      if (!point_in_[i][j])
        result_.rejected_points.push_back(
            last_removal[{samples_[i].id, samples_[i].points[j].point_id}]);
  std::string points_note;
  if (!result_.rejected_points.empty())
    points_note = ", " + std::to_string(result_.rejected_points.size()) + " observation" +
                  (result_.rejected_points.size() == 1 ? "" : "s") + " left out";
  result_.iterations = total_iterations_;
  result_.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  FinishFixedPointResult(clean_, accepted, x_, fit_.status,
                         "closed-loop: " + std::to_string(accepted.size()) + " of " +
                             std::to_string(samples_.size()) + " samples" + points_note +
                             ", weighted LM on SO(3)" + model_note,
                         options_, &result_);
  if (result_.usable())
    point_problem::FillUncertainty(problem_, fit_, "x the noise model", 1.0, &result_,
                                   fp_.shared_sample_error);
  return std::move(result_);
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
    NoiseLevelTest& levels = diagnostics().noise_levels;
    levels = point_problem::CheckNoiseModel(problem_, fit_, fp_, &theta);
    if (levels.tested && levels.lr_statistic > levels.threshold) {
      if (!ReplaceNoiseModel(theta, &model_note)) return std::move(result_);
    } else if (levels.tested) {
      std::ostringstream os;
      os.precision(3);
      os << "the configured noise proportions fit the residuals (likelihood ratio "
         << levels.lr_statistic << " <= " << levels.threshold << ", 2 dof; common scale "
         << levels.configured_scale << ")";
      levels.message = os.str();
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
