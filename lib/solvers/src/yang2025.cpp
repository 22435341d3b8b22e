// Seed 000 as printed (Yang et al. 2025): yang2025 and method-b, their linear initial value, the
// Z-score screening and the LM over (q, t) (eq. 9-25; docs/METHOD_YANG2025.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/validate.h"
#include "point_problem.h"
#include "point_uncertainty.h"

namespace handeye {
namespace {

using Clock = std::chrono::steady_clock;
using point_problem::FirstPointInWorld;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string FormatMm(double m) {
  std::ostringstream os;
  os.precision(3);
  os << m * 1e3 << " mm";
  return os.str();
}

// ---- The paper's LM (eq. 21-25) through Eigen's unsupported LevenbergMarquardt. ----

struct QuaternionFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  struct Term {
    int slot;
    Eigen::Matrix3d r_i;
    Eigen::Vector3d t_i;
    Eigen::Vector3d p_in_cam;
  };
  std::vector<Term> terms;
  int num_slots = 0;
  bool normalise = true;

  int inputs() const { return 7; }
  int values() const { return 3 * static_cast<int>(terms.size()); }

  Eigen::Matrix3d Model(const Eigen::VectorXd& h) const {
    Eigen::Vector4d q = h.head<4>();
    if (normalise) q /= q.norm();
    return RotationFromQuaternionHamilton(q);
  }

  int operator()(const Eigen::VectorXd& h, Eigen::VectorXd& f) const {
    const Eigen::Matrix3d r = Model(h);
    const Eigen::Vector3d t = h.tail<3>();
    std::vector<Eigen::Vector3d> mean(num_slots, Eigen::Vector3d::Zero());
    std::vector<int> count(num_slots, 0);
    std::vector<Eigen::Vector3d> in_base(terms.size());
    for (std::size_t k = 0; k < terms.size(); ++k) {
      in_base[k] = terms[k].r_i * (r * terms[k].p_in_cam + t) + terms[k].t_i;
      mean[terms[k].slot] += in_base[k];
      ++count[terms[k].slot];
    }
    for (int s = 0; s < num_slots; ++s) mean[s] /= std::max(1, count[s]);  // eq. (23)
    for (std::size_t k = 0; k < terms.size(); ++k)
      f.segment<3>(3 * k) = in_base[k] - mean[terms[k].slot];  // eq. (24)
    return 0;
  }
};

}  // namespace

std::vector<Eigen::Vector3d> PopulationZScores(const std::vector<Eigen::Vector3d>& values) {
  const double n = static_cast<double>(values.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : values) mean += v;
  mean /= n;  // eq. (18)
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : values) var += (v - mean).cwiseAbs2();
  const Eigen::Vector3d sigma = (var / n).cwiseSqrt();  // eq. (19): 1/n, the population sigma
  std::vector<Eigen::Vector3d> z;
  for (const Eigen::Vector3d& v : values) {
    Eigen::Vector3d zi;
    for (int a = 0; a < 3; ++a)
      zi(a) = sigma(a) > 0.0 ? (v(a) - mean(a)) / sigma(a) : 0.0;  // eq. (20)
    z.push_back(zi);
  }
  return z;
}

Eigen::Matrix3d GramSchmidt(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d q;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d v = m.col(c);
    for (int k = 0; k < c; ++k) v -= q.col(k).dot(m.col(c)) * q.col(k);
    q.col(c) = v.normalized();
  }
  return q;
}

Eigen::Matrix3d RotationFromQuaternionHamilton(const Eigen::Vector4d& q) {
  const double a = q(0), b = q(1), c = q(2), d = q(3);
  Eigen::Matrix3d r;
  r << a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c), 2 * (b * c + a * d),
      a * a - b * b + c * c - d * d, 2 * (c * d - a * b), 2 * (b * d - a * c), 2 * (c * d + a * b),
      a * a - b * b - c * c + d * d;
  return r;
}

Eigen::Matrix3d RotationFromQuaternionEq22(const Eigen::Vector4d& q) {
  const double a = q(0), b = q(1), c = q(2), d = q(3);
  Eigen::Matrix3d r;  // seed 000 eq. (22), row by row as printed
  r << a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c), 2 * (b * c - a * d),
      a * a - b * b + c * c - d * d, 2 * (c * d + a * b), 2 * (a * c + b * d), 2 * (c * d - a * b),
      a * a - b * b - c * c + d * d;
  return r;
}

QuaternionLmResult RefineQuaternionLm(const std::vector<FixedPointSample>& samples,
                                      const std::vector<std::size_t>& indices, const Pose& initial,
                                      bool normalise_in_model, const SolverOptions& options) {
  QuaternionFunctor f;
  f.normalise = normalise_in_model;
  const std::map<int, int> slots = point_problem::SharedPointSlots(samples, indices);
  f.num_slots = static_cast<int>(slots.size());
  for (std::size_t i : indices) {
    const Pose w = WorldFromHand(samples[i], options.setup);
    for (const PointObservation& p : samples[i].points) {
      const auto it = slots.find(p.point_id);
      if (it != slots.end())
        f.terms.push_back({it->second, w.linear(), w.translation(), p.p_in_cam});
    }
  }
  // The initial value in the convention of the model (Hamilton; Eigen's (w, x, y, z) = (a, b, c,
  // d)).
  const Eigen::Quaterniond q0(initial.linear());
  Eigen::VectorXd h(7);
  h << q0.w(), q0.x(), q0.y(), q0.z(), initial.translation();
  Eigen::NumericalDiff<QuaternionFunctor> numeric(f);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<QuaternionFunctor>> lm(numeric);
  lm.parameters.maxfev = 200 * options.fixed_point->max_lm_iterations;
  lm.parameters.xtol = options.fixed_point->lm_step_tolerance;
  lm.parameters.ftol = 1e-16;
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(h);
  QuaternionLmResult r;
  r.iterations = static_cast<int>(lm.iter);
  r.status = status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation
                 ? SolveStatus::kMaxIterations
                 : SolveStatus::kConverged;
  r.q_norm_before_reset = h.head<4>().norm();
  r.rotation_model = f.Model(h);
  Eigen::VectorXd fvec(f.values());
  f(h, fvec);
  r.cost = fvec.squaredNorm();
  Eigen::Vector4d q = h.head<4>();
  if (normalise_in_model) q /= q.norm();
  r.q_abcd = q;
  const Eigen::Vector4d unit = q / q.norm();
  r.hand_from_cam = MakePose(RotationFromQuaternionHamilton(unit), h.tail<3>());
  return r;
}

namespace {

// The printed initial value: eq. (10) in the given order, SVD, Gram-Schmidt, t0 as solved.
bool PaperInitial(const std::vector<FixedPointSample>& samples,
                  const std::vector<std::size_t>& indices, const SolverOptions& options,
                  Pose* hand_from_cam, HandEyeResult* result) {
  const LinearFixedPointEstimate lin = SolveConsecutiveLinear(samples, indices, options.setup);
  if (lin.status != SolveStatus::kConverged) {
    result->status = lin.status;
    result->message = lin.message;
    return false;
  }
  const Eigen::Matrix3d r = GramSchmidt(lin.rotation_raw);
  if (!(r.determinant() > 0.0)) {
    result->status = SolveStatus::kNumericalFailure;
    result->message =
        "Gram-Schmidt on the linear solution returned a left-handed frame (det = -1); "
        "the printed method cannot continue (closed-loop projects to SO(3) instead)";
    return false;
  }
  *hand_from_cam = MakePose(r, lin.translation_m);
  return true;
}

constexpr const char* kAxisName[3] = {"x", "y", "z"};

// The linear system of eq. (10) needs 5 samples: the screening never leaves fewer.
constexpr std::size_t kMinPaperSamples = 5;

// Per-axis Z-scores of P_B (eq. 16-20) at x0 over the samples `accepted`, for every point id: the
// largest |Z| of each sample and its axis, the Z-score of each sample's first point, and the
// largest z range of P_B over point ids (the paper's 2 mm criterion).
struct ZScores {
  std::vector<double> max_abs_z;
  std::vector<int> worst_axis;
  std::vector<Eigen::Vector3d> z_first;
  double z_range = 0.0;
};

ZScores MeasureZScores(const std::vector<FixedPointSample>& samples,
                       const std::vector<std::size_t>& accepted, const Pose& x0, Setup setup) {
  std::map<int, std::vector<Eigen::Vector3d>> per_id;
  std::map<int, std::vector<std::size_t>> owner;  // position in `accepted`
  for (std::size_t a = 0; a < accepted.size(); ++a) {
    const FixedPointSample& s = samples[accepted[a]];
    const Pose world_from_cam = WorldFromHand(s, setup) * x0;
    for (const PointObservation& p : s.points) {
      per_id[p.point_id].push_back(world_from_cam * p.p_in_cam);
      owner[p.point_id].push_back(a);
    }
  }
  ZScores zs;
  zs.max_abs_z.assign(accepted.size(), 0.0);
  zs.z_first.assign(accepted.size(), Eigen::Vector3d::Zero());
  zs.worst_axis.assign(accepted.size(), 0);
  std::vector<bool> have_first(accepted.size(), false);
  for (const auto& [id, values] : per_id) {
    const std::vector<Eigen::Vector3d> z = PopulationZScores(values);
    double lo = values.front().z(), hi = lo;
    for (std::size_t v = 0; v < values.size(); ++v) {
      const std::size_t a = owner[id][v];
      lo = std::min(lo, values[v].z());
      hi = std::max(hi, values[v].z());
      Eigen::Index axis = 0;
      const double m = z[v].cwiseAbs().maxCoeff(&axis);
      if (m > zs.max_abs_z[a]) {
        zs.max_abs_z[a] = m;
        zs.worst_axis[a] = static_cast<int>(axis);
      }
      if (!have_first[a] && samples[accepted[a]].points.front().point_id == id) {
        zs.z_first[a] = z[v];
        have_first[a] = true;
      }
    }
    zs.z_range = std::max(zs.z_range, hi - lo);
  }
  return zs;
}

// Seed 000 section 3, steps 1-4. Reading of step 4 (docs/METHOD_YANG2025.md): after each removal
// and re-solve, stop when the z range of P_B is at most z_range_m; otherwise screen again with the
// same |Z| > 3 rule; stop when that rule removes nothing (the criterion is then reported unmet).
// Updates `accepted` and `x0`; false when a re-solve fails (result says why).
bool ZScoreScreening(const std::vector<FixedPointSample>& samples, const SolverOptions& options,
                     std::vector<std::size_t>* accepted, Pose* x0, HandEyeResult* result) {
  const FixedPointOptions& fp = *options.fixed_point;
  for (int it = 0; it <= fp.max_screening_iterations; ++it) {
    const ZScores zs = MeasureZScores(samples, *accepted, *x0, options.setup);
    ScreeningIteration record;
    record.rule = ScreeningRule::kZScore;
    record.z_range_m = zs.z_range;
    for (std::size_t a = 0; a < accepted->size(); ++a) {
      ScreeningSample ss;
      ss.id = samples[(*accepted)[a]].id;
      ss.p_in_base = FirstPointInWorld(samples[(*accepted)[a]], *x0, options.setup);
      ss.z_score = zs.z_first[a];
      ss.statistic = zs.max_abs_z[a];
      ss.threshold = fp.zscore_threshold;
      record.samples.push_back(ss);
    }
    const bool criterion_met = it > 0 && zs.z_range <= fp.z_range_m;
    std::vector<std::size_t> keep;
    if (!criterion_met && it < fp.max_screening_iterations) {
      for (std::size_t a = 0; a < accepted->size(); ++a) {
        if (zs.max_abs_z[a] > fp.zscore_threshold) {
          std::ostringstream why;
          why << "z-score screening iteration " << it + 1 << ": |Z| = " << zs.max_abs_z[a] << " > "
              << fp.zscore_threshold << " on " << kAxisName[zs.worst_axis[a]];
          record.removed.push_back({samples[(*accepted)[a]].id, why.str()});
        } else {
          keep.push_back((*accepted)[a]);
        }
      }
      if (!record.removed.empty() && keep.size() < kMinPaperSamples) {
        result->warnings.push_back("z-score screening stopped: removing " +
                                   std::to_string(record.removed.size()) +
                                   " more samples would leave fewer than 5");
        record.removed.clear();
      }
    }
    result->fixed_point->screening.push_back(record);
    if (record.removed.empty()) {
      // The range is only tested after a re-solve (it > 0); at the first pass a set that is
      // already within range with no |Z| above 3 is not worth a warning.
      if (!criterion_met && zs.z_range > fp.z_range_m)
        result->warnings.push_back("z-score screening: the z range of P_B is " +
                                   FormatMm(zs.z_range) + " > " + FormatMm(fp.z_range_m) +
                                   (it == fp.max_screening_iterations
                                        ? " at max_screening_iterations"
                                        : " but no sample has |Z| above the threshold"));
      return true;
    }
    for (const RejectedSample& r : record.removed) result->rejected.push_back(r);
    *accepted = keep;
    if (!PaperInitial(samples, *accepted, options, x0, result)) return false;
  }
  return true;
}

// yang2025 (screen = true) and method-b (screen = false).
HandEyeResult SolvePaper(const std::vector<FixedPointSample>& samples, const SolverOptions& options,
                         bool screen, const char* name) {
  const auto start = Clock::now();
  HandEyeResult result;
  result.method = name;
  result.setup = options.setup;
  result.fixed_point.mutable_get();
  const InputCheck check = CheckPointSamples(samples, options);
  if (!check.ok()) {
    result.status = check.status;
    result.message = check.message;
    return result;
  }
  std::vector<std::size_t> accepted = point_problem::AllIndices(samples.size());
  Pose x0;
  if (!PaperInitial(samples, accepted, options, &x0, &result)) return result;
  if (screen && !ZScoreScreening(samples, options, &accepted, &x0, &result)) return result;
  const QuaternionLmResult lm = RefineQuaternionLm(samples, accepted, x0, true, options);
  result.iterations = lm.iterations;
  result.elapsed_s = SecondsSince(start);
  FinishFixedPointResult(samples, accepted, lm.hand_from_cam, lm.status,
                         std::string(name) + ": " + std::to_string(accepted.size()) + " of " +
                             std::to_string(samples.size()) + " samples, LM " +
                             (lm.status == SolveStatus::kConverged ? "converged" : "at its limit"),
                         options, &result);
  if (result.usable()) {
    // The unweighted eq. (25) problem at the answer, the points at their means (eq. 23).
    const point_problem::Problem problem = point_problem::BuildProblem(
        samples, accepted, options, point_problem::Weighting::kUnweighted);
    point_problem::FillUncertainty(problem, point_problem::AtEstimate(problem, lm.hand_from_cam),
                                   "mm", 1e3, &result, options.fixed_point->shared_sample_error);
  }
  return result;
}

}  // namespace

HandEyeResult SolveYang2025(const std::vector<FixedPointSample>& samples,
                            const SolverOptions& options) {
  return SolvePaper(samples, options, true, "yang2025");
}

HandEyeResult SolveMethodB(const std::vector<FixedPointSample>& samples,
                           const SolverOptions& options) {
  return SolvePaper(samples, options, false, "method-b");
}

}  // namespace handeye
