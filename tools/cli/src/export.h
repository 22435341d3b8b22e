// The export flags shared by `handeye calibrate --export` and `handeye export` (export.cpp;
// docs/EXPORTS.md): which formats, and the frame names of the transforms.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"
#include "handeye/report/exports.h"
#include "handeye/solvers/types.h"

namespace CLI {
class App;
class Option;
}

namespace handeye::cli {

struct ExportFlags {
  std::string formats;  // "urdf,ros2,json,matrix" | "all"; empty: no export (calibrate)
  std::string camera_parent, camera, target_parent, target;  // empty: the setup's default
  std::vector<CLI::Option*> frame_options;

  // --export (with `default_formats` in its help), --parent-frame, --child-frame,
  // --target-parent-frame, --target-frame.
  void Register(CLI::App* sub, const std::string& export_help);
  // The formats, empty when --export was not given. Throws InputError for a bad list, a bad frame
  // name, or a frame flag without --export. Checked before any file is read.
  std::vector<report::ExportFormat> Formats() const;
  // The frames of `setup`: the defaults, overridden by the flags given. Throws InputError when a
  // transform's parent and child frames are the same.
  report::ExportFrames Frames(Setup setup) const;
};

// The transforms of one result: the camera mount and, unless the method estimates points rather
// than a target pose (input "fixed points"), the target mount.
std::vector<report::FrameTransform> ExportedTransforms(Setup setup, const Pose& camera_mount,
                                                       const std::optional<Pose>& target_mount,
                                                       bool target_is_points, const report::ExportFrames& frames);

// Writes the export files of one result into `dir`.
void WriteExports(const std::string& dir, const std::vector<report::FrameTransform>& transforms,
                  const std::vector<report::ExportFormat>& formats, const report::ExportSource& source);

// `handeye calibrate --export`: the files of one method's usable result into its folder `dir`
// (nothing when `formats` is empty or the result is not usable).
void WriteResultExports(const std::string& dir, const HandEyeResult& result, Setup setup, bool target_is_points,
                        const std::string& dataset_dir, const std::vector<report::ExportFormat>& formats,
                        const report::ExportFrames& frames);
// The line calibrate prints after the results: the formats, how many methods, the frames; empty
// without --export.
std::string ExportSummaryLine(const std::vector<report::ExportFormat>& formats, const report::ExportFrames& frames,
                              const std::vector<HandEyeResult>& results);

}  // namespace handeye::cli
