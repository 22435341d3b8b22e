// The batch comparison behind `handeye compare` (docs/REPORT.md): every method of the registry
// (lib/solvers/registry.h) on one dataset, each timed, each scored by the same metrics:
//   - without ground truth: the spread of the target in the world frame (the common residuals),
//     the spread of the fixed points (board corners or measured points), the k-fold prediction
//     error, the agreement between methods, the rejected samples with their reasons;
//   - with truth.yaml: the error of the camera mount, and seed 000's Table 2 (distance of each
//     test sample's predicted P_B to the true point).
// A method that cannot run on the dataset gets a reason instead of a result. Nothing here prints:
// long runs report through a ProgressCallback.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "handeye/evaluation/crossval.h"
#include "handeye/evaluation/metrics.h"
#include "handeye/evaluation/observations.h"
#include "handeye/evaluation/point_accuracy.h"
#include "handeye/io/dataset.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/reprojection_options.h"

namespace handeye::evaluation {

// One step of a long run: `done` of `total` steps finished, `what` is the step just finished.
struct Progress {
  int done = 0;
  int total = 0;
  std::string what;
};
using ProgressCallback = std::function<void(const Progress&)>;

// What a dataset offers the methods: target poses, fixed points, or both, with the reason when
// one of them is missing.
struct DatasetInputs {
  std::optional<Observations> poses;
  std::string no_poses;  // why `poses` is empty
  std::optional<FixedPointObservations> points;
  std::string no_points;  // why `points` is empty
  // Corner pixels of the images the target poses came from (MethodInput::kCorners).
  std::optional<CornerObservations> corners;
  std::string no_corners;  // why `corners` is empty
  // One line: layout, setup, how many samples have what.
  std::string summary;
  // Fixed points read from depth at the image points: the image against the depth geometry of
  // the target (target_geometry.h), its one-line summary ("warning: " first when they disagree);
  // empty otherwise.
  std::string target_geometry;
};

// Builds the target poses when `need_poses` (or when the points come from the board corners), the
// fixed points when `need_points`, and the corner pixels whenever the target poses come from images. Throws ObservationError when target poses are needed, the
// dataset has no point files, and the poses cannot be built (no intrinsics, no board size...).
DatasetInputs PrepareInputs(const io::Dataset& dataset, const ObservationOptions& options,
                            bool need_poses, bool need_points);

// Empty when `method` can run on `inputs`, else why not (e.g. "needs target poses: ...").
std::string WhyNotRun(const MethodInfo& method, const DatasetInputs& inputs,
                      const SolverOptions& options);

// Runs `method` on `inputs` (WhyNotRun must be empty); sets result.method.
HandEyeResult RunMethod(const MethodInfo& method, const DatasetInputs& inputs,
                        const SolverOptions& options);

// Pairwise agreement of two methods' camera mounts.
struct Agreement {
  std::string a, b;
  double rotation_deg = 0.0;
  double translation_m = 0.0;
};

// One method on one dataset.
struct MethodRun {
  std::string method;
  std::string input;          // "target poses" | "fixed points"
  bool ran = false;
  std::string not_run_reason; // when !ran
  HandEyeResult result;       // when ran; result.elapsed_s is the solver's own time
  double wall_s = 0.0;        // wall-clock time of the run, input conversion included
  std::optional<TruthError> truth_error;
  std::optional<SpreadSummary> point_spread;        // fixed points (corners) in the world frame
  std::optional<CrossValidationResult> crossval;    // k-fold prediction error at the fixed points
  std::optional<PointAccuracy> point_accuracy;      // seed 000 Table 2 (needs true points)
  // Without true points: the same statistics of the reference point over the calibration samples
  // against the mean of their predictions (seed 000 Fig. 8 without ground truth).
  std::optional<PointAccuracy> point_fluctuation;
  std::vector<RejectedSample> dropped_before_solving;  // samples the input stage dropped
  // The options a corner-pixel method (reprojection) ran with: SolverOptions::reprojection.
  std::optional<ReprojectionOptions> reprojection_options;
};

struct CompareOptions {
  ObservationOptions observations;
  // Cross-validation folds (crossval.h: five keep 80 % of a 20-sample session for calibrating).
  CrossValidationOptions crossval;
  bool run_crossval = true;
  // Point id of seed 000's P for Table 2 and Fig. 8 (corner 0 of a board).
  int reference_point_id = 0;
  // Methods not to run on this dataset, with the reason the report gives (e.g. the user skipped a
  // method that takes minutes on a large board). They get a not-run row like an inapplicable one.
  std::map<std::string, std::string> skip;
  // Called with the prepared inputs before any method runs (handeye compare runs the convention
  // check there, convention_check.h); an exception it throws stops the comparison.
  std::function<void(const io::Dataset&, const DatasetInputs&)> before_solving;
};

struct DatasetComparison {
  std::string dataset_dir;
  std::string name;  // folder name
  std::string layout;
  Setup setup = Setup::kEyeInHand;
  int samples = 0;
  std::string inputs_summary;
  std::vector<std::string> notes;           // dataset notes (never errors)
  std::optional<io::Truth> truth;
  std::string truth_points_source;          // empty when there are no true points
  std::string test_source;                  // where the Table 2 test samples come from
  std::vector<MethodRun> runs;              // registry order
  std::vector<Agreement> agreement;         // every pair of usable methods, registry order
};

// Every method of `methods` on `dataset`. `solver_options.setup` is overwritten with the
// dataset's setup. Throws ObservationError as PrepareInputs; a dataset that offers no input to
// some or all methods gives them a not-run reason instead.
DatasetComparison CompareOnDataset(const io::Dataset& dataset,
                                   const std::vector<const MethodInfo*>& methods,
                                   SolverOptions solver_options, const CompareOptions& options = {},
                                   const ProgressCallback& progress = {});

// Pose samples of fixed-point samples that all carry cam_from_target (empty optional otherwise),
// so that AX = XB methods can be scored at the same fixed points as the point methods.
std::optional<std::vector<PoseSample>> PoseSamplesOf(const std::vector<FixedPointSample>& samples);

}  // namespace handeye::evaluation
