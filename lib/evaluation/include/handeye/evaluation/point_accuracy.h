// Accuracy at a fixed point against its true position (seed 000 section 5.3: Table 2, Fig. 8 and
// Fig. 9): every test sample predicts the point in the world frame under an estimated camera
// mount, and the distance of that prediction to the true point is the sample's error. Used by
// `handeye evaluate` and `handeye compare`. Frames: docs/FRAMES.md; metres.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "handeye/geometry/fixed_point_types.h"
#include "handeye/geometry/target.h"
#include "handeye/io/dataset.h"

namespace handeye::evaluation {

struct PointPrediction {
  std::string id;                                      // test sample id
  Eigen::Vector3d p_in_world_m = Eigen::Vector3d::Zero();
  double distance_m = 0.0;                             // to the true point
};

struct PointAccuracy {
  int point_id = 0;
  Eigen::Vector3d true_p_in_world_m = Eigen::Vector3d::Zero();
  std::vector<PointPrediction> samples;  // test samples that see point_id, input order
  double mean_distance_m = 0.0;
  double variance_m2 = 0.0;              // sample variance (n - 1) of the distances
  double max_distance_m = 0.0;
  Eigen::Vector3d mean_m = Eigen::Vector3d::Zero();   // mean predicted P_B
  Eigen::Vector3d std_m = Eigen::Vector3d::Zero();    // per axis (n - 1)
  Eigen::Vector3d range_m = Eigen::Vector3d::Zero();  // max - min per axis (Fig. 8)
  // Every point id with a true position, every test sample: mean distance and count.
  double all_points_mean_distance_m = 0.0;
  int all_points_count = 0;
};

// True positions of the fixed points in the world frame (base for eye-in-hand, flange for
// eye-to-hand) from truth.yaml: its points_in_base, else its target pose and the board corners
// (chessboard datasets; not for point files, whose ids need not be corners). Empty when the
// dataset has no truth. `source` says which (empty when none).
std::map<int, Eigen::Vector3d> TruePointsOf(const io::Dataset& dataset, bool point_files,
                                            std::string* source);

// Accuracy of the mount `x` at `point_id` over `test` (every sample that sees it). samples is
// empty when none does.
PointAccuracy PointAccuracyOf(const std::vector<FixedPointSample>& test,
                              const std::map<int, Eigen::Vector3d>& true_points, int point_id,
                              const Pose& x, Setup setup);

}  // namespace handeye::evaluation
