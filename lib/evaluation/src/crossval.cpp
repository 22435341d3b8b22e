#include "handeye/evaluation/crossval.h"

#include <algorithm>
#include <cmath>

namespace handeye::evaluation {
namespace {

// Predictions grouped by point id.
std::map<int, std::vector<Eigen::Vector3d>> Predictions(const std::vector<FixedPointSample>& samples,
                                                       const Pose& x, Setup setup) {
  std::map<int, std::vector<Eigen::Vector3d>> by_id;
  for (const FixedPointSample& s : samples)
    for (const PointObservation& p : s.points) by_id[p.point_id].push_back(PredictInWorld(s, p.p_in_cam, x, setup));
  return by_id;
}

}  // namespace

Eigen::Vector3d PredictInWorld(const FixedPointSample& sample, const Eigen::Vector3d& p_in_cam,
                               const Pose& x, Setup setup) {
  if (setup == Setup::kEyeInHand) return sample.base_from_flange * (x * p_in_cam);
  return sample.base_from_flange.inverse() * (x * p_in_cam);
}

SpreadSummary FixedPointSpread(const std::vector<FixedPointSample>& samples, const Pose& x,
                               Setup setup) {
  SpreadSummary summary;
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& [id, preds] : Predictions(samples, x, setup)) {
    PointSpread s;
    s.point_id = id;
    s.samples = static_cast<int>(preds.size());
    Eigen::Vector3d lo = preds.front(), hi = preds.front();
    for (const Eigen::Vector3d& p : preds) {
      s.mean_m += p;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    s.mean_m /= static_cast<double>(preds.size());
    s.range_m = hi - lo;
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : preds) {
      var += (p - s.mean_m).cwiseAbs2();
      const double d = (p - s.mean_m).norm();
      s.mean_distance_m += d;
      s.max_distance_m = std::max(s.max_distance_m, d);
      sum += d;
      sum_sq += d * d;
    }
    if (preds.size() > 1) s.std_m = (var / static_cast<double>(preds.size() - 1)).cwiseSqrt();
    s.mean_distance_m /= static_cast<double>(preds.size());
    summary.max_distance_m = std::max(summary.max_distance_m, s.max_distance_m);
    summary.predictions += s.samples;
    summary.points.push_back(s);
  }
  if (summary.predictions > 0) {
    summary.mean_distance_m = sum / summary.predictions;
    summary.rms_distance_m = std::sqrt(sum_sq / summary.predictions);
  }
  return summary;
}

bool CrossValidationOptions::IsValid(std::string* why) const {
  if (folds < 2) {
    if (why) *why = "folds must be at least 2, got " + std::to_string(folds);
    return false;
  }
  return true;
}

CrossValidationResult CrossValidate(const std::vector<FixedPointSample>& samples,
                                    const PointSolver& solve, const SolverOptions& solver_options,
                                    const CrossValidationOptions& options) {
  CrossValidationResult cv;
  std::string why;
  if (!options.IsValid(&why)) {
    cv.message = why;
    return cv;
  }
  if (samples.size() < 2) {
    cv.message = "cross-validation needs at least 2 samples, got " + std::to_string(samples.size());
    return cv;
  }
  cv.folds = std::min<int>(options.folds, static_cast<int>(samples.size()));
  std::vector<std::string> failures;
  for (int fold = 0; fold < cv.folds; ++fold) {
    std::vector<FixedPointSample> train, held_out;
    for (std::size_t i = 0; i < samples.size(); ++i)
      (static_cast<int>(i % static_cast<std::size_t>(cv.folds)) == fold ? held_out : train).push_back(samples[i]);
    const HandEyeResult r = solve(train, solver_options);
    if (!r.usable()) {
      ++cv.failed_folds;
      failures.push_back("fold " + std::to_string(fold + 1) + ": " + r.message);
      continue;
    }
    const Pose& x = r.camera_mount();
    std::map<int, Eigen::Vector3d> mean;
    for (const auto& [id, preds] : Predictions(train, x, solver_options.setup)) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& p : preds) m += p;
      mean[id] = m / static_cast<double>(preds.size());
    }
    for (const FixedPointSample& s : held_out) {
      for (const PointObservation& p : s.points) {
        const auto it = mean.find(p.point_id);
        if (it == mean.end()) continue;
        cv.errors_m.push_back((PredictInWorld(s, p.p_in_cam, x, solver_options.setup) - it->second).norm());
        cv.error_sample_ids.push_back(s.id);
      }
    }
  }
  if (cv.errors_m.empty()) {
    cv.message = failures.empty() ? "no held-out point is seen by the training samples"
                                  : "every fold failed; " + failures.front();
    return cv;
  }
  double sum = 0.0, sum_sq = 0.0;
  for (double e : cv.errors_m) {
    sum += e;
    sum_sq += e * e;
    cv.max_m = std::max(cv.max_m, e);
  }
  cv.mean_m = sum / static_cast<double>(cv.errors_m.size());
  cv.rms_m = std::sqrt(sum_sq / static_cast<double>(cv.errors_m.size()));
  cv.ok = true;
  if (!failures.empty()) {
    cv.message = std::to_string(failures.size()) + " of " + std::to_string(cv.folds) +
                 " folds failed (their samples are not scored); " + failures.front();
  } else {
    cv.message = "ok";
  }
  return cv;
}

PairedComparison ComparePerSample(const CrossValidationResult& a, const CrossValidationResult& b) {
  PairedComparison out;
  const auto per_sample = [](const CrossValidationResult& r) {
    std::map<std::string, std::pair<double, int>> mse;  // sum of squares, count
    for (std::size_t k = 0; k < r.errors_m.size() && k < r.error_sample_ids.size(); ++k) {
      auto& e = mse[r.error_sample_ids[k]];
      e.first += r.errors_m[k] * r.errors_m[k];
      ++e.second;
    }
    return mse;
  };
  const auto ma = per_sample(a), mb = per_sample(b);
  std::vector<double> d;
  for (const auto& [id, ea] : ma) {
    const auto it = mb.find(id);
    if (it == mb.end()) continue;
    const double mse_a = ea.first / ea.second, mse_b = it->second.first / it->second.second;
    d.push_back(mse_a - mse_b);
    if (mse_a < mse_b) ++out.a_better;
  }
  out.samples = static_cast<int>(d.size());
  if (d.size() < 2) {
    out.message = "a paired comparison needs at least 2 samples scored by both, got " + std::to_string(d.size());
    return out;
  }
  double mean = 0.0;
  for (double x : d) mean += x;
  mean /= static_cast<double>(d.size());
  double var = 0.0;
  for (double x : d) var += (x - mean) * (x - mean);
  var /= static_cast<double>(d.size() - 1);
  out.mean_difference_m2 = mean;
  out.standard_error_m2 = std::sqrt(var / static_cast<double>(d.size()));
  out.ok = true;
  out.message = "ok";
  return out;
}

}  // namespace handeye::evaluation
