// handeye tcp: four-point TCP calibration (seed 000 section 5.2) from >= 4 flange poses that touch
// one fixed point with the tool tip. Writes tcp.yaml (docs/CLI_FIXED_POINT.md); `handeye evaluate
// --tcp` reads its p_in_base_m as the true point.
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/io/file_util.h"
#include "handeye/io/points.h"
#include "handeye/solvers/tcp.h"

namespace handeye::cli {
namespace {

struct TcpArgs {
  std::string poses;
  OutputFlags output;
};

// A YAML double-quoted scalar.
std::string Quote(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string List(const Eigen::Vector3d& v) {
  return "[" + io::FormatDouble(v.x()) + ", " + io::FormatDouble(v.y()) + ", " + io::FormatDouble(v.z()) + "]";
}

int Run(const TcpArgs& args, std::ostream& out) {
  RunInputs inputs;
  std::error_code ec;
  if (std::filesystem::is_directory(args.poses, ec)) inputs.AddFolder(args.poses, "--poses");
  else inputs.AddFile(args.poses, "--poses");
  CheckFileOutput(args.output, inputs);
  const std::vector<io::FlangePose> poses = io::ReadFlangePoses(args.poses);
  const TcpOptions options;
  if (static_cast<int>(poses.size()) < options.min_poses) {
    throw InputError(args.poses + ": " + std::to_string(poses.size()) + " flange poses; the four-point TCP calibration needs at least " +
                     std::to_string(options.min_poses));
  }
  std::vector<Pose> base_from_flange;
  for (const io::FlangePose& p : poses) base_from_flange.push_back(p.base_from_flange);
  const TcpResult r = SolveTcp(base_from_flange, options);
  if (!r.usable()) throw InputError(args.poses + ": " + ToString(r.status) + ": " + r.message);

  std::ostringstream yaml;
  yaml << "# " << kOutputSignature << ": handeye tcp, four-point TCP calibration (docs/CLI_FIXED_POINT.md). Metres.\n"
       << "poses: " << Quote(args.poses) << "\n"
       << "p_in_flange_m: " << List(r.p_in_flange) << "\n"
       << "p_in_base_m: " << List(r.p_in_base) << "\n"
       << "spread_m: " << io::FormatDouble(r.spread_m) << "\n"
       << "rms_m: " << io::FormatDouble(r.rms_m) << "\n"
       << "rotation_spread_deg: " << io::FormatDouble(r.rotation_spread_deg) << "\n"
       << "residuals:\n";
  for (std::size_t i = 0; i < poses.size(); ++i)
    yaml << "  - {id: \"" << poses[i].id << "\", residual_m: " << io::FormatDouble(r.residuals_m[i]) << "}\n";
  OutputFile file(args.output, inputs);
  file.Write(yaml.str());

  out << std::fixed << std::setprecision(3);
  out << "TCP from " << poses.size() << " flange poses (" << args.poses << ")\n"
      << "p_in_flange [mm]: " << 1000.0 * r.p_in_flange.x() << " " << 1000.0 * r.p_in_flange.y() << " "
      << 1000.0 * r.p_in_flange.z() << "\n"
      << "p_in_base   [mm]: " << 1000.0 * r.p_in_base.x() << " " << 1000.0 * r.p_in_base.y() << " "
      << 1000.0 * r.p_in_base.z() << "\n";
  for (std::size_t i = 0; i < poses.size(); ++i)
    out << "  pose " << poses[i].id << ": residual " << 1000.0 * r.residuals_m[i] << " mm\n";
  out << "spread " << 1000.0 * r.spread_m << " mm (largest distance between two tip positions), rms "
      << 1000.0 * r.rms_m << " mm, rotation spread " << std::setprecision(1) << r.rotation_spread_deg
      << " deg\n"
      << "written to " << args.output.out << "\n";
  return kExitOk;
}

}  // namespace

Runner AddTcp(CLI::App& app) {
  auto args = std::make_shared<TcpArgs>();
  CLI::App* sub = app.add_subcommand("tcp", "Four-point TCP calibration: the tool tip in the flange and the touched point in the base");
  sub->add_option("--poses", args->poses,
                  "Flange poses touching one point: a folder of pose_fPe_<i>.yaml, or a text file of lines 'x y z qx qy qz qw' (m)")
      ->required();
  args->output.Register(sub, "tcp", "tcp.yaml to write (p_in_flange_m, p_in_base_m, residuals, spread)");
  return [args](std::ostream& out, std::ostream&) { return Run(*args, out); };
}

}  // namespace handeye::cli
