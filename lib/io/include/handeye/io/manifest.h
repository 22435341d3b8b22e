// dataset.yaml: facts about a dataset that its files do not carry. Every key is optional; an
// unknown key is an error that names it (a typo must not pass silently). docs/FORMATS.md has the
// schema and an example.
#pragma once

#include <optional>
#include <string>

#include "handeye/geometry/euler.h"
#include "handeye/geometry/setup.h"
#include "handeye/geometry/camera.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/target_spec.h"
#include "handeye/io/pose_source.h"

namespace handeye::io {

// A partially known chessboard: either field may be missing (squaresize.txt gives only the square).
struct BoardFacts {
  std::optional<int> cols, rows;     // inner corners (OpenCV patternSize width, height)
  std::optional<double> square_m;
};

struct Manifest {
  std::string name, description;
  // target: {type: chessboard, inner_corners: [cols, rows], square_size_m: 0.0262}
  // (square_size_mm is accepted instead of square_size_m). board is set when any of it is given;
  // a field the file does not give is 0 (check board->IsValid() before use).
  std::optional<BoardSpec> board;
  // Any other target (circles, circles-asym, charuco, apriltag), complete: `target:` as a map with
  // its type's keys or the one-line form ("charuco:DICT_5X5_100:8x11:0.03:0.022", docs/FORMATS.md).
  // At most one of board and target is set.
  std::optional<TargetSpec> target;
  std::optional<Setup> setup;                           // setup: eye-in-hand | eye-to-hand
  std::optional<double> robot_translation_scale_to_m;   // robot_poses: {translation_unit: m | mm}
  std::optional<EulerConvention> euler;                 // robot_poses: {euler: zyx}
  // The robot_poses: and target_poses: blocks in full (pose_source.h): pose files of any layout
  // and how their values read. robot_translation_scale_to_m and euler above are the legacy keys
  // of the same block.
  std::optional<PoseSourceSpec> robot_pose_source, target_pose_source;
  std::optional<double> points_scale_to_m;              // points: {unit: m | mm} (points_<i>.txt)
  std::string camera_file;                              // camera: camera.xml (relative to the folder)
  // camera: {fx: 600, fy: 600, cx: 319.5, cy: 239.5, size: [640, 480], distortion: [k1, k2, p1, p2, k3]}:
  // the intrinsics written inline (px; OpenCV's pixel convention and distortion order). At most one
  // of camera_file and camera is set.
  std::optional<CameraIntrinsics> camera;
  // depth: {scale_m_per_unit: 0.0001}: metres per unit of the 16-bit depth images
  // (<prefix>depth-<i>.png, <prefix>depth-<i>_<k>.png; RealSense's depth scale: D405 0.0001,
  // D415/D435 0.001). Positive and at most 0.01 (1 cm per unit).
  std::optional<double> depth_scale_m_per_unit;
  // depth: {unit: m | mm}: the unit of 32-bit float depth maps and organized XYZ clouds (float
  // TIFF, <prefix>depth-<i>.tif[f]): 1 for m, 0.001 for mm.
  std::optional<double> depth_float_unit_m;
  // files: {image: "color/{id}.png", depth: "depth/{id}_{frame}.png"}: where a recording keeps
  // its colour and depth images, relative to the folder, for any layout with robot poses (ViSP,
  // ViSP 2025, RWHE). {id} (digits) is the sample id, matched by value ("007" is sample 7);
  // {frame} (digits, depth only, optional) orders several frames of one sample. Folders may be
  // given, but no placeholder in them. Replaces the layout's own image/depth file names.
  std::string image_pattern, depth_pattern;
};

Manifest ReadManifest(const std::string& path);
std::string FormatManifest(const Manifest& manifest);
// A files.image (frames = false) or files.depth (frames = true) pattern: {id} once, {frame} at
// most once and only for depth, placeholders only in the file name, relative, no "..".
bool ValidFilePattern(const std::string& pattern, bool frames, std::string* why);  // ReadManifest(FormatManifest(m)) == m

}  // namespace handeye::io
