#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <sstream>

#include "handeye/solvers/linear.h"
#include "handeye/solvers/robot_world.h"
#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// One motion pair: the robot motion A and the camera motion B of A X = X B.
struct Motion {
  Pose a, b;
  double angle_rad = 0.0;  // rotation angle of A
};

enum class Kind { kTsai, kPark };

// Solves `kind` over the pairs; returns false with `why` when too few pairs survive the filters.
bool SolveMotions(const std::vector<PoseSample>& samples, Kind kind, const SolverOptions& options,
                  Pose* x, std::size_t* used_pairs, std::string* why) {
  const MotionPairOptions& mp = *options.motion_pairs;
  const double min_angle = mp.min_pair_rotation_deg * kRadPerDeg;
  const double max_angle = kPi - mp.max_pair_rotation_margin_deg * kRadPerDeg;
  std::vector<Pose> hand(samples.size()), cam_inv(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    hand[i] = WorldFromHand(samples[i], options.setup);
    cam_inv[i] = samples[i].cam_from_target.inverse();
  }
  const auto pairs = MotionPairIndices(samples.size(), mp);
  // Pass 1: rotation. Pass 2 needs R_X, so the surviving motions are recomputed, not stored, to
  // keep memory constant.
  auto motion = [&](std::size_t i, std::size_t j, Motion* m) {
    m->a = hand[j].inverse() * hand[i];
    m->b = samples[j].cam_from_target * cam_inv[i];
    m->angle_rad = LogSO3(m->a.linear()).norm();
    if (m->angle_rad < min_angle) return false;
    if (kind == Kind::kTsai && m->angle_rad > max_angle) return false;
    return true;
  };
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  std::size_t used = 0;
  Motion m;
  for (const auto& [i, j] : pairs) {
    if (!motion(i, j, &m)) continue;
    ++used;
    if (kind == Kind::kTsai) {
      // P = 2 sin(theta/2) axis = 2 * vector part of the unit quaternion (w >= 0).
      Eigen::Quaterniond qa(m.a.linear()), qb(m.b.linear());
      if (qa.w() < 0) qa.coeffs() *= -1.0;
      if (qb.w() < 0) qb.coeffs() *= -1.0;
      const Eigen::Vector3d pa = 2.0 * qa.vec(), pb = 2.0 * qb.vec();
      const Eigen::Matrix3d s = Skew(pa + pb);
      normal += s.transpose() * s;
      rhs += s.transpose() * (pb - pa);
    } else {
      normal += LogSO3(m.b.linear()) * LogSO3(m.a.linear()).transpose();  // M = sum beta alpha^T
    }
  }
  *used_pairs = used;
  if (used < 2) {
    std::ostringstream os;
    os << "only " << used << " of " << pairs.size() << " motion pairs ("
       << ToString(ResolveMotionPairs(samples.size(), mp))
       << ") rotate by at least " << mp.min_pair_rotation_deg
       << " deg: the hand-eye rotation is not observable from them (choose --pairs all or record "
          "larger rotations)";
    *why = os.str();
    return false;
  }
  Eigen::Matrix3d r_x;
  if (kind == Kind::kTsai) {
    const Eigen::Vector3d p_prime = normal.ldlt().solve(rhs);
    const Eigen::Vector3d p = 2.0 * p_prime / std::sqrt(1.0 + p_prime.squaredNorm());
    const double p2 = p.squaredNorm();
    r_x = (1.0 - p2 / 2.0) * Eigen::Matrix3d::Identity() +
          0.5 * (p * p.transpose() + std::sqrt(std::max(0.0, 4.0 - p2)) * Skew(p));
    r_x = ProjectToSO3(r_x);
  } else {
    // R = (M^T M)^(-1/2) M^T.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(normal.transpose() * normal);
    if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0)) {
      *why = "Park-Martin: M^T M is singular (motion rotation axes do not span 3D)";
      return false;
    }
    const Eigen::Matrix3d inv_sqrt = eig.eigenvectors() *
                                     eig.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
                                     eig.eigenvectors().transpose();
    r_x = ProjectToSO3(inv_sqrt * normal.transpose());
  }
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (const auto& [i, j] : pairs) {
    if (!motion(i, j, &m)) continue;
    const Eigen::Matrix3d lhs = m.a.linear() - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d r = r_x * m.b.translation() - m.a.translation();
    c += lhs.transpose() * lhs;
    d += lhs.transpose() * r;
  }
  *x = MakePose(r_x, c.ldlt().solve(d));
  return true;
}

// `--pairs auto` above auto_all_max_samples: the star + consecutive estimate `x` refined over the
// n absolute poses by the AX = ZB maximum likelihood (robot_world.h, default options), O(n) and
// as accurate as every pair (docs/benchmarks.md, "The default pair set"). False, with `x`
// untouched and the reason in `note`, when the fit fails.
bool RefineOverAbsolutePoses(const std::vector<PoseSample>& samples, const SolverOptions& options,
                             Pose* x, bool* converged, std::string* note) {
  std::vector<Pose> hands, cams, predicted;
  hands.reserve(samples.size());
  cams.reserve(samples.size());
  predicted.reserve(samples.size());
  for (const PoseSample& s : samples) {
    hands.push_back(WorldFromHand(s, options.setup));
    cams.push_back(s.cam_from_target);
    predicted.push_back(hands.back() * *x * s.cam_from_target);
  }
  const RobotWorldFit fit = FitRobotWorld(hands, cams, *x, MeanPose(predicted));
  *note = fit.message;
  if (!fit.ok) return false;
  *x = fit.hand_from_cam;
  *converged = fit.converged;
  return true;
}

HandEyeResult Solve(const std::vector<PoseSample>& samples, Kind kind, const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  HandEyeResult result;
  const char* name = kind == Kind::kTsai ? "tsai" : "park";
  InputCheck check = CheckSamples(samples, options);
  std::string why;
  if (check.ok() && !options.motion_pairs->IsValid(&why)) {
    check.status = SolveStatus::kInvalidInput;
    check.message = "invalid motion-pair options: " + why;
  }
  if (!BeginResult(name, check, options.setup, &result)) return result;
  Pose x;
  std::size_t used = 0;
  if (!SolveMotions(samples, kind, options, &x, &used, &why)) {
    result.status = SolveStatus::kDegenerate;
    result.message = why;
    return result;
  }
  std::ostringstream msg;
  msg << "closed-form solution over " << used << " motion pairs ("
      << ToString(ResolveMotionPairs(samples.size(), *options.motion_pairs)) << ")";
  SolveStatus status = SolveStatus::kConverged;
  const MotionPairOptions& mp = *options.motion_pairs;
  if (mp.pairs == MotionPairs::kAuto && samples.size() > static_cast<std::size_t>(mp.auto_all_max_samples)) {
    bool converged = false;
    std::string note;
    if (RefineOverAbsolutePoses(samples, options, &x, &converged, &note)) {
      msg << ", refined by the " << note;
      if (!converged) status = SolveStatus::kMaxIterations;
    } else {
      result.warnings.push_back("the refinement over the absolute poses failed (" + note +
                                "): the star + consecutive estimate is returned as it is");
    }
  }
  FinishResult(samples, x, status, msg.str(), options, &result);
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

const char* ToString(MotionPairs pairs) {
  switch (pairs) {
    case MotionPairs::kAuto: return "auto";
    case MotionPairs::kConsecutive: return "consecutive";
    case MotionPairs::kStar: return "star";
    case MotionPairs::kStarConsecutive: return "star+consecutive";
    case MotionPairs::kAll: return "all";
  }
  return "unknown";
}

bool ParseMotionPairs(const std::string& name, MotionPairs* pairs) {
  for (MotionPairs p : {MotionPairs::kAuto, MotionPairs::kConsecutive, MotionPairs::kStar,
                        MotionPairs::kStarConsecutive, MotionPairs::kAll}) {
    if (name == ToString(p)) {
      *pairs = p;
      return true;
    }
  }
  return false;
}

bool MotionPairOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (auto_all_max_samples < 2)
    os << "auto_all_max_samples must be at least 2, got " << auto_all_max_samples;
  else if (!(min_pair_rotation_deg >= 0.0 && min_pair_rotation_deg < 90.0))
    os << "min_pair_rotation_deg must be in [0, 90), got " << min_pair_rotation_deg;
  else if (!(max_pair_rotation_margin_deg >= 0.0 && max_pair_rotation_margin_deg < 90.0))
    os << "max_pair_rotation_margin_deg must be in [0, 90), got " << max_pair_rotation_margin_deg;
  else
    return true;
  if (why) *why = os.str();
  return false;
}

MotionPairs ResolveMotionPairs(std::size_t n, const MotionPairOptions& options) {
  if (options.pairs != MotionPairs::kAuto) return options.pairs;
  return n <= static_cast<std::size_t>(options.auto_all_max_samples) ? MotionPairs::kAll
                                                                     : MotionPairs::kStarConsecutive;
}

std::vector<std::pair<std::size_t, std::size_t>> MotionPairIndices(std::size_t n,
                                                                   const MotionPairOptions& options) {
  const MotionPairs kind = ResolveMotionPairs(n, options);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (n < 2) return pairs;
  if (kind == MotionPairs::kAll) {
    pairs.reserve(n * (n - 1) / 2);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
    return pairs;
  }
  const std::size_t ref = n / 2;
  if (kind == MotionPairs::kStar || kind == MotionPairs::kStarConsecutive)
    for (std::size_t i = 0; i < n; ++i)
      if (i != ref) pairs.emplace_back(std::min(i, ref), std::max(i, ref));
  if (kind == MotionPairs::kConsecutive || kind == MotionPairs::kStarConsecutive)
    for (std::size_t i = 0; i + 1 < n; ++i)
      if (kind == MotionPairs::kConsecutive || (i != ref && i + 1 != ref))
        pairs.emplace_back(i, i + 1);
  return pairs;
}

HandEyeResult SolveTsai(const std::vector<PoseSample>& samples, const SolverOptions& options) {
  return Solve(samples, Kind::kTsai, options);
}

HandEyeResult SolvePark(const std::vector<PoseSample>& samples, const SolverOptions& options) {
  return Solve(samples, Kind::kPark, options);
}

}  // namespace handeye
