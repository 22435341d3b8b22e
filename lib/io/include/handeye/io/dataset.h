// A calibration dataset is a folder. LoadDataset detects its layout (docs/FORMATS.md):
//   "visp"       ViSP 3.x tutorial: pose_fPe_<i>.yaml, optional pose_cPo_<i>.yaml, image-<i>.png,
//                camera.xml
//   "visp-2025"  ViSP 2025 apps: <prefix>pose_rPe_<i>.yaml (or <prefix>pose_fPe_<i>.yaml with a
//                non-empty prefix), <prefix>image-<i>.png, <prefix>camera.xml, chessboard-data.txt
//   "rwhe"       RWHE-Calib: RobotPosesVec.txt (row k = sample k, row-major 4x4, metres), <k>.png
//                with a zero-padded stem ("01"), squaresize.txt ("20mm")
//   "manifest"   dataset.yaml names the robot pose files (robot_poses: table or files, any
//                controller's layout: pose_source.h); images by files.image
//   "jin3d"      Jin et al. 3D data: robot/tcp.txt (row k = sample k, x y z roll pitch yaw in mm and
//                rad, Euler zyx), pointUndistort/<k>_undistort.txt (corner points, mm); points.h
// In the ViSP layouts, <prefix>points_<i>.txt beside pose_fPe_<i>.yaml gives fixed-point
// observations of sample i (points.h; unit from dataset.yaml points.unit, default m).
// plus, in any layout, dataset.yaml (manifest) and truth.yaml (ground truth of simulated data).
// Samples are paired by id from the file names, never by position in a list.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"
#include "handeye/geometry/target.h"
#include "handeye/geometry/target_spec.h"
#include "handeye/io/manifest.h"
#include "handeye/io/points.h"
#include "handeye/io/truth.h"

namespace handeye::io {

struct DatasetSample {
  std::string id;                        // "3" for pose_fPe_3.yaml, "01" for 01.png
  Pose base_from_flange;                 // robot pose, metres (translation_unit applied)
  std::optional<Pose> cam_from_target;   // pose_cPo_<id>.yaml when present
  std::string image_path;                // empty when the sample has no image
  std::string pose_source;               // "…/pose_fPe_3.yaml" or "…/RobotPosesVec.txt row 10"
  std::vector<PointRecord> points;       // fixed points seen by the camera (metres); may be empty
  std::string points_path;               // file of `points`, empty when there are none
  // Aligned depth images of the sample (ViSP layouts: <prefix>depth-<i>.png, or several frames
  // <prefix>depth-<i>_<k>.png, sorted by k; .tif/.tiff for float depth and XYZ images); empty when
  // there are none.
  std::vector<std::string> depth_paths;
  // The numbers the robot pose was read from, as written (Dataset::robot_reading turned them into
  // base_from_flange); the convention check tries other readings on them.
  std::vector<double> robot_values;
  // The same for the target pose (pose_cPo file or target_poses: block); empty without one.
  std::vector<double> target_values;
  std::string target_source;  // the file (and line) of cam_from_target, empty without one
};

struct Dataset {
  std::string dir;
  std::string layout;                        // "visp" | "visp-2025" | "rwhe" | "jin3d" | "manifest"
  std::vector<DatasetSample> samples;        // sorted by numeric id
  std::optional<CameraIntrinsics> camera;
  std::string camera_path;
  // Set when any board fact is known. A field nobody gave is 0 (cols/rows) or 0.0 (square_m):
  // check board->IsValid() before use. RWHE's squaresize.txt gives only the square size.
  std::optional<BoardSpec> board;
  std::string board_source;                  // e.g. "chessboard-data.txt"
  // The target, complete and valid: the chessboard of `board` when that is valid, or a target of
  // another type (circle grid, ChArUco, AprilTag) from --target or dataset.yaml `target:` (board
  // is then unset). Unset when nothing or only part of a chessboard is known.
  std::optional<TargetSpec> target;
  std::string target_source;                 // where `target` comes from
  // `target`, or the chessboard of a valid `board` (a Dataset filled in by hand): what every
  // consumer uses.
  std::optional<TargetSpec> Target() const {
    if (target) return target;
    if (board && board->IsValid()) return TargetSpec::Chessboard(*board);
    return std::nullopt;
  }
  Setup setup = Setup::kEyeInHand;
  std::vector<std::string> notes;            // facts the user should see, never errors
  std::optional<Truth> truth;                // truth.yaml when present
  std::optional<Manifest> manifest;          // dataset.yaml when present
  int samples_with_points = 0;               // samples with fixed-point observations
  int samples_with_depth = 0;                // samples with depth images
  // Metres per depth unit (dataset.yaml depth.scale_m_per_unit) of 16-bit depth images, and per
  // value of float depth and XYZ images (depth.unit); unset when not given.
  std::optional<double> depth_scale_m_per_unit, depth_float_unit_m;
  // How the robot pose values read (pose_reading.h): the layout's own convention (ViSP: theta-u
  // in m; RWHE: row-major 4x4; jin3d: Euler angles) or what dataset.yaml robot_poses says, and
  // where that comes from ("the visp layout", "dataset.yaml robot_poses (line 3)").
  PoseReading robot_reading;
  std::string robot_reading_source;
  // How the target pose values read (pose_cPo files: theta-u in m), and whether they came from a
  // target_poses: table or files.
  PoseReading target_reading;
  bool target_from_manifest = false;
};

// Command-line facts. They override the files; a conflict with the manifest or a board file is
// reported in Dataset::notes.
struct LoadOptions {
  std::optional<int> board_cols, board_rows;
  std::optional<double> square_m;
  // --target: any target; overrides every file. Not together with the chessboard facts above.
  std::optional<TargetSpec> target;
  std::optional<Setup> setup;
};

// IoError for a missing folder, a folder matching no layout (the message lists what was looked
// for), several layouts at once, any unreadable or malformed file, duplicate ids ("1" and "01"),
// an image, a pose_cPo or a point file without a robot pose. A robot pose without an image is kept
// (with an empty image_path) and noted.
Dataset LoadDataset(const std::string& dir, const LoadOptions& options = {});

// Robot poses of a RWHE-Calib RobotPosesVec.txt, one per non-empty line (row 1 first). Each row
// must hold 16 finite numbers, end in 0 0 0 1, and have an orthonormal rotation (1e-5); the
// rotation is then projected onto SO(3). `translation_scale_to_m` multiplies the translations.
// `rows` (when given) receives the 16 numbers of every row as written.
std::vector<Pose> ReadRwheRobotPoses(const std::string& path, double translation_scale_to_m = 1.0,
                                     std::vector<std::vector<double>>* rows = nullptr);

// chessboard-data.txt of the ViSP 2025 apps ("Chessboard\n9 x 6\nsquare size: 0.0236 m") and
// squaresize.txt of RWHE-Calib ("20mm"; m, mm and cm accepted).
BoardFacts ReadChessboardDataTxt(const std::string& path);
double ReadSquareSizeTxt(const std::string& path);

}  // namespace handeye::io
