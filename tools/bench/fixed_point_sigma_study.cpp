// The study behind docs/METHOD_YANG2025.md section 9: on the real recordings, each fixed-point
// method's reported 1-sigma of X (rotation degrees, translation mm: sqrt of the trace of the
// covariance blocks) against the delete-one-sample jackknife spread of X, i.e. refits of the whole
// method (screening included) with one sample (frame) left out at a time, so that errors shared
// by the points of a sample stay together. yang2025 and method-b are shown with the shared-error
// covariance (the default) and with the iid formula (FixedPointOptions::shared_sample_error =
// false). Not a test: it prints.
//   build/tools/bench/handeye_fixed_point_sigma_study [DATASETS_DIR [NAME]]
// DATASETS_DIR defaults to ../shared/datasets; NAME one of rwhe-kuka1, visp-panda-d435-2022,
// visp-franka-d435-2025, jin3d-eyeinhand-d415 (default: all four). The jackknife standard error
// sqrt((G-1)/G sum_i |x_(i) - mean|^2) estimates the same sqrt(trace) as the reported sigma; with
// G = 20-30 samples it is itself uncertain by roughly 1 / sqrt(2 G) = 13-16 % (more when a few
// samples dominate).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "handeye/evaluation/compare.h"
#include "handeye/io/dataset.h"
#include "handeye/solvers/registry.h"
#include "recordings.h"

namespace handeye {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

using bench::Recording;

// Jackknife standard errors (rotation deg, translation m) of X over leave-one-sample-out refits.
bool Jackknife(const MethodInfo& m, const std::vector<FixedPointSample>& samples,
               const SolverOptions& options, const Pose& full, double* rot_deg, double* trans_m,
               int* refits) {
  std::vector<Eigen::Vector3d> w, t;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::vector<FixedPointSample> rest;
    for (std::size_t j = 0; j < samples.size(); ++j)
      if (j != i) rest.push_back(samples[j]);
    const HandEyeResult r = m.solve_points(rest, options);
    if (!r.usable()) continue;
    // The same parametrisation as the covariance: R = R_full Exp(w), t = t_full + dt.
    w.push_back(LogSO3(full.linear().transpose() * r.flange_from_cam.linear()));
    t.push_back(r.flange_from_cam.translation() - full.translation());
  }
  const double g = static_cast<double>(w.size());
  *refits = static_cast<int>(w.size());
  if (w.size() < 3) return false;
  Eigen::Vector3d wm = Eigen::Vector3d::Zero(), tm = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < w.size(); ++i) wm += w[i] / g, tm += t[i] / g;
  double sw = 0.0, st = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i)
    sw += (w[i] - wm).squaredNorm(), st += (t[i] - tm).squaredNorm();
  *rot_deg = std::sqrt((g - 1.0) / g * sw) * kDeg;
  *trans_m = std::sqrt((g - 1.0) / g * st);
  return true;
}

void Study(const std::string& dir, const Recording& rec) {
  const io::Dataset dataset = io::LoadDataset(dir + "/" + rec.name, rec.load);
  evaluation::ObservationOptions obs;
  obs.calibrate_intrinsics = rec.calibrate_intrinsics;
  const evaluation::DatasetInputs in = evaluation::PrepareInputs(dataset, obs, false, true);
  if (!in.points) {
    std::printf("%s: no fixed points: %s\n", rec.name.c_str(), in.no_points.c_str());
    return;
  }
  const std::vector<FixedPointSample>& samples = in.points->samples;
  std::size_t n_points = 0;
  for (const FixedPointSample& s : samples) n_points += s.points.size();
  std::printf("%s: %zu samples, %.1f points per sample (%s)\n", rec.name.c_str(), samples.size(),
              static_cast<double>(n_points) / samples.size(), in.points->point_source.c_str());
  std::printf("  %-12s %-7s %12s %12s %12s %12s  %s\n", "method", "model", "rot sigma", "rot jack",
              "trans sigma", "trans jack", "uncertainty message");
  for (const char* name : {"yang2025", "method-b", "closed-loop"}) {
    const MethodInfo* m = FindMethod(name);
    for (bool shared : {true, false}) {
      if (std::string(name) == "closed-loop" && !shared) continue;  // no such switch
      SolverOptions options;
      options.setup = dataset.setup;
      options.fixed_point->shared_sample_error = shared;
      const HandEyeResult r = m->solve_points(samples, options);
      if (!r.usable()) {
        std::printf("  %-12s not usable: %s\n", name, r.message.c_str());
        break;
      }
      double jr = 0.0, jt = 0.0;
      int refits = 0;
      const bool ok = Jackknife(*m, samples, options, r.flange_from_cam, &jr, &jt, &refits);
      const char* model = std::string(name) == "closed-loop" ? "own" : shared ? "shared" : "iid";
      std::printf("  %-12s %-7s %9.4f deg %9.4f deg %9.3f mm %9.3f mm  (%d refits) %s\n", name,
                  model, r.uncertainty.rotation_sigma_deg, ok ? jr : NAN,
                  1e3 * r.uncertainty.translation_sigma_m, ok ? 1e3 * jt : NAN, refits,
                  r.uncertainty.message.c_str());
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "../shared/datasets";
  const std::string only = argc > 2 ? argv[2] : "";
  try {
    for (const handeye::Recording& rec : handeye::bench::RealRecordings(true))
      if (only.empty() || only == rec.name) handeye::Study(dir, rec);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
