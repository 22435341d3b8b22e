#include "handeye/solvers/grid.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <map>
#include <sstream>

#include "grid_internal.h"
#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

Eigen::Vector3d Position(const PoseSample& s) { return s.cam_from_target.translation(); }

// flange_r_from_flange_j from the recorded robot poses.
Pose Relative(const PoseSample& r, const PoseSample& j) {
  return r.base_from_flange.inverse() * j.base_from_flange;
}

std::string Fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

struct Failure {
  SolveStatus status;
  std::string message;
};

// ---- segments -----------------------------------------------------------------------------

GridSegments FromLabels(const std::vector<PoseSample>& samples,
                        const std::vector<GridLabel>& labels, Failure* failure) {
  GridSegments seg;
  seg.source = "plan labels";
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < samples.size(); ++i) index[samples[i].id] = i;
  std::map<int, std::vector<std::size_t>> translation, rotation;
  for (const GridLabel& l : labels) {
    const auto it = index.find(l.id);
    if (it == index.end()) continue;  // a planned pose without an observation: dropped upstream
    if (l.role == GridRole::kTranslation) translation[l.group].push_back(it->second);
    else if (l.role == GridRole::kRotation) rotation[l.group].push_back(it->second);
    else seg.compensation.push_back(it->second);
  }
  for (auto& [g, v] : translation)
    if (v.size() >= 2) seg.translation_groups.push_back(v);
  for (auto& [g, v] : rotation)
    if (v.size() >= 2) seg.rotation_groups.push_back(v);
  (void)failure;
  return seg;
}


// ---- rotation -----------------------------------------------------------------------------

bool RotationFromDirections(const std::vector<PoseSample>& samples, const GridSegments& seg,
                            const GridOptions& grid, Eigen::Matrix3d* cam_r_flange, int* pairs,
                            Failure* failure) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();  // column k: sum of -sign(d_k) dp along axis k
  int count[3] = {0, 0, 0};
  const double cos_tol = std::cos(grid.axis_tolerance_deg * kDegToRad);
  for (const auto& g : seg.translation_groups)
    for (std::size_t a = 0; a < g.size(); ++a)
      for (std::size_t b = a + 1; b < g.size(); ++b) {
        const Eigen::Vector3d d = Relative(samples[g[a]], samples[g[b]]).translation();
        if (d.norm() < grid.min_translation_m) continue;
        Eigen::Index k;
        d.cwiseAbs().maxCoeff(&k);
        if (std::abs(d(k)) < cos_tol * d.norm()) continue;  // not along a flange axis
        const Eigen::Vector3d dp = Position(samples[g[b]]) - Position(samples[g[a]]);
        sum.col(k) += (d(k) > 0 ? -1.0 : 1.0) * dp;
        ++count[k];
        ++*pairs;
      }
  const int axes = (count[0] > 0) + (count[1] > 0) + (count[2] > 0);
  if (axes < 2) {
    failure->status = SolveStatus::kDegenerate;
    failure->message = "grid (directions): translations along at least two flange axes are needed; "
                       "found pairs along X/Y/Z: " + std::to_string(count[0]) + "/" +
                       std::to_string(count[1]) + "/" + std::to_string(count[2]) +
                       " (a translation counts when within axis_tolerance_deg = " +
                       Fmt(grid.axis_tolerance_deg) + " deg of a flange axis)";
    return false;
  }
  Eigen::Matrix3d t;
  for (int k = 0; k < 3; ++k) t.col(k) = count[k] > 0 ? sum.col(k).normalized() : Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    if (count[k] == 0) t.col(k) = t.col((k + 1) % 3).cross(t.col((k + 2) % 3)).normalized();
  *cam_r_flange = ProjectToSO3(t);
  return true;
}

bool RotationFromRegistration(const std::vector<PoseSample>& samples, const GridSegments& seg,
                              Eigen::Matrix3d* cam_r_flange, int* pairs, Failure* failure) {
  std::vector<Eigen::Vector3d> q, p;
  for (const auto& g : seg.translation_groups) {
    std::vector<Eigen::Vector3d> gq, gp;
    for (std::size_t i : g) {
      gq.push_back(-Relative(samples[g[0]], samples[i]).translation());  // negated grid (erratum)
      gp.push_back(Position(samples[i]));
    }
    Eigen::Vector3d mq = Eigen::Vector3d::Zero(), mp = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < gq.size(); ++k) {
      mq += gq[k];
      mp += gp[k];
    }
    mq /= static_cast<double>(gq.size());
    mp /= static_cast<double>(gp.size());
    for (std::size_t k = 0; k < gq.size(); ++k) {
      q.push_back(gq[k] - mq);
      p.push_back(gp[k] - mp);
    }
    *pairs += static_cast<int>(g.size()) - 1;
  }
  Eigen::Matrix3Xd mq(3, q.size()), mp(3, p.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    mq.col(k) = q[k];
    mp.col(k) = p[k];
  }
  const Eigen::Vector3d sv = (mq * mq.transpose()).selfadjointView<Eigen::Lower>().eigenvalues();
  // Eigenvalues ascending: the middle one is zero when the grid is collinear.
  if (q.size() < 3 || !(sv(1) > 1e-12 * std::max(sv(2), 1e-300))) {
    failure->status = SolveStatus::kDegenerate;
    failure->message = "grid (registration): the pure translations are collinear or too few (" +
                       std::to_string(q.size()) +
                       " grid positions); at least 3 positions spanning a plane are needed";
    return false;
  }
  const Eigen::Matrix4d t = Eigen::umeyama(mq, mp, false);
  *cam_r_flange = t.topLeftCorner<3, 3>();
  return true;
}

// ---- position -----------------------------------------------------------------------------

struct Lines {
  std::vector<Eigen::Vector3d> points, directions;
};

// Reference and corrected positions of one rotation pair.
struct RotationPair {
  Eigen::Vector3d p_ref, p_corrected, axis_in_cam;
  Eigen::Vector3d axis_in_flange;
  double beta_rad;
};

std::vector<RotationPair> RotationPairs(const std::vector<PoseSample>& samples,
                                        const std::vector<std::size_t>& g,
                                        const Eigen::Matrix3d& cam_r_flange,
                                        const GridOptions& grid) {
  std::vector<RotationPair> out;
  for (std::size_t k = 1; k < g.size(); ++k) {
    const Pose d = Relative(samples[g[0]], samples[g[k]]);
    const Eigen::Vector3d w = LogSO3(d.linear());
    const double beta = w.norm();
    // A rotation planned at exactly the threshold (jia2024: 6 deg in 3 steps of 2 deg, the
    // default min_rotation_deg) is used: without the 1e-9 relative margin, the rounding of the
    // relative motion would decide it, and a change of base frame would change the answer under
    // noise (solvers/properties GridMethodProperties.BaseFrameChange).
    if (beta < grid.min_rotation_deg * kDegToRad * (1.0 - 1e-9)) continue;
    RotationPair rp;
    rp.p_ref = Position(samples[g[0]]);
    rp.p_corrected =
        Position(samples[g[k]]) + cam_r_flange * d.linear().transpose() * d.translation();
    rp.axis_in_flange = w / beta;
    rp.axis_in_cam = cam_r_flange * rp.axis_in_flange;
    rp.beta_rad = beta;
    out.push_back(rp);
  }
  return out;
}

void TwoPointLines(const std::vector<RotationPair>& pairs, Lines* lines) {
  for (const RotationPair& rp : pairs) {
    lines->points.push_back(TwoPointCentre(rp.p_ref, rp.p_corrected, rp.axis_in_cam, rp.beta_rad));
    lines->directions.push_back(rp.axis_in_cam);
  }
}

void CircleLines(const std::vector<RotationPair>& pairs, const GridOptions& grid, Lines* lines) {
  const double cos_tol = std::cos(grid.axis_tolerance_deg * kDegToRad);
  std::vector<bool> done(pairs.size(), false);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (done[i]) continue;
    std::vector<Eigen::Vector3d> pts = {pairs[i].p_ref, pairs[i].p_corrected};
    Eigen::Vector3d axis = pairs[i].axis_in_cam;
    for (std::size_t j = i + 1; j < pairs.size(); ++j) {
      const double c = pairs[j].axis_in_flange.dot(pairs[i].axis_in_flange);
      if (!done[j] && std::abs(c) >= cos_tol) {
        done[j] = true;
        pts.push_back(pairs[j].p_corrected);
        axis += (c > 0 ? 1.0 : -1.0) * pairs[j].axis_in_cam;
      }
    }
    Eigen::Vector3d centre, normal;
    double radius;
    if (pts.size() >= 3 && FitCircle3d(pts, &centre, &normal, &radius)) {
      lines->points.push_back(centre);
      lines->directions.push_back(axis.normalized());
    }
  }
}

// Largest angle between two lines of the set (folded to [0, 90] deg).
double AxisSpreadDeg(const std::vector<Eigen::Vector3d>& dirs) {
  double best = 0.0;
  for (std::size_t i = 0; i < dirs.size(); ++i)
    for (std::size_t j = i + 1; j < dirs.size(); ++j)
      best = std::max(best, std::acos(std::min(1.0, std::abs(dirs[i].dot(dirs[j])))));
  return best / kDegToRad;
}

double TargetSpread(const std::vector<PoseSample>& samples, const Pose& flange_from_cam) {
  std::vector<Eigen::Vector3d> t;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const PoseSample& s : samples) {
    t.push_back((s.base_from_flange * flange_from_cam * s.cam_from_target).translation());
    mean += t.back();
  }
  mean /= static_cast<double>(t.size());
  double sum = 0.0;
  for (const auto& v : t) sum += (v - mean).norm();
  return sum / static_cast<double>(t.size());
}

// Eq. (18)-(19) (kSphere) or the linear model (kLinear); fills the report, returns the compensated
// translation of flange_from_cam when applied.
bool Compensate(const std::vector<PoseSample>& samples, const std::vector<std::size_t>& comp,
                const GridOptions& grid, const Pose& estimate, GridCompensationReport* r,
                Eigen::Vector3d* translation) {
  r->attempted = true;
  r->translation_before_m = estimate.translation();
  const double fixed_rms = grid_internal::CommonFixedPoint(samples, comp, &r->planned_centre_in_flange);
  if (!(fixed_rms < grid.max_compensation_fixed_point_m)) {
    r->note = "compensation samples do not turn about one point (fixed-point RMS " +
              Fmt(fixed_rms * 1e3) + " mm > max_compensation_fixed_point_m)";
    return false;
  }
  std::vector<Eigen::Vector3d> cam_in_target;
  std::vector<Eigen::Matrix3d> target_r_flange;
  for (std::size_t i : comp) {
    cam_in_target.push_back(samples[i].cam_from_target.inverse().translation());
    target_r_flange.push_back(samples[i].cam_from_target.linear().transpose() *
                              estimate.linear().transpose());
  }
  Eigen::Vector3d centre;
  if (grid.compensation == GridCompensation::kSphere) {
    if (!FitSphere(cam_in_target, &centre, &r->sphere_radius_m, &r->condition)) {
      r->note = "sphere fit singular: the " + std::to_string(comp.size()) +
                " camera positions are coplanar or coincide (condition " + Fmt(r->condition) +
                "); nothing to compensate or too few distinct rotations";
      return false;
    }
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    double ss = 0.0;
    for (std::size_t k = 0; k < comp.size(); ++k) {
      delta += target_r_flange[k].transpose() * (cam_in_target[k] - centre);
      const double e = (cam_in_target[k] - centre).norm() - r->sphere_radius_m;
      ss += e * e;
    }
    r->delta_m = delta / static_cast<double>(comp.size());
    r->fit_rms_m = std::sqrt(ss / static_cast<double>(comp.size()));
  } else {
    // P_i = P + target_R_flange_i delta: 3n equations, 6 unknowns.
    const std::size_t n = comp.size();
    Eigen::MatrixXd a(3 * n, 6);
    Eigen::VectorXd b(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      a.block<3, 3>(3 * k, 0).setIdentity();
      a.block<3, 3>(3 * k, 3) = target_r_flange[k];
      b.segment<3>(3 * k) = cam_in_target[k];
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    r->condition = sv(5) > 0 ? sv(0) / sv(5) : std::numeric_limits<double>::infinity();
    if (!(sv(5) > 1e-9 * sv(0))) {
      r->note = "linear compensation singular: the compensation rotations are too similar";
      return false;
    }
    const Eigen::VectorXd sol = svd.solve(b);
    centre = sol.head<3>();
    r->delta_m = sol.tail<3>();
    r->fit_rms_m = std::sqrt((a * sol - b).squaredNorm() / static_cast<double>(n));
    r->sphere_radius_m = r->delta_m.norm();
  }
  *translation = r->planned_centre_in_flange + r->delta_m;
  r->applied = translation->allFinite();
  if (!r->applied) r->note = "compensation produced a non-finite translation";
  return r->applied;
}

// The segments of the grid: from the plan's labels when there are some (checked: no sample twice
// in one group, at least one id matching), else recognised from the robot poses.
bool SegmentsOf(const std::vector<PoseSample>& samples, const std::vector<GridLabel>& labels,
                const GridOptions& grid, GridSegments* segments, Failure* f) {
  if (labels.empty()) {
    *segments = RecogniseGridSegments(samples, grid);
    return true;
  }
  std::map<std::string, int> seen;
  std::map<std::string, int> seen_role;
  for (const GridLabel& l : labels) {
    ++seen[l.id];
    if (++seen_role[l.id + "/" + ToString(l.role) + "/" + std::to_string(l.group)] > 1) {
      *f = {SolveStatus::kInvalidInput, "grid: plan labels put sample " + l.id + " in " +
                                            ToString(l.role) + " group " +
                                            std::to_string(l.group) + " twice"};
      return false;
    }
  }
  std::size_t matched = 0;
  for (const PoseSample& s : samples) matched += seen.count(s.id);
  if (matched == 0) {
    *f = {SolveStatus::kInvalidInput,
          "grid: no sample id matches the plan labels (first label id: " + labels[0].id + ")"};
    return false;
  }
  Failure unused{SolveStatus::kConverged, ""};
  *segments = FromLabels(samples, labels, &unused);
  return true;
}

// Both kinds of segment are needed: translations for the rotation, rotations for the position.
bool CheckSegments(const GridSegments& seg, const GridOptions& grid, Failure* f) {
  if (seg.translation_groups.empty()) {
    *f = {SolveStatus::kDegenerate,
          "grid: no pure translations (" + seg.source +
              "): the rotation needs at least two poses with the same orientation (relative "
              "rotation below max_translation_rotation_deg = " +
              Fmt(grid.max_translation_rotation_deg) + " deg)"};
    return false;
  }
  if (seg.rotation_groups.empty()) {
    *f = {SolveStatus::kDegenerate,
          "grid: no rotation segments (" + seg.source +
              "): the position needs at least two poses rotated about one point (flange "
              "origin fixed within max_origin_motion_m = " +
              Fmt(grid.max_origin_motion_m * 1e3) + " mm, or labelled in the plan)"};
    return false;
  }
  return true;
}

// The flange origin in the camera frame: the point closest to every rotation axis line.
bool FlangeOrigin(const std::vector<PoseSample>& samples, const GridOptions& grid,
                  const Eigen::Matrix3d& cam_r_flange, GridReport* rep, Eigen::Vector3d* c,
                  Failure* f) {
  Lines lines;
  for (const auto& g : rep->segments.rotation_groups) {
    const std::vector<RotationPair> pairs = RotationPairs(samples, g, cam_r_flange, grid);
    rep->rotation_pairs += static_cast<int>(pairs.size());
    if (grid.position == GridPositionFrom::kTwoPoint) TwoPointLines(pairs, &lines);
    else CircleLines(pairs, grid, &lines);
  }
  rep->axis_lines = static_cast<int>(lines.points.size());
  if (lines.points.size() < 2) {
    std::string msg = "grid (" + std::string(ToString(grid.position)) + "): " +
                      std::to_string(lines.points.size()) + " rotation axis line(s) from " +
                      std::to_string(rep->rotation_pairs) + " rotation pair(s) (rotations of at least " +
                      Fmt(grid.min_rotation_deg) + " deg); at least two axes are needed";
    if (grid.position == GridPositionFrom::kCircle)
      msg += "; the circle fit needs 3 or more samples rotating about one axis (within " +
             Fmt(grid.axis_tolerance_deg) + " deg) in one rotation group";
    *f = {SolveStatus::kDegenerate, msg};
    return false;
  }
  const double spread = AxisSpreadDeg(lines.directions);
  if (spread < grid.min_axis_angle_deg) {
    *f = {SolveStatus::kDegenerate,
          "grid: every rotation is about nearly the same axis (largest angle between axes " +
              Fmt(spread) + " deg < min_axis_angle_deg = " + Fmt(grid.min_axis_angle_deg) +
              " deg): the flange origin along it is not observable"};
    return false;
  }
  if (!ClosestPointOfLines(lines.points, lines.directions, c)) {
    *f = {SolveStatus::kDegenerate, "grid: the rotation axes are parallel"};
    return false;
  }
  double ss = 0.0;
  for (std::size_t k = 0; k < lines.points.size(); ++k) {
    const Eigen::Vector3d v = *c - lines.points[k];
    ss += (v - lines.directions[k] * lines.directions[k].dot(v)).squaredNorm();
  }
  rep->line_rms_m = std::sqrt(ss / static_cast<double>(lines.points.size()));
  rep->flange_origin_in_cam = *c;
  return true;
}

// Seed 002 eq. (18)-(19) on the compensation samples; appends its note to `message`.
bool CompensateMount(const std::vector<PoseSample>& samples, const GridOptions& grid,
                     GridReport* rep, Pose* flange_from_cam, std::string* message,
                     std::vector<std::string>* warnings, Failure* f) {
  const GridSegments& seg = rep->segments;
  if (seg.compensation.size() < 4) {
    *f = {SolveStatus::kInvalidInput,
          "grid: compensation requested but " + std::to_string(seg.compensation.size()) +
              " compensation samples found (" + seg.source +
              "); eq. (18) needs at least 4 rotations about the estimated camera centre "
              "(handeye plan --method grid --estimate ...)"};
    return false;
  }
  GridCompensationReport& cr = rep->compensation;
  Eigen::Vector3d t;
  cr.spread_before_m = TargetSpread(samples, *flange_from_cam);
  if (Compensate(samples, seg.compensation, grid, *flange_from_cam, &cr, &t)) {
    Pose compensated = *flange_from_cam;
    compensated.translation() = t;
    cr.spread_after_m = TargetSpread(samples, compensated);
    cr.note = std::string(ToString(grid.compensation)) + " compensation moved the camera by " +
              Fmt((t - flange_from_cam->translation()).norm() * 1e3) + " mm (|delta| " +
              Fmt(cr.delta_m.norm() * 1e3) + " mm, fit RMS " + Fmt(cr.fit_rms_m * 1e3) +
              " mm, condition " + Fmt(cr.condition) + "); target spread " +
              Fmt(cr.spread_before_m * 1e3) + " -> " + Fmt(cr.spread_after_m * 1e3) + " mm (" +
              (cr.spread_after_m < cr.spread_before_m ? "improved" : "not improved") + ")";
    *flange_from_cam = compensated;
  } else {
    warnings->push_back("compensation not applied: " + cr.note);
  }
  *message += "; " + cr.note;
  return true;
}

}  // namespace

HandEyeResult SolveGrid(const std::vector<PoseSample>& samples, const GridOptions& grid,
                        const SolverOptions& options, const std::vector<GridLabel>& labels,
                        GridReport* report) {
  const auto start = std::chrono::steady_clock::now();
  HandEyeResult result;
  std::string name = std::string("grid-") + ToString(grid.rotation) + "-" + ToString(grid.position);
  if (grid.compensation != GridCompensation::kNone) name += std::string("-") + ToString(grid.compensation);
  GridReport local;
  GridReport& rep = report ? *report : local;
  rep = GridReport{};
  const auto fail = [&result, &name, &options, start](const Failure& f) {
    result.method = name;
    result.setup = options.setup;
    result.status = f.status;
    result.message = f.message;
    result.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  std::string why;
  if (!grid.IsValid(&why)) return fail({SolveStatus::kInvalidInput, why});
  if (options.setup != Setup::kEyeInHand)
    return fail({SolveStatus::kInvalidInput,
                 "grid: eye-in-hand only (seed 002 moves the camera on the flange); use another "
                 "method for eye-to-hand"});
  // The shared checks (ids, finite, orthonormal, count), but not the motion conditioning: pure
  // translations are most of this method's input and are checked below in the method's terms.
  SolverOptions base = options;
  base.min_motion_rotation_deg = 0.0;
  base.min_axis_angle_deg = 0.0;
  const InputCheck check = CheckSamples(samples, base);
  if (!check.ok() && check.status == SolveStatus::kInvalidInput)
    return fail({check.status, check.message});
  result.method = name;
  result.setup = options.setup;

  Failure f{SolveStatus::kConverged, ""};
  if (!SegmentsOf(samples, labels, grid, &rep.segments, &f)) return fail(f);
  const GridSegments& seg = rep.segments;
  if (!CheckSegments(seg, grid, &f)) return fail(f);
  // Rotation.
  Eigen::Matrix3d cam_r_flange;
  const bool rot_ok =
      grid.rotation == GridRotationFrom::kDirections
          ? RotationFromDirections(samples, seg, grid, &cam_r_flange, &rep.translation_pairs, &f)
          : RotationFromRegistration(samples, seg, &cam_r_flange, &rep.translation_pairs, &f);
  if (!rot_ok) return fail(f);
  rep.cam_r_flange = cam_r_flange;
  // Position.
  Eigen::Vector3d c;
  if (!FlangeOrigin(samples, grid, cam_r_flange, &rep, &c, &f)) return fail(f);
  Pose flange_from_cam = MakePose(cam_r_flange, c).inverse();
  // Compensation.
  std::string message = "rotation from " + std::string(ToString(grid.rotation)) + " (" +
                        std::to_string(rep.translation_pairs) + " translation pairs), position from " +
                        ToString(grid.position) + " (" + std::to_string(rep.axis_lines) +
                        " axis lines), segments " + seg.source;
  if (grid.compensation != GridCompensation::kNone &&
      !CompensateMount(samples, grid, &rep, &flange_from_cam, &message, &result.warnings, &f))
    return fail(f);
  FinishResult(samples, flange_from_cam, SolveStatus::kConverged, message, options, &result);
  result.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

MethodInfo GridMethodInfo(const std::string& name, GridRotationFrom rotation,
                          GridPositionFrom position, GridCompensation compensation) {
  GridOptions grid;
  grid.rotation = rotation;
  grid.position = position;
  grid.compensation = compensation;
  std::string description = std::string("Jia et al. (seed 002) space grid: rotation from ") +
                            ToString(rotation) + ", position from " + ToString(position);
  if (compensation != GridCompensation::kNone)
    description += std::string(", ") + ToString(compensation) + " compensation (eq. 18-19)";
  MethodInfo info;
  info.name = name;
  info.description = description;
  info.needs = "robot poses + target positions (cam_from_target) on a grid plan: pure flange "
               "translations and rotations about the flange origin (handeye plan --method grid)";
  info.notes = compensation == GridCompensation::kNone
                   ? "eye-in-hand only; segments recognised from the robot poses"
                   : "eye-in-hand only; needs >= 4 compensation poses turning about the estimated "
                     "camera centre";
  info.input = MethodInput::kTargetPoses;
  info.needs_target_poses = true;
  info.needs_plan = true;
  info.solve = [name, grid](const std::vector<PoseSample>& s, const SolverOptions& o) {
    HandEyeResult r = SolveGrid(s, grid, o);
    r.method = name;
    return r;
  };
  return info;
}

}  // namespace handeye
