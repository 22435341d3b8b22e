// handeye export: a calibration result as URDF, ROS 2, JSON and a plain matrix; and the export
// flags `handeye calibrate --export` shares (export.h). docs/EXPORTS.md.
#include "export.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/io/file_util.h"
#include "handeye/report/result_read.h"

namespace handeye::cli {
namespace fs = std::filesystem;

void ExportFlags::Register(CLI::App* sub, const std::string& export_help) {
  sub->add_option("--export", formats, export_help);
  frame_options = {
      sub->add_option("--parent-frame", camera_parent,
                      "Export: parent frame of the camera mount (default: flange for eye-in-hand, base for eye-to-hand)"),
      sub->add_option("--child-frame", camera, "Export: the camera frame (default: camera_optical_frame)"),
      sub->add_option("--target-parent-frame", target_parent,
                      "Export: parent frame of the target mount (default: base for eye-in-hand, flange for eye-to-hand)"),
      sub->add_option("--target-frame", target, "Export: the target frame (default: calibration_target)")};
}

std::vector<report::ExportFormat> ExportFlags::Formats() const {
  const char* names[] = {"--parent-frame", "--child-frame", "--target-parent-frame", "--target-frame"};
  const std::string* values[] = {&camera_parent, &camera, &target_parent, &target};
  for (int k = 0; k < 4; ++k) {
    if (frame_options.size() == 4 && frame_options[static_cast<std::size_t>(k)]->count() > 0) {
      if (formats.empty()) throw InputError(std::string(names[k]) + ": applies only with --export");
      const std::string why = report::FrameNameProblem(*values[k]);
      if (!why.empty()) throw InputError(std::string(names[k]) + ": " + why);
    }
  }
  std::vector<report::ExportFormat> out;
  if (formats.empty()) return out;
  std::string why;
  if (!report::ParseExportFormats(formats, &out, &why)) throw InputError("--export " + formats + ": " + why);
  return out;
}

report::ExportFrames ExportFlags::Frames(Setup setup) const {
  report::ExportFrames f = report::DefaultExportFrames(setup);
  if (!camera_parent.empty()) f.camera_parent = camera_parent;
  if (!camera.empty()) f.camera = camera;
  if (!target_parent.empty()) f.target_parent = target_parent;
  if (!target.empty()) f.target = target;
  const std::string why = report::ExportFramesProblem(f);
  if (!why.empty())
    throw InputError("export frames (" + std::string(ToString(setup)) + "): " + why +
                     " (--parent-frame, --child-frame, --target-parent-frame, --target-frame)");
  return f;
}

std::vector<report::FrameTransform> ExportedTransforms(Setup setup, const Pose& camera_mount,
                                                       const std::optional<Pose>& target_mount, bool target_is_points,
                                                       const report::ExportFrames& frames) {
  return report::TransformsOf(setup, camera_mount, target_is_points ? std::nullopt : target_mount, frames);
}

void WriteExports(const std::string& dir, const std::vector<report::FrameTransform>& transforms,
                  const std::vector<report::ExportFormat>& formats, const report::ExportSource& source) {
  fs::create_directories(dir);
  for (const report::ExportFile& f : report::FormatExports(transforms, formats, source))
    io::WriteFileAtomic((fs::path(dir) / f.name).string(), f.text);
}

void WriteResultExports(const std::string& dir, const HandEyeResult& result, Setup setup, bool target_is_points,
                        const std::string& dataset_dir, const std::vector<report::ExportFormat>& formats,
                        const report::ExportFrames& frames) {
  if (formats.empty() || !result.usable()) return;
  const report::ExportSource source{result.method, setup, dataset_dir, Version()};
  WriteExports(dir, ExportedTransforms(setup, result.camera_mount(), result.target_mount(), target_is_points, frames),
               formats, source);
}

std::string ExportSummaryLine(const std::vector<report::ExportFormat>& formats, const report::ExportFrames& frames,
                              const std::vector<HandEyeResult>& results) {
  if (formats.empty()) return "";
  int exported = 0;
  for (const HandEyeResult& r : results) exported += r.usable() ? 1 : 0;
  std::string names;
  for (report::ExportFormat f : formats) names += (names.empty() ? "" : ",") + std::string(report::ToString(f));
  return "exported (" + names + ") for " + std::to_string(exported) + " method(s) into <out>/<method>/, frames " +
         frames.camera_parent + " -> " + frames.camera + " and " + frames.target_parent + " -> " + frames.target + "\n";
}

namespace {

struct ExportArgs {
  std::string result;
  std::string method;
  OutputFlags output;  // optional: without --out the files go to stdout
  ExportFlags flags;
};

// One result folder to export: its result.json and the name of its output sub-folder ("" when
// --result is the method's own folder).
struct ResultFolder {
  fs::path json;
  std::string sub;
};

std::vector<ResultFolder> FindResults(const ExportArgs& a) {
  const fs::path dir(a.result);
  if (!fs::is_directory(dir)) throw InputError("--result " + a.result + ": not a folder");
  if (fs::exists(dir / "result.json")) {
    if (!a.method.empty())
      throw InputError("--method: " + a.result + " holds one result (result.json); --method selects among the "
                       "method folders of a calibrate output");
    return {{dir / "result.json", ""}};
  }
  std::vector<ResultFolder> all;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / "result.json"))
      all.push_back({e.path() / "result.json", e.path().filename().string()});
  std::sort(all.begin(), all.end(), [](const ResultFolder& x, const ResultFolder& y) { return x.sub < y.sub; });
  if (all.empty())
    throw InputError("--result " + a.result + ": no result.json in it nor in any of its folders (give a "
                     "`handeye calibrate` output folder or one of its method folders)");
  if (a.method.empty()) return all;
  std::vector<ResultFolder> chosen;
  std::stringstream ss(a.method);
  for (std::string name; std::getline(ss, name, ',');) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const ResultFolder& r) { return r.sub == name; });
    if (it == all.end()) {
      std::string known;
      for (const ResultFolder& r : all) known += (known.empty() ? "" : ", ") + r.sub;
      throw InputError("--method " + name + ": no result for it in " + a.result + " (there: " + known + ")");
    }
    chosen.push_back(*it);
  }
  return chosen;
}

int RunExport(const ExportArgs& a, std::ostream& out, std::ostream& err) {
  const std::vector<report::ExportFormat> formats = a.flags.Formats();
  RunInputs inputs;
  inputs.AddFolder(a.result, "--result");
  if (a.output.given()) CheckFolderOutput(a.output, inputs);
  const std::vector<ResultFolder> folders = FindResults(a);
  struct Pending {
    std::string sub;
    std::vector<report::ExportFile> files;
  };
  std::vector<Pending> pending;
  for (const ResultFolder& f : folders) {
    const report::ResultRecord r = report::ReadResultJsonInItsSetup(f.json.string(), f.sub);
    if (!r.usable) {
      const std::string why = f.json.string() + ": method " + r.method + " has no usable result (" + r.status +
                              (r.message.empty() ? "" : ": " + r.message) + "): nothing to export";
      if (folders.size() == 1 || !a.method.empty()) throw InputError(why);
      err << "note: " << why << "\n";
      continue;
    }
    const Setup setup = *ParseSetup(r.setup);
    const report::ExportSource source{r.method, setup, r.dataset, r.tool_version.empty() ? Version() : r.tool_version};
    const auto transforms =
        ExportedTransforms(setup, r.camera_mount, r.target_mount, r.input == "fixed points", a.flags.Frames(setup));
    pending.push_back({f.sub, report::FormatExports(transforms, formats, source)});
  }
  if (pending.empty()) throw InputError("--result " + a.result + ": no usable result to export");
  if (!a.output.given()) {
    for (const Pending& p : pending)
      for (const report::ExportFile& file : p.files)
        out << "==> " << (p.sub.empty() ? "" : p.sub + "/") << file.name << " <==\n" << file.text << "\n";
    return kExitOk;
  }
  OutputFolder staged(a.output, inputs);
  std::size_t count = 0;
  for (const Pending& p : pending) {
    const fs::path dir = fs::path(staged.path()) / p.sub;
    fs::create_directories(dir);
    for (const report::ExportFile& file : p.files) io::WriteFileAtomic((dir / file.name).string(), file.text);
    count += p.files.size();
  }
  staged.Commit();
  out << "wrote " << count << " export file(s) for " << pending.size() << " result(s) to "
      << staged.target() << "\n";
  return kExitOk;
}

}  // namespace

Runner AddExport(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  args->flags.formats = "all";
  CLI::App* sub = app.add_subcommand("export", "A calibration result as URDF, ROS 2 launch / command line, JSON and matrix");
  sub->add_option("--result", args->result,
                  "A `handeye calibrate` output folder (every method in it) or one method folder (its result.json)")
      ->required();
  sub->add_option("--method", args->method, "Only these methods of a calibrate output folder (comma-separated)");
  args->output.Register(sub, "export", "Output folder (replaced as a whole); default: print the files to stdout",
                        /*required=*/false);
  args->flags.Register(sub, "Formats: urdf,ros2,json,matrix or all (default all)");
  return [args](std::ostream& out, std::ostream& err) { return RunExport(*args, out, err); };
}

}  // namespace handeye::cli
