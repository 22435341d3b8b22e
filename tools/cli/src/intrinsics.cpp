// handeye intrinsics: calibrate the camera from a dataset's own chessboard images.
#include <filesystem>
#include <memory>

#include "commands.h"
#include "common.h"
#include "handeye/cli/cli.h"
#include "handeye/detection/intrinsics.h"
#include "handeye/io/camera_files.h"

namespace handeye::cli {
namespace {

struct IntrinsicsArgs {
  DatasetFlags data;
  OutputFlags output;
  bool fix_k3 = false;
  bool zero_tangential = false;
};

// The camera file with a comment line after its first line (the XML declaration, OpenCV's
// %YAML:1.0) saying handeye wrote it, so that a later run may replace it (output.h).
std::string WithSignature(const std::string& text, const std::string& open, const std::string& close) {
  const std::size_t eol = text.find('\n');
  const std::string comment = open + kOutputSignature + ": written by handeye intrinsics" + close + "\n";
  return eol == std::string::npos ? comment + text : text.substr(0, eol + 1) + comment + text.substr(eol + 1);
}

int Run(const IntrinsicsArgs& args, std::ostream& out) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(args.output.out).extension().string();
  const bool xml = ext == ".xml";
  if (!xml && ext != ".yaml" && ext != ".yml")
    throw InputError("--out must end in .xml (ViSP camera.xml) or .yaml/.yml (OpenCV); got '" + args.output.out + "'");
  RunInputs inputs;
  inputs.AddFolder(args.data.dataset, "--dataset");
  CheckFileOutput(args.output, inputs);
  const io::Dataset dataset = io::LoadDataset(args.data.dataset, args.data.ToLoadOptions());
  if (!dataset.Target())
    throw InputError("the target size is unknown for " + dataset.dir +
                     ": pass --board COLSxROWS --square LENGTH (inner corners) or --target (docs/DETECTION.md)");
  std::vector<detection::ImageInput> images;
  for (const io::DatasetSample& s : dataset.samples)
    if (!s.image_path.empty()) images.push_back({s.id, s.image_path});
  detection::IntrinsicsOptions options;
  options.fix_k3 = args.fix_k3;
  options.zero_tangential = args.zero_tangential;
  const detection::IntrinsicsResult r = detection::CalibrateIntrinsics(images, *dataset.Target(), options);
  for (const auto& [id, reason] : r.dropped) out << "dropped image " << id << ": " << reason << "\n";
  if (!r.ok) throw InputError("intrinsics calibration of " + dataset.dir + " failed: " + r.message);
  const CameraIntrinsics& c = r.camera;
  if (xml && (c.distortion[1] != 0 || c.distortion[2] != 0 || c.distortion[3] != 0 || c.distortion[4] != 0))
    throw InputError("the calibrated model has k2, p1, p2 or k3, which camera.xml cannot hold; write "
                     "OpenCV YAML instead (--out intrinsics.yaml)");
  OutputFile file(args.output, inputs);
  file.Write(xml ? WithSignature(io::FormatVispCameraXml(c), "<!-- ", " -->") : WithSignature(io::FormatOpenCvCameraYaml(c), "# ", ""));
  out << "calibrated " << c.width_px << "x" << c.height_px << " camera from " << r.used_ids.size()
      << " images: RMS " << r.rms_px << " px, fx " << c.fx_px << ", fy " << c.fy_px << ", cx "
      << c.cx_px << ", cy " << c.cy_px << ", distortion (k1 k2 p1 p2 k3) " << c.distortion[0] << " "
      << c.distortion[1] << " " << c.distortion[2] << " " << c.distortion[3] << " " << c.distortion[4]
      << "\nwrote " << args.output.out << "\n";
  return kExitOk;
}

}  // namespace

Runner AddIntrinsics(CLI::App& app) {
  auto args = std::make_shared<IntrinsicsArgs>();
  CLI::App* sub = app.add_subcommand("intrinsics", "Calibrate camera intrinsics from a dataset's target images");
  sub->add_option("--dataset", args->data.dataset, "Dataset folder")->required();
  args->output.Register(sub, "intrinsics", "Output: camera.xml (ViSP, k1 only) or .yaml (OpenCV, full model)");
  sub->add_option("--board", args->data.board, "Chessboard inner corners COLSxROWS, e.g. 28x17");
  sub->add_option("--square", args->data.square, "Square size, metres or with unit (20mm)");
  sub->add_option("--target", args->data.target, "Any target in one line instead of --board/--square (e.g. charuco:DICT_5X5_100:8x11:0.03:0.022)");
  sub->add_flag("--fix-k3", args->fix_k3, "Fix k3 = 0 (narrow lenses, few views)");
  sub->add_flag("--zero-tangential", args->zero_tangential, "Fix p1 = p2 = 0");
  return [args](std::ostream& out, std::ostream&) { return Run(*args, out); };
}

}  // namespace handeye::cli
