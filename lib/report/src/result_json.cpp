#include "handeye/report/result_json.h"

#include "handeye/solvers/robot_world_options.h"

namespace handeye::report {

nlohmann::json PoseToJson(const Pose& pose) {
  nlohmann::json matrix = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < 4; ++j) row.push_back(pose.matrix()(i, j));
    matrix.push_back(row);
  }
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // canonical sign: w >= 0
  const Eigen::Vector3d w = LogSO3(pose.linear());
  const Eigen::Vector3d& t = pose.translation();
  return {{"matrix", matrix},
          {"translation_m", {t.x(), t.y(), t.z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"rotation_vector_rad", {w.x(), w.y(), w.z()}}};
}

nlohmann::json UncertaintyToJson(const MountUncertainty& u) {
  nlohmann::json j = {{"available", u.available}, {"message", u.message}};
  if (!u.available) return j;
  j["rotation_sigma_deg"] = u.rotation_sigma_deg;
  j["translation_sigma_mm"] = 1000.0 * u.translation_sigma_m;
  j["rotation_axis_sigma_deg"] = {u.rotation_axis_sigma_deg.x(), u.rotation_axis_sigma_deg.y(),
                                  u.rotation_axis_sigma_deg.z()};
  j["translation_axis_sigma_mm"] = {1000.0 * u.translation_axis_sigma_m.x(),
                                    1000.0 * u.translation_axis_sigma_m.y(),
                                    1000.0 * u.translation_axis_sigma_m.z()};
  nlohmann::json cov = nlohmann::json::array();
  for (int r = 0; r < 6; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 6; ++c) row.push_back(u.covariance(r, c));
    cov.push_back(row);
  }
  j["covariance"] = cov;
  j["covariance_parameters"] = "(w [rad], dt [m]): mount = (R Exp(w), t + dt)";
  j["noise_sigma"] = u.noise_sigma;
  j["noise_unit"] = u.noise_unit;
  j["dof"] = u.dof;
  return j;
}

// The robot-world method's fit: its noise levels and its own per-sample residuals under the
// AX = ZB model (docs/METHOD_ROBOT_WORLD.md).
nlohmann::json RobotWorldToJson(const RobotWorldDiagnostics& d) {
  nlohmann::json residuals = nlohmann::json::array();
  for (const RobotWorldResidual& s : d.residuals)
    residuals.push_back({{"id", s.id}, {"rotation_deg", s.rotation_deg}, {"translation_m", s.translation_m}});
  return {{"rotation_sigma_deg", d.rotation_sigma_rad * 180.0 / 3.14159265358979323846},
          {"translation_sigma_mm", 1000.0 * d.translation_sigma_m},
          {"translation_axis_sigma_mm",
           {1000.0 * d.translation_axis_sigma_m[0], 1000.0 * d.translation_axis_sigma_m[1],
            1000.0 * d.translation_axis_sigma_m[2]}},
          {"translation_noise", d.translation_per_axis ? "per camera axis" : "isotropic"},
          {"noise_estimated", d.noise_estimated},
          {"noise_refits", d.noise_refits},
          {"converged", d.converged},
          {"dof", d.dof},
          {"residual_definition",
           "per sample: the measured cam_from_target against the predicted hand_from_cam^-1 * "
           "world_from_hand^-1 * world_from_target"},
          {"residuals", residuals}};
}

// Fixed-point methods: the 1-sigma of every fixed point in the world frame (P_B), by point id.
nlohmann::json PointUncertaintyToJson(const std::vector<PointUncertainty>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const PointUncertainty& p : points) {
    nlohmann::json cov = nlohmann::json::array();
    for (int r = 0; r < 3; ++r)
      cov.push_back({p.covariance(r, 0), p.covariance(r, 1), p.covariance(r, 2)});
    out.push_back({{"point_id", p.point_id},
                   {"p_in_world_m", {p.p_in_world_m.x(), p.p_in_world_m.y(), p.p_in_world_m.z()}},
                   {"sigma_mm", 1000.0 * p.sigma_m},
                   {"axis_sigma_mm",
                    {1000.0 * p.axis_sigma_m.x(), 1000.0 * p.axis_sigma_m.y(),
                     1000.0 * p.axis_sigma_m.z()}},
                   {"covariance_m2", cov}});
  }
  return out;
}

// Closed-loop's observations (one point of one sample) removed or re-admitted by its point test.
nlohmann::json ScreenedPointsToJson(const std::vector<ScreenedPoint>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const ScreenedPoint& p : points) {
    nlohmann::json j = {{"sample", p.sample_id},
                        {"point_id", p.point_id},
                        {"statistic", p.statistic},
                        {"dof", 3},
                        {"threshold", p.threshold},
                        {"robust_z", p.robust_z}};
    if (!p.reason.empty()) j["reason"] = p.reason;
    out.push_back(j);
  }
  return out;
}

nlohmann::json ScreeningToJson(const std::vector<ScreeningIteration>& iterations) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < iterations.size(); ++k) {
    const ScreeningIteration& it = iterations[k];
    nlohmann::json samples = nlohmann::json::array();
    for (const ScreeningSample& s : it.samples) {
      samples.push_back({{"id", s.id},
                         {"p_in_base_m", {s.p_in_base.x(), s.p_in_base.y(), s.p_in_base.z()}},
                         {"z_score", {s.z_score.x(), s.z_score.y(), s.z_score.z()}},
                         {"statistic", s.statistic},
                         {"dof", s.dof},
                         {"threshold", s.threshold},
                         {"accepted", s.accepted}});
    }
    nlohmann::json removed = nlohmann::json::array();
    for (const RejectedSample& r : it.removed) removed.push_back({{"id", r.id}, {"reason", r.reason}});
    nlohmann::json j = {{"iteration", k + 1},
                        {"rule", ToString(it.rule)},
                        {"z_range_m", it.z_range_m},
                        {"samples", samples},
                        {"removed", removed},
                        {"readmitted", it.readmitted}};
    if (it.points_tested > 0) {
      j["point_threshold"] = it.point_threshold;
      j["points_tested"] = it.points_tested;
      j["removed_points"] = ScreenedPointsToJson(it.removed_points);
      j["readmitted_points"] = ScreenedPointsToJson(it.readmitted_points);
    }
    out.push_back(j);
  }
  return out;
}

nlohmann::json ReprojectionOptionsToJson(const ReprojectionOptions& o) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  nlohmann::json robot = {{"modelled", o.robot_noise}};
  if (o.robot_noise) {
    robot["model"] = ToString(o.robot_noise_model);
    robot["frame"] = ToString(o.robot_noise_frame);
    robot["rotation_sigma_deg"] = o.robot_rotation_sigma_rad * kDegPerRad;
    robot["translation_sigma_mm"] = 1000.0 * o.robot_translation_sigma_m;
    robot["rotation_sigma"] = o.robot_rotation_sigma_rad > 0.0 ? "known (per axis)" : "estimated";
    robot["translation_sigma"] = o.robot_translation_sigma_m > 0.0 ? "known (per axis)" : "estimated";
    robot["settle_fraction"] = o.settle_fraction;
    robot["max_noise_iterations"] = o.max_noise_iterations;
    robot["noise_tolerance"] = o.noise_tolerance;
  }
  return {{"loss", ToString(o.loss)},
          {"loss_scale_px", o.loss_scale_px},
          {"refine_intrinsics", o.refine_intrinsics},
          {"robot_noise", robot},
          {"max_iterations", o.max_iterations},
          {"step_tolerance", o.step_tolerance}};
}

nlohmann::json ResultToJson(const HandEyeResult& r, const RunContext& context) {
  nlohmann::json j;
  j["method"] = r.method;
  j["setup"] = ToString(r.setup);
  j["status"] = ToString(r.status);
  j["usable"] = r.usable();
  j["message"] = r.message;
  j["dataset"] = context.dataset_dir;
  j["tool_version"] = context.tool_version;
  if (r.usable()) {
    if (r.setup == Setup::kEyeInHand) {
      j["flange_from_cam"] = PoseToJson(r.flange_from_cam);
      j["base_from_target"] = PoseToJson(r.base_from_target);
    } else {
      j["base_from_cam"] = PoseToJson(r.base_from_cam);
      j["flange_from_target"] = PoseToJson(r.flange_from_target);
    }
    const evaluation::TargetSpread s = evaluation::SpreadOf(r);
    j["target_spread"] = {{"samples", s.samples},
                          {"mean_translation_m", s.mean_translation_m},
                          {"max_translation_m", s.max_translation_m},
                          {"rms_translation_m", s.rms_translation_m},
                          {"mean_rotation_deg", s.mean_rotation_deg},
                          {"max_rotation_deg", s.max_rotation_deg}};
    if (context.truth) {
      const evaluation::TruthError e = evaluation::CompareToTruth(r, *context.truth);
      j["error_vs_truth"] = {{"rotation_deg", e.rotation_deg}, {"translation_m", e.translation_m}};
    }
  }
  j["residual_definition"] =
      "per sample: world_from_hand * hand_from_cam * cam_from_target against the mean target pose";
  nlohmann::json residuals = nlohmann::json::array();
  for (const SampleResidual& s : r.residuals)
    residuals.push_back({{"id", s.id}, {"rotation_deg", s.rotation_deg},
                         {"translation_m", s.translation_m}});
  j["residuals"] = residuals;
  nlohmann::json rejected = nlohmann::json::array();
  for (const RejectedSample& s : context.dropped_before_solving)
    rejected.push_back({{"id", s.id}, {"stage", "input"}, {"reason", s.reason}});
  for (const RejectedSample& s : r.rejected)
    rejected.push_back({{"id", s.id}, {"stage", "solver"}, {"reason", s.reason}});
  j["rejected"] = rejected;
  const FixedPointDiagnostics& fp = *r.fixed_point;
  // Observations left out of the samples kept (closed-loop's point test, when it ran).
  bool points_screened = false;
  for (const ScreeningIteration& it : fp.screening) points_screened = points_screened || it.points_tested > 0;
  if (points_screened) j["rejected_observations"] = ScreenedPointsToJson(r.rejected_points);
  j["warnings"] = r.warnings;
  j["screening"] = ScreeningToJson(fp.screening);
  j["iterations"] = r.iterations;
  j["uncertainty"] = UncertaintyToJson(r.uncertainty);
  if (r.target_uncertainty.available) j["target_uncertainty"] = UncertaintyToJson(r.target_uncertainty);
  if (r.robot_world.has_value()) j["robot_world"] = RobotWorldToJson(*r.robot_world);
  if (fp.noise_levels.tested) {
    const NoiseLevelTest& c = fp.noise_levels;
    const WeightingChoice& w = fp.weighting;
    nlohmann::json candidates = nlohmann::json::array();
    for (const auto& [kind, error_m] : w.candidates)
      candidates.push_back({{"weighting", ToString(kind)}, {"cv5_mean_m", error_m}});
    j["noise_model"] = {{"message", c.message},
                        {"likelihood_ratio", c.lr_statistic},
                        {"threshold", c.threshold},
                        {"configured_rejected", c.estimated},
                        {"configured_scale", c.configured_scale},
                        {"fitted_depth_sigma_at_1m_m", c.depth_sigma_at_1m_m},
                        {"fitted_pixel_sigma_px", c.pixel_sigma_px},
                        {"fitted_isotropic_sigma_m", c.isotropic_sigma_m},
                        {"residuals", c.residuals},
                        {"weighting", ToString(w.weighting)},
                        {"weighting_z", w.z},
                        {"weighting_threshold", w.threshold},
                        {"candidates", candidates}};
    const SharedErrorTest& s = fp.shared_error;
    if (s.tested)
      j["noise_model"]["shared_error"] = {{"detected", s.detected},
                                          {"statistic", s.statistic},
                                          {"dof", s.dof},
                                          {"threshold", s.threshold}};
  }
  if (!fp.point_uncertainty.empty()) j["point_uncertainty"] = PointUncertaintyToJson(fp.point_uncertainty);
  if (r.reprojection->rms_px > 0.0) j["reprojection_rms_px"] = r.reprojection->rms_px;
  j["elapsed_s"] = r.elapsed_s;
  return j;
}

}  // namespace handeye::report
