// Ground-truth-free metrics of fixed-point calibrations (DESIGN.md section 7): where each sample
// puts the fixed points under an estimated hand-eye transform, how far apart those predictions
// are (spread), and how well a calibration on some samples predicts the points seen in the others
// (k-fold cross-validation). Frames: docs/FRAMES.md; metres.
//
// Eye-in-hand: the points are fixed in the base frame, p_in_base = base_from_flange * X * p_in_cam
// with X = flange_from_cam. Eye-to-hand: they ride on the flange, p_in_flange =
// inverse(base_from_flange) * X * p_in_cam with X = base_from_cam. Both are called "in the world"
// below (the frame in which the points do not move).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/solvers/types.h"

namespace handeye::evaluation {

// The point `p_in_cam` of a sample mapped to the world frame under the camera mount `x`.
Eigen::Vector3d PredictInWorld(const FixedPointSample& sample, const Eigen::Vector3d& p_in_cam,
                               const Pose& x, Setup setup);

struct PointSpread {
  int point_id = 0;
  int samples = 0;                                 // samples that see this point
  Eigen::Vector3d mean_m = Eigen::Vector3d::Zero();  // mean predicted position, world frame
  Eigen::Vector3d std_m = Eigen::Vector3d::Zero();   // standard deviation per axis (n - 1)
  Eigen::Vector3d range_m = Eigen::Vector3d::Zero(); // max - min per axis (seed 000 Fig. 8)
  double mean_distance_m = 0.0;                    // mean distance of the predictions to mean_m
  double max_distance_m = 0.0;
};

struct SpreadSummary {
  std::vector<PointSpread> points;  // by point id
  int predictions = 0;              // sample-point pairs
  double mean_distance_m = 0.0;     // over every prediction, to its point's mean
  double max_distance_m = 0.0;
  double rms_distance_m = 0.0;
};

// Spread of every point id of `samples` under `x`. Points seen by one sample only have zero spread.
SpreadSummary FixedPointSpread(const std::vector<FixedPointSample>& samples, const Pose& x,
                               Setup setup);

struct CrossValidationOptions {
  // Five folds: 80 % of the samples calibrate, which keeps a 20-sample session well above the
  // methods' minimum, and every sample is predicted once.
  int folds = 5;
  bool IsValid(std::string* why) const;
};

using PointSolver =
    std::function<HandEyeResult(const std::vector<FixedPointSample>&, const SolverOptions&)>;

struct CrossValidationResult {
  bool ok = false;
  std::string message;         // why it could not be computed, or which folds failed
  int folds = 0;               // folds actually used (at most the number of samples)
  int failed_folds = 0;        // folds whose calibration was not usable (their samples skipped)
  // One per held-out sample and point id that the training samples also see: the distance of
  // the held-out prediction to the mean of the training predictions of that point.
  std::vector<double> errors_m;
  std::vector<std::string> error_sample_ids;  // the held-out sample of each error, same order
  double mean_m = 0.0, rms_m = 0.0, max_m = 0.0;
};

// k-fold prediction error. Sample i (input order) is in fold i mod k, so the result is
// deterministic. Each fold calibrates `solve` on the other folds with `solver_options`.
CrossValidationResult CrossValidate(const std::vector<FixedPointSample>& samples,
                                    const PointSolver& solve, const SolverOptions& solver_options,
                                    const CrossValidationOptions& options = {});

// Whether one method's k-fold error differs from another's by more than the samples resolve: per
// held-out sample, the mean squared error of its points under `a` minus that under `b`, and the
// mean and standard error (n - 1) of those differences over the samples both scored. A paired
// comparison: the common part of the two errors (robot and PnP error of the held-out image)
// cancels, so it resolves smaller differences than the two RMS values alone.
struct PairedComparison {
  bool ok = false;
  std::string message;
  int samples = 0;                    // samples scored by both
  double mean_difference_m2 = 0.0;    // mean over samples of MSE_a - MSE_b (m^2)
  double standard_error_m2 = 0.0;     // its standard error
  int a_better = 0;                   // samples with MSE_a < MSE_b
};
PairedComparison ComparePerSample(const CrossValidationResult& a, const CrossValidationResult& b);

}  // namespace handeye::evaluation
