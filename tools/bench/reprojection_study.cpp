// The study behind docs/METHOD_REPROJECTION.md, "Real data": on the real recordings, the 5-fold
// prediction error (lib/evaluation/crossval.h) of the reprojection method under each robot noise
// model, frame and known noise level, against the pose-based baselines on the same folds, the
// paired per-image comparison with the best baseline, how far the full-data X lies from Park's
// in the reprojection method's own 1-sigma, and how much of the PnP residual a per-corner offset
// shared by every image explains (a non-flat board or a wrong lens model). Not a test: it prints.
//   build/tools/bench/handeye_reprojection_study [DATASETS_DIR [NAME [extras]]]
// DATASETS_DIR defaults to ../shared/datasets; NAME selects one of visp-panda-d435-2022,
// visp-franka-d435-2025, rwhe-kuka1 (default: all three). `extras` runs only the two checks that
// are not in the table: the board scale changed by +-0.18 % (PROVENANCE.md of rwhe-kuka1: the
// scale of a joint fit) for park and the default, and the per-image pose correction
// B_i^-1 W (X C_i)^-1 that would make each PnP pose agree with the default's full-data fit.
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "handeye/evaluation/crossval.h"
#include "handeye/evaluation/observations.h"
#include "handeye/io/dataset.h"
#include "handeye/solvers/linear.h"
#include "handeye/solvers/registry.h"
#include "handeye/solvers/reprojection.h"
#include "recordings.h"

namespace handeye {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

using bench::Recording;
std::vector<Recording> Recordings() { return bench::RealRecordings(false); }

// Share of the PnP residual energy that one 3D offset per corner, shared by every image, explains
// (least squares per corner), and what chance alone would explain (3 parameters per corner).
void FlatnessDiagnostic(const CornerDataset& data) {
  const std::size_t nk = data.points_in_target.size();
  double total = 0.0, explained = 0.0;
  for (const CornerSample& s : data.samples)
    for (std::size_t k = 0; k < nk; ++k)
      total += (s.corners_px[k] - data.camera.Project(s.cam_from_target * data.points_in_target[k])).squaredNorm();
  for (std::size_t k = 0; k < nk; ++k) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    std::vector<Eigen::Matrix<double, 2, 3>> jacobians;
    std::vector<Eigen::Vector2d> residuals;
    for (const CornerSample& s : data.samples) {
      const Eigen::Vector3d q = data.points_in_target[k];
      const Eigen::Vector2d u0 = data.camera.Project(s.cam_from_target * q);
      Eigen::Matrix<double, 2, 3> j;
      for (int c = 0; c < 3; ++c) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[c] = 1e-6;  // 1 um: linear to ~1e-12 px, far above rounding at these pixel values
        j.col(c) = (data.camera.Project(s.cam_from_target * (q + e)) - u0) / 1e-6;
      }
      const Eigen::Vector2d r = s.corners_px[k] - u0;
      a += j.transpose() * j;
      b += j.transpose() * r;
      jacobians.push_back(j);
      residuals.push_back(r);
    }
    const Eigen::Vector3d d = a.ldlt().solve(b);
    for (std::size_t i = 0; i < residuals.size(); ++i)
      explained += residuals[i].squaredNorm() - (residuals[i] - jacobians[i] * d).squaredNorm();
  }
  const double corners = static_cast<double>(nk * data.samples.size());
  std::cout << "  PnP residual RMS " << std::sqrt(total / corners) << " px per corner; one 3D offset per corner explains "
            << 100.0 * explained / total << " % of it (chance: " << 100.0 * 3.0 * nk / (2.0 * corners) << " %)\n";
}

// The board (and so every PnP translation and point in the camera frame) scaled by `f`.
void ScaleBoard(double f, CornerDataset* corners, std::vector<FixedPointSample>* samples) {
  for (Eigen::Vector3d& q : corners->points_in_target) q *= f;
  for (CornerSample& s : corners->samples) s.cam_from_target.translation() *= f;
  for (FixedPointSample& s : *samples) {
    if (s.cam_from_target) s.cam_from_target->translation() *= f;
    for (PointObservation& p : s.points) p.p_in_cam *= f;
  }
}

int Extras(const evaluation::CornerObservations& corners, const evaluation::FixedPointObservations& fp,
           const SolverOptions& options) {
  for (double f : {1.0, 1.0018, 1.0 / 1.0018}) {
    CornerDataset c = corners.data;
    std::vector<FixedPointSample> samples = fp.samples;
    ScaleBoard(f, &c, &samples);
    std::map<std::string, const CornerSample*> by_id;
    for (const CornerSample& s : c.samples) by_id[s.id] = &s;
    const evaluation::PointSolver ml = [&](const std::vector<FixedPointSample>& train, const SolverOptions& o) {
      CornerDataset subset{c.camera, c.points_in_target, {}};
      for (const FixedPointSample& s : train) subset.samples.push_back(*by_id.at(s.id));
      return SolveReprojection(subset, o);
    };
    const evaluation::PointSolver park = [](const std::vector<FixedPointSample>& train, const SolverOptions& o) {
      std::vector<PoseSample> poses;
      for (const FixedPointSample& s : train) poses.push_back({s.id, s.base_from_flange, *s.cam_from_target});
      return SolvePark(poses, o);
    };
    std::cout << "  board scale " << std::setprecision(5) << f << ": park "
              << 1e3 * evaluation::CrossValidate(samples, park, options).rms_m << " mm, reprojection "
              << 1e3 * evaluation::CrossValidate(samples, ml, options).rms_m << " mm\n";
  }
  const HandEyeResult r = SolveReprojection(corners.data, options);
  if (!r.usable()) return 1;
  std::cout << "  per image, the correction D_i = B_i^-1 W (X C_i)^-1 of the default's full-data fit "
               "(rotation vector deg | translation mm):\n";
  for (const CornerSample& s : corners.data.samples) {
    const Pose world_from_hand = options.setup == Setup::kEyeInHand ? s.base_from_flange : Pose(s.base_from_flange.inverse());
    const Pose d = world_from_hand.inverse() * r.target_mount() * (r.camera_mount() * s.cam_from_target).inverse();
    std::cout << "    " << s.id << "  " << std::setprecision(4) << (kDeg * LogSO3(d.linear())).transpose() << " | "
              << (1e3 * d.translation()).transpose() << "\n";
  }
  return 0;
}

int Study(const std::string& root, const Recording& rec, bool extras) {
  const io::Dataset dataset = io::LoadDataset(root + "/" + rec.name, rec.load);
  evaluation::ObservationOptions obs_options;
  obs_options.from_images = true;
  obs_options.calibrate_intrinsics = rec.calibrate_intrinsics;
  const evaluation::Observations obs = evaluation::BuildObservations(dataset, obs_options);
  const evaluation::CornerObservations corners = evaluation::CornersFromImages(obs, dataset.Target());
  const evaluation::FixedPointObservations fp = evaluation::FixedPointsFromTargetPoses(obs, dataset.Target());
  std::map<std::string, const CornerSample*> by_id;
  for (const CornerSample& s : corners.data.samples) by_id[s.id] = &s;
  SolverOptions options;
  options.setup = dataset.setup;
  std::cout << std::fixed << std::setprecision(4) << rec.name << " (" << fp.samples.size() << " images, 5-fold RMS in mm)\n";
  if (extras) return Extras(corners, fp, options);

  std::map<std::string, evaluation::CrossValidationResult> baselines;
  for (const MethodInfo& m : Methods()) {
    if (m.input != MethodInput::kTargetPoses) continue;
    const evaluation::PointSolver solve = [&m](const std::vector<FixedPointSample>& train, const SolverOptions& o) {
      std::vector<PoseSample> poses;
      for (const FixedPointSample& s : train) poses.push_back({s.id, s.base_from_flange, *s.cam_from_target});
      return m.solve(poses, o);
    };
    baselines[m.name] = evaluation::CrossValidate(fp.samples, solve, options);
  }
  std::string best;
  for (const auto& [name, r] : baselines) {
    if (!r.ok || r.failed_folds > 0) continue;
    if (best.empty() || r.rms_m < baselines.at(best).rms_m) best = name;
    std::cout << "  " << std::left << std::setw(44) << name << std::right << 1e3 * r.rms_m << "\n";
  }
  if (best.empty()) {
    std::cout << "  no baseline ran on every fold\n";
    return 1;
  }
  std::cout << "  best baseline: " << best << " " << 1e3 * baselines.at(best).rms_m << "\n";

  const evaluation::PointSolver ml = [&](const std::vector<FixedPointSample>& train, const SolverOptions& o) {
    CornerDataset subset{corners.data.camera, corners.data.points_in_target, {}};
    for (const FixedPointSample& s : train) subset.samples.push_back(*by_id.at(s.id));
    return SolveReprojection(subset, o);
  };
  const auto run = [&](const std::string& label, const SolverOptions& o) {
    const evaluation::CrossValidationResult r = evaluation::CrossValidate(fp.samples, ml, o);
    std::cout << "  " << std::left << std::setw(44) << label << std::right;
    if (!r.ok || r.failed_folds > 0) {
      std::cout << " failed: " << r.message << "\n";
      return r;
    }
    const evaluation::PairedComparison p = evaluation::ComparePerSample(r, baselines.at(best));
    std::cout << 1e3 * r.rms_m << "  (" << std::showpos << 100.0 * (r.rms_m / baselines.at(best).rms_m - 1.0)
              << std::noshowpos << " %; paired MSE difference " << 1e6 * p.mean_difference_m2 << " +- "
              << 1e6 * p.standard_error_m2 << " mm^2, better on " << p.a_better << " of " << p.samples << ")\n";
    return r;
  };
  SolverOptions o = options;
  run("reprojection (default: isotropic, hand)", o);
  o.reprojection->robot_noise = false;
  run("--exact-robot-poses", o);
  o = options;
  o.reprojection->settle_fraction = 0.0;
  run("settle_fraction 0 (refit to convergence)", o);
  for (RobotNoiseFrame frame : {RobotNoiseFrame::kHand, RobotNoiseFrame::kWorld}) {
    for (RobotNoiseModel model : {RobotNoiseModel::kIsotropic, RobotNoiseModel::kPerAxis, RobotNoiseModel::kFullCovariance}) {
      if (frame == RobotNoiseFrame::kHand && model == RobotNoiseModel::kIsotropic) continue;  // the default
      o = options;
      o.reprojection->robot_noise_model = model;
      o.reprojection->robot_noise_frame = frame;
      run(std::string(ToString(model)) + ", " + ToString(frame), o);
    }
  }
  o = options;
  o.reprojection->refine_intrinsics = true;
  run("refined intrinsics", o);
  o = options;
  o.reprojection->loss = RobustLoss::kHuber;
  run("huber", o);
  for (double sr_deg : {0.01, 0.02, 0.05, 0.1}) {
    for (double st_mm : {0.2, 0.5, 2.0, 20.0}) {
      o = options;
      o.reprojection->robot_rotation_sigma_rad = sr_deg / kDeg;
      o.reprojection->robot_translation_sigma_m = st_mm * 1e-3;
      std::ostringstream label;
      label << "known robot level " << std::setprecision(2) << sr_deg << " deg, " << st_mm << " mm";
      run(label.str(), o);
    }
  }

  // The full-data X of the default against Park's, in the default's 1-sigma.
  std::vector<PoseSample> poses;
  for (const CornerSample& s : corners.data.samples) poses.push_back({s.id, s.base_from_flange, s.cam_from_target});
  const HandEyeResult park = SolvePark(poses, options);
  const HandEyeResult def = SolveReprojection(corners.data, options);
  if (park.usable() && def.usable() && def.uncertainty.available) {
    Eigen::Matrix<double, 6, 1> d;
    d << LogSO3(def.camera_mount().linear().transpose() * park.camera_mount().linear()),
        park.camera_mount().translation() - def.camera_mount().translation();
    std::cout << "  full data: park - reprojection: rotation " << (kDeg * d.head<3>()).transpose() << " deg, translation "
              << (1e3 * d.tail<3>()).transpose() << " mm; reprojection 1-sigma " << def.uncertainty.rotation_sigma_deg
              << " deg, " << 1e3 * def.uncertainty.translation_sigma_m << " mm; Mahalanobis^2 "
              << d.dot(def.uncertainty.covariance.ldlt().solve(d)) << " (6 dof)\n  " << def.uncertainty.message << "\n";
  }
  FlatnessDiagnostic(corners.data);
  return 0;
}

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : "../shared/datasets";
  const std::string only = argc > 2 ? argv[2] : "";
  const bool extras = argc > 3 && std::string(argv[3]) == "extras";
  int status = 0;
  try {
    for (const handeye::Recording& rec : handeye::Recordings())
      if (only.empty() || only == rec.name) status |= handeye::Study(root, rec, extras);
  } catch (const std::exception& e) {
    std::cerr << "handeye_reprojection_study: " << e.what() << "\n";
    return 2;
  }
  return status;
}
