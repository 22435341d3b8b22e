// Fixed-point observation files (docs/FORMATS.md section 8): 3D points measured in the camera
// frame, one file per sample, each point with an id that names the same physical point in every
// sample (a chessboard corner index, a marker).
//
//   points_<i>.txt  (handeye's own format, beside the ViSP pose_fPe_<i>.yaml of the same sample)
//     # comment
//     <id> <X> <Y> <Z>          one point per line, in the unit of dataset.yaml points.unit
//                               (default m)
//
//   jin3d (Jin et al., github.com/MatthewJin001/3Ddata): robot/tcp.txt rows `x y z roll pitch yaw`
//   (mm, rad, R = Rz(yaw) Ry(pitch) Rx(roll)), row k = sample k; pointUndistort/<k>_undistort.txt
//   with lines alternating `<id> X Y Z` (mm, camera frame) and `<id> u v 0` (pixels).
//
// Every reader converts to metres once, here, and checks the values: finite numbers, integer ids,
// no duplicate id in a sample, at least one point, and a plausible distance from the camera (a
// file in mm declared as m puts points hundreds of "metres" away). IoError names the file, the
// sample and the line.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/geometry/euler.h"
#include "handeye/geometry/fixed_point_types.h"
#include "handeye/geometry/pose.h"

namespace handeye::io {

struct PointRecord {
  int point_id = 0;
  Eigen::Vector3d p_in_cam_m = Eigen::Vector3d::Zero();  // camera frame, metres
  int line = 0;                                          // 1-based line in its file
};

// Plausible distances of a measured point from the camera, metres. Depth cameras and stereo rigs
// measure from about 0.1 m to a few metres; 20 m is far beyond any of them, and a whole sample
// within 5 mm of the optical centre is no measurement either. Outside this range the unit is wrong.
constexpr double kMaxPointDistanceM = 20.0;
constexpr double kMinSampleDistanceM = 0.005;

// points_<i>.txt: `id X Y Z` per line (whitespace or commas), '#' starts a comment, blank lines
// are ignored. `scale_to_m` converts the file's unit (1 for m, 1e-3 for mm); `unit_name` is used
// in the plausibility message ("m", "mm").
std::vector<PointRecord> ReadPointsTxt(const std::string& path, const std::string& sample_id,
                                       double scale_to_m = 1.0, const std::string& unit_name = "m");

// points_<i>.txt text (`id X Y Z`, metres, full precision) that ReadPointsTxt reads back exactly;
// `comment` becomes the first line after "# ".
std::string FormatPointsTxt(const std::vector<PointObservation>& points, const std::string& comment);

// pointUndistort/<k>_undistort.txt of the jin3d layout: the 3D lines (`id X Y Z`, odd lines) are
// kept, each must be followed by its pixel line (`id u v 0`, same id), which is only checked.
std::vector<PointRecord> ReadJin3dPointFile(const std::string& path, const std::string& sample_id,
                                            double scale_to_m = 1e-3, const std::string& unit_name = "mm");

// Robot poses as rows `x y z ax ay az` (angles by axis, radians; R = EulerToRotation(convention,
// (ax, ay, az))), one per non-empty line, row 1 first; `translation_scale_to_m` converts x y z.
// jin3d's robot/tcp.txt is this with convention zyx and millimetres.
// `rows` (when given) receives the six numbers of every row as written.
std::vector<Pose> ReadEulerPoseRows(const std::string& path, const EulerConvention& convention,
                                    double translation_scale_to_m,
                                    std::vector<std::vector<double>>* rows = nullptr);

// Plausibility of one sample's points (see kMaxPointDistanceM): IoError naming the file, sample,
// line and the unit that would fit.
void CheckPointDistances(const std::vector<PointRecord>& points, const std::string& path,
                         const std::string& sample_id, const std::string& unit_name);

// Flange poses for the TCP (four-point) calibration, with where each came from.
struct FlangePose {
  std::string id;       // file id ("3" for pose_fPe_3.yaml) or the row number
  Pose base_from_flange = Pose::Identity();
  std::string source;   // "poses.txt row 3" or ".../pose_fPe_3.yaml"
};

// Either a folder of ViSP pose_fPe_<i>.yaml files (metres, theta-u; sorted by id) or a text file
// with one pose per line `x y z qx qy qz qw` (metres; quaternion of base_from_flange, unit within
// 1e-6; whitespace or commas; '#' comments). IoError for anything else.
std::vector<FlangePose> ReadFlangePoses(const std::string& path);

// tcp.yaml, the output of `handeye tcp` (docs/CLI_FIXED_POINT.md): p_in_flange_m and p_in_base_m
// are read back; every other key is informative. IoError when either is missing or malformed.
struct TcpFile {
  Eigen::Vector3d p_in_flange_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_in_base_m = Eigen::Vector3d::Zero();
};
TcpFile ReadTcpYaml(const std::string& path);

}  // namespace handeye::io
