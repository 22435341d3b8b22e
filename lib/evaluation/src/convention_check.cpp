#include "handeye/evaluation/convention_check.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "handeye/solvers/linear.h"

namespace handeye::evaluation {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Angle and pitch (translation along the screw axis) of a rigid motion.
struct Screw {
  double angle = 0.0;
  double pitch = 0.0;
  bool pitch_ok = false;  // the angle is inside the pitch window
};

Screw ScrewOf(const Pose& m, double min_rad, double max_rad) {
  const Eigen::Vector3d w = LogSO3(m.linear());
  Screw s;
  s.angle = w.norm();
  if (s.angle >= min_rad && s.angle <= max_rad) {
    s.pitch = m.translation().dot(w / s.angle);
    s.pitch_ok = true;
  }
  return s;
}

double Median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

// The rotation part of a reading: everything but the translation unit and the direction.
PoseReading RotationPart(PoseReading r) {
  r.translation_scale_to_m = 1.0;
  r.inverted = false;
  return r;
}

// An Euler reading whose angle permutation is the reversal is the reversed sequence with the
// other axes convention (euler.h): written that way so that equal readings compare equal.
PoseReading Canonical(PoseReading r) {
  if (r.format == RotationFormat::kEuler && r.euler_value[0] == 2 && r.euler_value[1] == 1 && r.euler_value[2] == 0) {
    EulerSequence s;
    s.axes[0] = r.euler.axes[2];
    s.axes[1] = r.euler.axes[1];
    s.axes[2] = r.euler.axes[0];
    s.intrinsic = !r.euler.intrinsic;
    r.euler = s;
    for (int p = 0; p < 3; ++p) r.euler_value[p] = p;
  }
  return r;
}

// Pairs (i, j), i < j, of the positions in `usable`, in lexicographic order: all of them up to
// `max_pairs`, else the even subsample pair[floor(k * total / max_pairs)], k < max_pairs. Made
// without listing every pair, so the cost is O(max_pairs + usable) at any number of samples.
std::vector<std::pair<std::size_t, std::size_t>> PairsOf(const std::vector<std::size_t>& usable, int max_pairs) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::size_t m = usable.size();
  if (m < 2 || max_pairs <= 0) return out;
  const std::size_t total = m * (m - 1) / 2;
  const bool every = total <= static_cast<std::size_t>(max_pairs);
  const std::size_t count = every ? total : static_cast<std::size_t>(max_pairs);
  const double step = static_cast<double>(total) / max_pairs;
  out.reserve(count);
  std::size_t a = 0, row_start = 0;  // row_start: the linear index of the pair (a, a + 1)
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t idx = every ? k : static_cast<std::size_t>(static_cast<double>(k) * step);
    while (idx >= row_start + (m - 1 - a)) {
      row_start += m - 1 - a;
      ++a;
    }
    out.emplace_back(usable[a], usable[a + 1 + (idx - row_start)]);
  }
  return out;
}

// At most `count` of `all`, evenly spread (all of them when there are no more).
std::vector<PoseSample> EvenSubsample(std::vector<PoseSample> all, int count) {
  if (count <= 0 || all.size() <= static_cast<std::size_t>(count)) return all;
  std::vector<PoseSample> some;
  const double step = static_cast<double>(all.size()) / count;
  for (int k = 0; k < count; ++k) some.push_back(std::move(all[static_cast<std::size_t>(k * step)]));
  return some;
}

// The pairs of one pairing shift (robot sample i with the target pose of sample i + shift), with
// the camera motion screw of each.
struct ShiftPairs {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::vector<Screw> cam;
};

ShiftPairs PairsOfShift(const std::vector<std::optional<Pose>>& cams, int shift, int max_pairs, double min_rad,
                        double max_rad) {
  const std::size_t n = cams.size();
  std::vector<std::size_t> usable;
  for (std::size_t p = 0; p < n; ++p) {
    const long q = static_cast<long>(p) + shift;
    if (q >= 0 && q < static_cast<long>(n) && cams[static_cast<std::size_t>(q)]) usable.push_back(p);
  }
  ShiftPairs sp;
  sp.pairs = PairsOf(usable, max_pairs);
  sp.cam.reserve(sp.pairs.size());
  for (const auto& [i, j] : sp.pairs) {
    const Pose& a = *cams[static_cast<std::size_t>(static_cast<long>(i) + shift)];
    const Pose& b = *cams[static_cast<std::size_t>(static_cast<long>(j) + shift)];
    sp.cam.push_back(ScrewOf(a * b.inverse(), min_rad, max_rad));
  }
  return sp;
}

// Stage 1 of one rotation reading, translation unit and shift.
struct Stage1 {
  int pairs = 0, pitch_pairs = 0;
  std::vector<double> angle_res, pitch_res;  // per pair (pitch: per pitch pair), radians / metres
  double angle_med = -1, pitch_med = -1;
};

struct RotationCandidate {
  PoseReading reading;        // rotation part only
  bool readable = true;
  std::string unreadable;
  std::vector<Pose> poses;    // per sample, translation in the file's unit, as the values say
};

std::string ShiftText(int shift) {
  if (shift == 0) return "";
  std::ostringstream os;
  os << ", pairs shifted by " << (shift > 0 ? "+" : "") << shift;
  return os.str();
}

}  // namespace

const char* ToString(CheckVerdict v) {
  switch (v) {
    case CheckVerdict::kConsistent: return "consistent";
    case CheckVerdict::kAmbiguous: return "ambiguous";
    case CheckVerdict::kDoubtful: return "doubtful";
    case CheckVerdict::kInconsistent: return "inconsistent";
    case CheckVerdict::kNotCheckable: return "not checkable";
  }
  return "unknown";
}

std::vector<PoseReading> CandidateReadings(const PoseReading& declared_in) {
  const PoseReading declared = Canonical(declared_in);
  std::vector<PoseReading> rotations;
  PoseReading base = declared;
  base.translation_scale_to_m = 1.0;
  base.inverted = false;
  switch (declared.format) {
    case RotationFormat::kMatrix:
      for (MatrixOrder o : {MatrixOrder::kRowMajor, MatrixOrder::kColumnMajor}) {
        PoseReading r = base;
        r.matrix_order = o;
        rotations.push_back(r);
      }
      break;
    case RotationFormat::kQuaternion:
      for (QuaternionOrder o : {QuaternionOrder::kXyzw, QuaternionOrder::kWxyz}) {
        PoseReading r = base;
        r.quaternion_order = o;
        rotations.push_back(r);
      }
      break;
    case RotationFormat::kRotationVector:
    case RotationFormat::kEuler:
      for (bool deg : {false, true}) {
        PoseReading r = base;
        r.format = RotationFormat::kRotationVector;
        r.angles_deg = deg;
        for (int p = 0; p < 3; ++p) r.euler_value[p] = p;
        rotations.push_back(r);
        for (const EulerSequence& s : AllEulerSequences()) {
          PoseReading e = r;
          e.format = RotationFormat::kEuler;
          e.euler = s;
          rotations.push_back(e);
        }
      }
      break;
  }
  const PoseReading declared_rotation = RotationPart(declared);
  if (std::find(rotations.begin(), rotations.end(), declared_rotation) == rotations.end()) rotations.push_back(declared_rotation);
  std::vector<PoseReading> out;
  for (const PoseReading& r : rotations)
    for (double scale : {1.0, 1e-3})
      for (bool inverted : {false, true}) {
        PoseReading c = r;
        c.translation_scale_to_m = scale;
        c.inverted = inverted;
        out.push_back(c);
      }
  if (std::find(out.begin(), out.end(), declared) == out.end()) {
    for (bool inverted : {false, true}) {
      PoseReading c = declared;
      c.inverted = inverted;
      out.push_back(c);
    }
  }
  return out;
}

Excitation MeasureExcitation(const std::vector<std::optional<Pose>>& cams, Setup setup, int max_pairs) {
  Excitation e;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  std::vector<double> angles;
  std::vector<std::size_t> with_pose;
  for (std::size_t i = 0; i < cams.size(); ++i)
    if (cams[i]) with_pose.push_back(i);
  for (const auto& [i, j] : PairsOf(with_pose, max_pairs)) {
    const Eigen::Vector3d w = LogSO3((*cams[i] * cams[j]->inverse()).linear());
    s += w * w.transpose();
    angles.push_back(w.norm() / kDeg);
  }
  e.pairs = static_cast<int>(angles.size());
  if (e.pairs == 0) {
    e.advice = "no two samples with a target pose: nothing to measure";
    return e;
  }
  s /= e.pairs;
  e.median_angle_deg = Median(angles);
  e.max_angle_deg = *std::max_element(angles.begin(), angles.end());
  for (int k = 0; k < 3; ++k) e.rms_about_axis_deg[k] = std::sqrt(std::max(0.0, s(k, k))) / kDeg;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s);
  for (int k = 0; k < 3; ++k) e.principal_rms_deg[k] = std::sqrt(std::max(0.0, eig.eigenvalues()[2 - k])) / kDeg;
  e.weakest_direction = eig.eigenvectors().col(0);
  // The weakest principal rotation must be a real rotation (5 deg RMS) and not tiny against the
  // strongest (15 %): below either, the hand-eye rotation about that direction rests on noise.
  e.every_axis = e.principal_rms_deg[2] >= std::max(5.0, 0.15 * e.principal_rms_deg[0]);
  const char* frame = "camera";
  const std::string mover = setup == Setup::kEyeInHand ? "poses that rotate the camera" : "poses that rotate the target";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  if (e.max_angle_deg < 10.0) {
    os << "the rotations are small (at most " << e.max_angle_deg << " deg between two samples): add " << mover
       << " by 20-40 deg about different axes";
  } else if (!e.every_axis) {
    const Eigen::Vector3d d = e.weakest_direction.cwiseAbs();
    int k = 0;
    d.maxCoeff(&k);
    os << "rotation about one direction is weak (principal RMS " << e.principal_rms_deg[0] << ", " << e.principal_rms_deg[1]
       << ", " << e.principal_rms_deg[2] << " deg): add " << mover;
    if (d[k] >= 0.8) {
      os << " about the " << frame << "'s " << static_cast<char>('x' + k) << " axis";
    } else {
      os.precision(2);
      os << " about the " << frame << " axis (" << e.weakest_direction.x() << ", " << e.weakest_direction.y() << ", "
         << e.weakest_direction.z() << ")";
    }
  } else {
    os << "rotation is excited about every axis (RMS about the camera's x, y, z: " << e.rms_about_axis_deg.x() << ", "
       << e.rms_about_axis_deg.y() << ", " << e.rms_about_axis_deg.z() << " deg)";
  }
  e.advice = os.str();
  return e;
}

ConventionCheckResult CheckConventions(const ConventionCheckInput& in, const ConventionCheckOptions& opt) {
  ConventionCheckResult result;
  result.options = opt;
  const std::size_t n = in.samples.size();
  std::vector<std::optional<Pose>> cams(n);
  for (std::size_t p = 0; p < n; ++p) cams[p] = in.samples[p].cam_from_target;
  for (const auto& c : cams) result.samples += c ? 1 : 0;
  result.excitation = MeasureExcitation(cams, in.setup, opt.max_pairs);
  if (result.samples < 3) {
    result.verdict = CheckVerdict::kNotCheckable;
    result.message = std::to_string(result.samples) + " samples with a target pose: the check needs at least 3";
    return result;
  }
  const double min_rad = opt.min_pitch_angle_deg * kDeg, max_rad = opt.max_pitch_angle_deg * kDeg;
  // The pairs of each pairing shift, with their camera motion screws.
  std::vector<ShiftPairs> shifts;
  for (int shift = -opt.max_shift; shift <= opt.max_shift; ++shift)
    shifts.push_back(PairsOfShift(cams, shift, opt.max_pairs, min_rad, max_rad));
  auto pairs_of = [&](int shift) -> const ShiftPairs& { return shifts[static_cast<std::size_t>(shift + opt.max_shift)]; };

  const std::vector<PoseReading> readings = CandidateReadings(in.declared);
  const PoseReading declared = Canonical(in.declared);
  // The rotation readings (each once), with the robot poses they give.
  std::vector<RotationCandidate> rotations;
  for (const PoseReading& r : readings) {
    const PoseReading rot = RotationPart(r);
    if (std::any_of(rotations.begin(), rotations.end(), [&](const RotationCandidate& c) { return c.reading == rot; })) continue;
    RotationCandidate c;
    c.reading = rot;
    for (const CheckSample& s : in.samples) {
      Pose pose;
      PoseValueError err;
      if (!PoseFromValues(rot, s.robot_values, &pose, &err)) {
        c.readable = false;
        c.unreadable = "sample " + s.id + ": " + err.reason;
        break;
      }
      c.poses.push_back(pose);
    }
    rotations.push_back(std::move(c));
  }

  struct Entry {
    CandidateScore score;
    std::size_t rotation = 0;
    double a_ratio = 0, p_ratio = 0;
    bool pitch_counts = false;
  };
  std::vector<Entry> entries;
  for (std::size_t ri = 0; ri < rotations.size(); ++ri) {
    const RotationCandidate& rc = rotations[ri];
    for (int shift = -opt.max_shift; shift <= opt.max_shift; ++shift) {
      const ShiftPairs& sp = pairs_of(shift);
      // Robot motion screws in the file's translation unit (the pitch scales with it; the angle
      // and the direction do not change either invariant).
      std::vector<Screw> robot;
      if (rc.readable)
        for (const auto& [i, j] : sp.pairs) robot.push_back(ScrewOf(rc.poses[i].inverse() * rc.poses[j], min_rad, max_rad));
      for (double scale : {1.0, 1e-3}) {
        Stage1 s1;
        if (rc.readable) {
          for (std::size_t k = 0; k < sp.pairs.size(); ++k) {
            const Screw& a = robot[k];
            const Screw& b = sp.cam[k];
            s1.angle_res.push_back(std::abs(a.angle - b.angle));
            if (a.pitch_ok && b.pitch_ok) s1.pitch_res.push_back(std::abs(scale * a.pitch - b.pitch));
          }
          s1.pairs = static_cast<int>(s1.angle_res.size());
          s1.pitch_pairs = static_cast<int>(s1.pitch_res.size());
        }
        for (bool inverted : {false, true}) {
          PoseReading reading = rc.reading;
          reading.translation_scale_to_m = scale;
          reading.inverted = inverted;
          const bool listed = std::find(readings.begin(), readings.end(), reading) != readings.end();
          if (!listed) continue;
          Entry e;
          e.rotation = ri;
          CandidateScore& c = e.score;
          c.robot = reading;
          c.shift = shift;
          c.declared = shift == 0 && reading == declared;
          c.label = reading.Describe() + ShiftText(shift);
          c.readable = rc.readable;
          c.unreadable = rc.unreadable;
          c.pairs = s1.pairs;
          c.pitch_pairs = s1.pitch_pairs;
          if (s1.pairs > 0) c.angle_residual_deg = Median(s1.angle_res) / kDeg;
          if (s1.pitch_pairs > 0) c.pitch_residual_m = Median(s1.pitch_res);
          entries.push_back(std::move(e));
        }
      }
    }
  }

  // The measured noise: the smallest residuals, the pitch over candidates with enough pitch pairs.
  int max_pitch_pairs = 0;
  for (const Entry& e : entries) max_pitch_pairs = std::max(max_pitch_pairs, e.score.readable ? e.score.pitch_pairs : 0);
  const int pitch_needed = std::max(3, max_pitch_pairs / 2);
  double a0 = std::numeric_limits<double>::infinity(), p0 = a0;
  for (Entry& e : entries) {
    if (!e.score.readable || e.score.pairs == 0) continue;
    a0 = std::min(a0, e.score.angle_residual_deg);
    e.pitch_counts = e.score.pitch_pairs >= pitch_needed;
    if (e.pitch_counts) p0 = std::min(p0, e.score.pitch_residual_m);
  }
  result.angle_noise_deg = std::isfinite(a0) ? a0 : 0.0;
  result.pitch_noise_m = std::isfinite(p0) ? p0 : 0.0;
  const double a_floor = std::max(result.angle_noise_deg, opt.min_angle_noise_deg);
  const double p_floor = std::max(result.pitch_noise_m, opt.min_pitch_noise_m);
  for (Entry& e : entries) {
    CandidateScore& c = e.score;
    if (!c.readable || c.pairs == 0) {
      c.score = std::numeric_limits<double>::infinity();
      continue;
    }
    e.a_ratio = c.angle_residual_deg / a_floor;
    e.p_ratio = e.pitch_counts ? c.pitch_residual_m / p_floor : 0.0;
    c.score = std::max(e.a_ratio, e.p_ratio);
  }

  // Stage 2: fit X for every candidate the invariants do not reject outright.
  double ft0 = std::numeric_limits<double>::infinity(), fr0 = ft0;
  for (Entry& e : entries) {
    CandidateScore& c = e.score;
    if (!(c.score <= opt.inconsistent_ratio)) {
      c.fit_message = "not fitted: the pair invariants reject it";
      continue;
    }
    const RotationCandidate& rc = rotations[e.rotation];
    std::vector<PoseSample> samples;
    for (std::size_t p = 0; p < n; ++p) {
      const long q = static_cast<long>(p) + c.shift;
      if (q < 0 || q >= static_cast<long>(n) || !cams[static_cast<std::size_t>(q)]) continue;
      Pose t = rc.poses[p];
      t.translation() *= c.robot.translation_scale_to_m;
      if (c.robot.inverted) t = t.inverse();
      samples.push_back({in.samples[p].id, t, *cams[static_cast<std::size_t>(q)]});
    }
    samples = EvenSubsample(std::move(samples), opt.max_fit_samples);
    SolverOptions so;
    so.setup = in.setup;
    so.motion_pairs->pairs = MotionPairs::kAll;
    const HandEyeResult fit = SolvePark(samples, so);
    if (!fit.usable() || fit.residuals.empty()) {
      c.fit_message = "no fit: " + fit.message;
      continue;
    }
    std::vector<double> rt, rr;
    for (const SampleResidual& r : fit.residuals) {
      rt.push_back(r.translation_m);
      rr.push_back(r.rotation_deg);
    }
    c.fitted = true;
    c.fit_translation_m = Median(rt);
    c.fit_rotation_deg = Median(rr);
    ft0 = std::min(ft0, c.fit_translation_m);
    fr0 = std::min(fr0, c.fit_rotation_deg);
  }
  result.fit_translation_noise_m = std::isfinite(ft0) ? ft0 : 0.0;
  result.fit_rotation_noise_deg = std::isfinite(fr0) ? fr0 : 0.0;
  const double ft_floor = std::max(result.fit_translation_noise_m, opt.min_fit_translation_m);
  const double fr_floor = std::max(result.fit_rotation_noise_deg, opt.min_fit_rotation_deg);
  for (Entry& e : entries) {
    CandidateScore& c = e.score;
    if (c.fitted) c.score = std::max({c.score, c.fit_translation_m / ft_floor, c.fit_rotation_deg / fr_floor});
  }

  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    if (a.score.score != b.score.score) return a.score.score < b.score.score;
    return a.score.declared && !b.score.declared;
  });
  for (Entry& e : entries) result.ranked.push_back(std::move(e.score));
  for (std::size_t k = 0; k < result.ranked.size(); ++k)
    if (result.ranked[k].declared) result.declared_index = static_cast<int>(k);

  // Consistent pairs, against the noise of the best reading.
  const double a_sigma = 1.4826 * a_floor * kDeg, p_sigma = 1.4826 * p_floor;
  for (CandidateScore& c : result.ranked) {
    if (!c.readable) continue;
    const RotationCandidate* rc = nullptr;
    for (const RotationCandidate& r : rotations)
      if (r.reading == RotationPart(c.robot)) rc = &r;
    int good = 0;
    const ShiftPairs& sp = pairs_of(c.shift);
    for (std::size_t k = 0; k < sp.pairs.size(); ++k) {
      const auto& [i, j] = sp.pairs[k];
      const Screw a = ScrewOf(rc->poses[i].inverse() * rc->poses[j], min_rad, max_rad);
      const Screw& b = sp.cam[k];
      bool ok = std::abs(a.angle - b.angle) <= opt.pair_sigma * a_sigma;
      if (a.pitch_ok && b.pitch_ok) ok = ok && std::abs(c.robot.translation_scale_to_m * a.pitch - b.pitch) <= opt.pair_sigma * p_sigma;
      good += ok;
    }
    c.consistent_pairs = good;
  }

  const CandidateScore& best = result.ranked.front();
  result.margin = result.ranked.size() > 1 && best.score > 0 ? result.ranked[1].score / best.score : 0.0;
  int consistent = 0;
  for (const CandidateScore& c : result.ranked) consistent += result.Consistent(c);
  const CandidateScore* d = result.declared();
  std::ostringstream msg;
  msg.setf(std::ios::fixed);
  if (!d) {
    result.verdict = CheckVerdict::kNotCheckable;
    msg << "the declared reading (" << in.declared.Describe() << ") is not among the candidates";
  } else if (!d->readable) {
    result.verdict = consistent > 0 ? CheckVerdict::kInconsistent : CheckVerdict::kDoubtful;
    msg << "the declared reading cannot read the values (" << d->unreadable << ")";
  } else if (result.Consistent(*d) && consistent == 1) {
    result.verdict = CheckVerdict::kConsistent;
    msg.precision(1);
    msg << "the declared reading is consistent and the only consistent one (margin " << result.margin
        << "x to the runner-up, " << result.ranked[1].label << ")";
  } else if (result.Consistent(*d)) {
    result.verdict = CheckVerdict::kAmbiguous;
    msg << "the declared reading is consistent, and so are " << consistent - 1
        << " other readings: these data cannot tell them apart";
  } else if (d->score > opt.inconsistent_ratio && consistent > 0) {
    result.verdict = CheckVerdict::kInconsistent;
    msg.precision(1);
    msg << "the declared reading is inconsistent with the target poses (score " << d->score << ", consistent is <= "
        << opt.consistent_ratio << "); the data fit " << best.label << (consistent > 1 ? " (and other readings)" : "");
  } else {
    result.verdict = CheckVerdict::kDoubtful;
    msg.precision(1);
    msg << "the declared reading scores " << d->score << ": neither clearly consistent (<= " << opt.consistent_ratio
        << ") nor clearly inconsistent (> " << opt.inconsistent_ratio << ")";
  }
  result.message = msg.str();

  if (!best.fitted)
    result.cannot_tell.push_back("no fit of X (" + best.fit_message +
                                 "): whether the robot or target poses are inverted cannot be checked");
  if (best.pitch_pairs < 3) {
    std::ostringstream os;
    os << "fewer than 3 pairs rotate by " << opt.min_pitch_angle_deg << "-" << opt.max_pitch_angle_deg
       << " deg: the pitch test cannot run, so the translation unit and some Euler orders rest on the fit alone";
    result.cannot_tell.push_back(os.str());
  }
  const bool direction_question = best.robot.inverted != declared.inverted || (d && result.Consistent(*d) && consistent > 1);
  if (direction_question || (d && best.robot.inverted != d->robot.inverted)) {
    result.cannot_tell.push_back(
        in.target_direction_known
            ? "the target poses come from " + in.target_source + ", so their direction is known: an inversion is the robot's "
              "(or the setup is the other one: inverted robot poses are the other setup's data)"
            : "robot poses inverted and target poses inverted fit alike (the data tell whether one of the two is inverted, "
              "not which), and inverted robot poses are the other setup's data");
  }
  if (!result.excitation.every_axis)
    result.cannot_tell.push_back("readings that differ only about the weakly excited rotation cannot be told apart: " +
                                 result.excitation.advice);
  return result;
}

}  // namespace handeye::evaluation
