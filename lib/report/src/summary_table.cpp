#include "handeye/report/summary_table.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "handeye/evaluation/metrics.h"
#include "handeye/solvers/fixed_point_options.h"

namespace handeye::report {
namespace {

std::string Format(const char* fmt, double a, double b, double c) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c);
  return buf;
}

std::string Pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

// What each screening removed: samples, and single observations of the samples kept
// (closed-loop's point test), the first 24 with their statistic; the reasons are in each
// result.json.
std::string RemovalLines(const std::vector<HandEyeResult>& results) {
  constexpr std::size_t kListed = 24;
  std::ostringstream os;
  for (const HandEyeResult& r : results) {
    if (!r.rejected.empty()) {
      os << "removed by " << r.method << ": sample" << (r.rejected.size() == 1 ? "" : "s");
      for (std::size_t i = 0; i < r.rejected.size(); ++i) os << (i ? ", " : " ") << r.rejected[i].id;
      os << "\n";
    }
    if (r.rejected_points.empty()) continue;
    os << "observations removed by " << r.method << " (sample/point: deletion chi2 > threshold):";
    for (std::size_t i = 0; i < r.rejected_points.size() && i < kListed; ++i) {
      const ScreenedPoint& p = r.rejected_points[i];
      char buf[160];
      std::snprintf(buf, sizeof(buf), " %s/%d: %.1f > %.1f", p.sample_id.c_str(), p.point_id,
                    p.statistic, p.threshold);
      os << (i ? "," : "") << buf;
    }
    if (r.rejected_points.size() > kListed) os << " ... (" << r.rejected_points.size() << " in all)";
    os << "\n";
  }
  return os.str();
}

}  // namespace

std::string FormatSummaryTable(const std::vector<HandEyeResult>& results,
                               const std::optional<io::Truth>& truth) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  std::ostringstream os;
  const char* mount = results.empty() || results[0].setup == Setup::kEyeInHand
                          ? "flange_from_cam"
                          : "base_from_cam";
  os << Pad("method", 19) << Pad("status", 18) << Pad(std::string(mount) + " t [mm]", 27)
     << Pad("rotation vector [deg]", 27) << Pad("spread mean/max [mm]", 22);
  if (truth) os << Pad("error [deg, mm]", 20);
  os << "time [ms]\n";
  for (const HandEyeResult& r : results) {
    os << Pad(r.method, 19) << Pad(ToString(r.status), 18);
    if (!r.usable()) {
      os << r.message << "\n";
      continue;
    }
    const Pose& x = r.camera_mount();
    const Eigen::Vector3d t = x.translation() * 1000.0;
    const Eigen::Vector3d w = LogSO3(x.linear()) * kDegPerRad;
    const evaluation::TargetSpread s = evaluation::SpreadOf(r);
    os << Pad(Format("%8.3f %8.3f %8.3f", t.x(), t.y(), t.z()), 27)
       << Pad(Format("%8.4f %8.4f %8.4f", w.x(), w.y(), w.z()), 27);
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%7.3f / %7.3f", s.mean_translation_m * 1000.0,
                  s.max_translation_m * 1000.0);
    os << Pad(buf, 22);
    if (truth) {
      const evaluation::TruthError e = evaluation::CompareToTruth(r, *truth);
      std::snprintf(buf, sizeof(buf), "%.2e, %.2e", e.rotation_deg, e.translation_m * 1000.0);
      os << Pad(buf, 20);
    }
    std::snprintf(buf, sizeof(buf), "%.2f", r.elapsed_s * 1000.0);
    os << buf << "\n";
  }
  for (const HandEyeResult& r : results) {
    if (!r.usable() || !r.uncertainty.available) continue;
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "1-sigma (%s): rotation %.4f deg, translation %.3f mm (noise %.3f %s from the "
                  "residuals, %d dof)\n",
                  r.method.c_str(), r.uncertainty.rotation_sigma_deg,
                  r.uncertainty.translation_sigma_m * 1000.0, r.uncertainty.noise_sigma,
                  r.uncertainty.noise_unit.c_str(), r.uncertainty.dof);
    os << buf;
    if (r.fixed_point->point_uncertainty.empty()) continue;
    // P_B per point id (fixed-point methods); a board of hundreds of corners lists the first 24.
    constexpr std::size_t kListed = 24;
    os << "1-sigma of P_B (" << r.method << ") [mm]:";
    double largest = 0.0;
    for (std::size_t k = 0; k < r.fixed_point->point_uncertainty.size(); ++k) {
      const PointUncertainty& p = r.fixed_point->point_uncertainty[k];
      largest = std::max(largest, p.sigma_m);
      if (k >= kListed) continue;
      std::snprintf(buf, sizeof(buf), " %d: %.3f", p.point_id, p.sigma_m * 1000.0);
      os << buf;
    }
    if (r.fixed_point->point_uncertainty.size() > kListed) {
      std::snprintf(buf, sizeof(buf), " ... (%zu ids, largest %.3f)", r.fixed_point->point_uncertainty.size(),
                    largest * 1000.0);
      os << buf;
    }
    os << "\n";
  }
  for (const HandEyeResult& r : results)
    for (const std::string& w : r.warnings) os << "warning (" << r.method << "): " << w << "\n";
  os << RemovalLines(results);
  return os.str();
}

}  // namespace handeye::report
