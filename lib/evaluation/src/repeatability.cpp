#include "handeye/evaluation/repeatability.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "handeye/geometry/euler.h"
#include "handeye/solvers/registry.h"

namespace handeye::evaluation {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::vector<PoseSample> ToSamples(const std::vector<sim::Jia2024Sample>& in) {
  std::vector<PoseSample> out;
  out.reserve(in.size());
  for (const auto& s : in) out.push_back({s.id, s.base_from_flange, s.cam_from_target});
  return out;
}

void Fill(const sim::Jia2024Scene& scene, const Pose& x, RepeatabilityRow* row) {
  row->x_mm = x.translation().x() * 1e3;
  row->y_mm = x.translation().y() * 1e3;
  row->z_mm = x.translation().z() * 1e3;
  const Eigen::Vector3d e = RotationToEuler(EulerConvention{}, x.linear()) * kRadToDeg;
  row->rx_deg = e.x();
  row->ry_deg = e.y();
  row->rz_deg = e.z();
  row->rotation_error_deg = RotationDistanceRad(x, scene.flange_from_cam) * kRadToDeg;
  row->translation_error_mm = TranslationDistanceM(x, scene.flange_from_cam) * 1e3;
  // Touch: the robot is sent to the predicted point and arrives with its absolute error.
  double sum = 0, mx = 0, mn = 1e300;
  row->touch_errors_mm.clear();
  for (const sim::TouchPoint& t : scene.touch) {
    const Eigen::Vector3d predicted = scene.view_base_from_flange * x * t.p_in_cam;
    const double err = (predicted + scene.AbsoluteError(predicted) - t.p_in_base_true).norm() * 1e3;
    row->touch_errors_mm.push_back(err);
    sum += err;
    mx = std::max(mx, err);
    mn = std::min(mn, err);
  }
  row->touch_mean_mm = sum / static_cast<double>(scene.touch.size());
  row->touch_max_mm = mx;
  row->touch_min_mm = mn;
}

bool IsGrid(const std::string& name) { return name.rfind("grid", 0) == 0; }

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1);
  return v[k];
}

std::string F(double v, int precision = 4) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(precision);
  os << v;
  return os.str();
}

}  // namespace

bool RepeatabilityOptions::IsValid(std::string* why) const {
  std::string w;
  if (runs < 2) w = "runs must be at least 2 (a standard deviation needs two runs)";
  else if (methods.empty()) w = "no method given";
  else if (!scenario.IsValid(&w)) {
  } else {
    for (const std::string& m : methods)
      if (m != "truth" && FindMethod(m) == nullptr) {
        w = "unknown method '" + m + "' (handeye methods lists them)";
        break;
      } else if (m != "truth" && FindMethod(m)->input != MethodInput::kTargetPoses) {
        w = "method '" + m + "' needs fixed points; the jia2024 scenario has target poses";
        break;
      }
  }
  if (w.empty()) return true;
  if (why) *why = w;
  return false;
}

RepeatabilityResult RunRepeatability(const RepeatabilityOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::runtime_error("invalid RepeatabilityOptions: " + why);
  RepeatabilityResult result;
  result.options = options;
  std::vector<std::string> methods = {"truth"};
  for (const std::string& m : options.methods)
    if (m != "truth") methods.push_back(m);
  for (int run = 0; run < options.runs; ++run) {
    std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(run));
    const sim::Jia2024Scene scene = sim::SynthesizeJia2024(options.scenario, rng);
    const std::vector<PoseSample> plan = ToSamples(scene.grid);
    const std::vector<PoseSample> spread = ToSamples(scene.baseline);
    for (const std::string& name : methods) {
      std::vector<std::pair<std::string, const std::vector<PoseSample>*>> sets;
      if (name == "truth") sets = {{"-", nullptr}};
      else if (IsGrid(name)) sets = {{"plan", &plan}};
      else sets = {{"plan", &plan}, {"spread", &spread}};
      for (const auto& [motions, samples] : sets) {
        RepeatabilityRow row;
        row.run = run + 1;
        row.method = name;
        row.motions = motions;
        if (samples == nullptr) {
          row.ok = true;
          Fill(scene, scene.flange_from_cam, &row);
        } else {
          row.samples = static_cast<int>(samples->size());
          const HandEyeResult r = FindMethod(name)->solve(*samples, SolverOptions{});
          row.ok = r.usable();
          row.message = r.message;
          if (row.ok) Fill(scene, r.flange_from_cam, &row);
        }
        result.rows.push_back(row);
      }
    }
  }
  // Summaries, in first-appearance order.
  std::vector<std::pair<std::string, std::string>> keys;
  for (const auto& r : result.rows)
    if (std::find(keys.begin(), keys.end(), std::make_pair(r.method, r.motions)) == keys.end())
      keys.push_back({r.method, r.motions});
  std::map<int, double> grid_error;  // run -> translation error of "grid" on the plan
  for (const auto& r : result.rows)
    if (r.method == "grid" && r.ok) grid_error[r.run] = r.translation_error_mm;
  for (const auto& [method, motions] : keys) {
    RepeatabilitySummary s;
    s.method = method;
    s.motions = motions;
    std::vector<std::array<double, 6>> values;
    std::vector<double> rot, trans;
    double touch_sum = 0;
    s.touch_min_mm = 1e300;
    int improved = 0, compared = 0;
    const bool compensated = method.size() > 7 && (method.rfind("-sphere") == method.size() - 7 ||
                                                   method.rfind("-linear") == method.size() - 7);
    for (const auto& r : result.rows) {
      if (r.method != method || r.motions != motions) continue;
      if (!r.ok) {
        ++s.runs_failed;
        continue;
      }
      ++s.runs_ok;
      values.push_back({r.x_mm, r.y_mm, r.z_mm, r.rx_deg, r.ry_deg, r.rz_deg});
      rot.push_back(r.rotation_error_deg);
      trans.push_back(r.translation_error_mm);
      touch_sum += r.touch_mean_mm;
      s.touch_max_mm = std::max(s.touch_max_mm, r.touch_max_mm);
      s.touch_min_mm = std::min(s.touch_min_mm, r.touch_min_mm);
      if (compensated && grid_error.count(r.run)) {
        ++compared;
        improved += r.translation_error_mm < grid_error[r.run];
      }
    }
    if (s.runs_ok > 0) {
      const double n = s.runs_ok;
      for (int k = 0; k < 6; ++k) {
        double m = 0;
        for (const auto& v : values) m += v[k];
        m /= n;
        double ss = 0;
        for (const auto& v : values) ss += (v[k] - m) * (v[k] - m);
        s.mean[k] = m;
        s.std[k] = s.runs_ok > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
      }
      double rs = 0, ts = 0;
      for (double v : rot) rs += v;
      for (double v : trans) ts += v;
      s.rotation_error_mean_deg = rs / n;
      s.translation_error_mean_mm = ts / n;
      s.rotation_error_p95_deg = Percentile(rot, 0.95);
      s.translation_error_p95_mm = Percentile(trans, 0.95);
      s.touch_mean_mm = touch_sum / n;
    } else {
      s.touch_min_mm = 0;
    }
    if (compensated && compared > 0) s.compensation_improved_fraction = static_cast<double>(improved) / compared;
    result.summary.push_back(s);
  }
  return result;
}

std::string RepeatabilityRowsCsv(const RepeatabilityResult& result) {
  std::ostringstream os;
  os.precision(10);
  os << "run,method,motions,ok,samples,x_mm,y_mm,z_mm,rx_deg,ry_deg,rz_deg,rotation_error_deg,"
        "translation_error_mm,touch_mean_mm,touch_max_mm,touch_min_mm,message\n";
  for (const auto& r : result.rows) {
    std::string msg = r.ok ? "" : r.message;
    std::replace(msg.begin(), msg.end(), '"', '\'');
    os << r.run << "," << r.method << "," << r.motions << "," << (r.ok ? 1 : 0) << "," << r.samples
       << "," << r.x_mm << "," << r.y_mm << "," << r.z_mm << "," << r.rx_deg << "," << r.ry_deg << ","
       << r.rz_deg << "," << r.rotation_error_deg << "," << r.translation_error_mm << ","
       << r.touch_mean_mm << "," << r.touch_max_mm << "," << r.touch_min_mm << ",\"" << msg << "\"\n";
  }
  return os.str();
}

std::string RepeatabilityTouchCsv(const RepeatabilityResult& result) {
  std::ostringstream os;
  os.precision(10);
  os << "run,method,motions,point,error_mm\n";
  for (const auto& r : result.rows)
    for (std::size_t k = 0; k < r.touch_errors_mm.size(); ++k)
      os << r.run << "," << r.method << "," << r.motions << "," << k + 1 << "," << r.touch_errors_mm[k] << "\n";
  return os.str();
}

std::string RepeatabilitySummaryCsv(const RepeatabilityResult& result) {
  std::ostringstream os;
  os.precision(10);
  os << "method,motions,runs_ok,runs_failed,mean_x_mm,mean_y_mm,mean_z_mm,mean_rx_deg,mean_ry_deg,"
        "mean_rz_deg,std_x_mm,std_y_mm,std_z_mm,std_rx_deg,std_ry_deg,std_rz_deg,"
        "rotation_error_mean_deg,rotation_error_p95_deg,translation_error_mean_mm,"
        "translation_error_p95_mm,touch_mean_mm,touch_max_mm,touch_min_mm,"
        "compensation_improved_fraction\n";
  for (const auto& s : result.summary) {
    os << s.method << "," << s.motions << "," << s.runs_ok << "," << s.runs_failed;
    for (double v : s.mean) os << "," << v;
    for (double v : s.std) os << "," << v;
    os << "," << s.rotation_error_mean_deg << "," << s.rotation_error_p95_deg << ","
       << s.translation_error_mean_mm << "," << s.translation_error_p95_mm << "," << s.touch_mean_mm
       << "," << s.touch_max_mm << "," << s.touch_min_mm << "," << s.compensation_improved_fraction
       << "\n";
  }
  return os.str();
}

std::string RepeatabilityMarkdown(const RepeatabilityResult& result, int first_runs) {
  std::ostringstream os;
  for (const auto& s : result.summary) {
    if (s.method == "truth") continue;
    os << "### " << s.method << " (" << s.motions << " motions)\n\n"
       << "| run | x/mm | y/mm | z/mm | Rx/deg | Ry/deg | Rz/deg |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    int shown = 0;
    for (const auto& r : result.rows) {
      if (r.method != s.method || r.motions != s.motions || !r.ok || shown >= first_runs) continue;
      ++shown;
      os << "| " << r.run << " | " << F(r.x_mm) << " | " << F(r.y_mm) << " | " << F(r.z_mm) << " | "
         << F(r.rx_deg) << " | " << F(r.ry_deg) << " | " << F(r.rz_deg) << " |\n";
    }
    os << "| std (" << s.runs_ok << " runs) | " << F(s.std[0]) << " | " << F(s.std[1]) << " | "
       << F(s.std[2]) << " | " << F(s.std[3]) << " | " << F(s.std[4]) << " | " << F(s.std[5])
       << " |\n\n";
  }
  os << "| method | motions | ok/failed | rot err mean / p95 (deg) | trans err mean / p95 (mm) | "
        "touch mean / max / min (mm) | compensation improved |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& s : result.summary) {
    os << "| " << s.method << " | " << s.motions << " | " << s.runs_ok << "/" << s.runs_failed << " | "
       << F(s.rotation_error_mean_deg) << " / " << F(s.rotation_error_p95_deg) << " | "
       << F(s.translation_error_mean_mm, 3) << " / " << F(s.translation_error_p95_mm, 3) << " | "
       << F(s.touch_mean_mm, 3) << " / " << F(s.touch_max_mm, 3) << " / " << F(s.touch_min_mm, 3)
       << " | "
       << (s.compensation_improved_fraction < 0 ? std::string("-")
                                                : F(100.0 * s.compensation_improved_fraction, 0) + " % of runs")
       << " |\n";
  }
  return os.str();
}

}  // namespace handeye::evaluation
