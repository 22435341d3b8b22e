// The planner's information model and greedy design (internal to lib/evaluation; planner.h,
// docs/PLANNING.md section 1).
//
// Parameters: X = hand_from_cam (R Exp(w), t + dt) first, then the nuisance parameters of the
// model: the target mount W (R_W Exp(v), t_W + ds) for reprojection, one 3-vector per point id for
// fixed points. A station at robot pose T contributes the Fisher information
//   reprojection:  the pixels of every model point, u_k = Project(X^-1 Wh^-1 W q_k) + n, n ~ N(0,
//                  sigma_px^2 I2), with the robot's pose error d ~ N(0, Sigma_r) (Wh -> Wh (Exp(a),
//                  b), or (Exp(a), b) Wh in the world frame) eliminated: F = A - B (C + Sigma_r^-1)^-1
//                  B^T over the pixel Jacobians by (X, W) and by d, as the method does (its Schur
//                  complement of the stations); kept as a factor U (12 x rank <= 6), F = U U^T;
//   fixed points:  every visible point, p_k = X^-1 Wh^-1 P_k + n, n ~ N(0, s^2 Sigma(p_k)), Sigma the
//                  point noise model (PointCovarianceInCam), as FixedPointCramerRao; block-arrow
//                  (an X-X block, and an X-P and a P-P block per point it sees).
// Wh = WorldFromHand(T). The greedy scores a candidate by the X block of the covariance with it
// added: reprojection by the Woodbury update P - P U (I + U^T P U)^-1 U^T P of the 12 x 12
// covariance; fixed points by the Schur complement of the points, updated point by point, so a
// candidate costs O(points) whatever the number of point ids.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "handeye/evaluation/planner.h"

namespace handeye::evaluation::plan {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix63 = Eigen::Matrix<double, 6, 3>;

// One station's information.
struct StationInfo {
  Eigen::MatrixXd factor;  // reprojection: 12 x r, F = factor factor^T over (X, W)
  // Fixed points: F_xx, and per visible point (its index in PlanModel::points_in_world) F_xp, F_pp.
  Matrix6d xx = Matrix6d::Zero();
  std::vector<int> points;
  std::vector<Matrix63> xp;
  std::vector<Eigen::Matrix3d> pp;
};

class Information {
 public:
  explicit Information(const PlanModel& model);
  bool Arrow() const { return model_.kind == PlanModel::Kind::kFixedPoints; }
  int Points() const { return static_cast<int>(model_.points_in_world.size()); }
  // `point_ids`: the ids the station sees (fixed points; empty: every id of the model); ignored for
  // reprojection, whose stations see every model point.
  StationInfo Station(const Pose& base_from_flange, const std::vector<int>& point_ids) const;

 private:
  StationInfo Reprojection(const Pose& world_from_hand) const;
  StationInfo FixedPoints(const Pose& world_from_hand, const std::vector<int>& point_ids) const;
  const PlanModel& model_;
};

struct GreedyWeights {
  PlanOptions::Criterion criterion = PlanOptions::Criterion::kD;
  double rotation = 1.0;     // A-optimal: 1 / s_r^2 (rad^-2)
  double translation = 1.0;  // 1 / s_t^2 (m^-2)
};

// The information of the stations added so far, and the greedy D- or A-optimal choice of the
// next. The recorded stations may leave a direction of X unobserved: the criterion then uses a
// tiny ridge (candidates that observe it win), and Sigma() reports it as unobservable.
class Greedy {
 public:
  Greedy(const Information& information, const std::vector<StationInfo>& recorded, const GreedyWeights& weights);
  double Score(const StationInfo& station) const;  // the criterion with it added (lower is better)
  void Add(const StationInfo& station);
  // The best candidate not yet taken (-1 when every one is taken), without adding it.
  int BestOf(const std::vector<StationInfo>& candidates, const std::vector<bool>& taken) const;
  PlanSigma Sigma() const;

 private:
  double Criterion(const Matrix6d& xx_covariance) const;
  Matrix6d Schur() const;  // arrow: F_xx - sum F_xp F_pp^-1 F_px
  bool arrow_;
  GreedyWeights weights_;
  // Dense (reprojection): information and covariance (with the ridge) of every parameter.
  Eigen::MatrixXd information_, covariance_;
  // Arrow (fixed points): the blocks, and each point's term F_xp F_pp^-1 F_px of the Schur complement.
  Matrix6d xx_ = Matrix6d::Zero();
  std::vector<Matrix63> xp_;
  std::vector<Eigen::Matrix3d> pp_;
  std::vector<Matrix6d> term_;
  Matrix6d schur_ = Matrix6d::Zero();
  double ridge_ = 0.0;
};

// The 1-sigma of X from the covariance (6 x 6 block first) or the information of X alone.
PlanSigma SigmaOfCovariance(const Matrix6d& covariance);
PlanSigma SigmaOfXInformation(const Matrix6d& information);

}  // namespace handeye::evaluation::plan
