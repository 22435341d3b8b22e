// Exports of a calibration result for the tools users take it to (docs/EXPORTS.md): a URDF
// fixed <joint> per transform, a ROS 2 launch file and the equivalent `ros2 run tf2_ros
// static_transform_publisher` command lines, a plain 4x4 matrix per transform, and one JSON file
// with every transform. Each transform is published as parent_from_child (x_in_parent =
// parent_from_child * x_in_child, docs/FRAMES.md): the pose of the child frame in the parent
// frame, which is what URDF's <origin> and a tf transform from frame_id to child_frame_id carry.
//
//   eye-in-hand:  camera mount  flange_from_cam      parent flange, child the camera
//                 target mount  base_from_target     parent base,   child the target
//   eye-to-hand:  camera mount  base_from_cam        parent base,   child the camera
//                 target mount  flange_from_target   parent flange, child the target
//
// The parent is the frame the child is rigidly attached to: the camera on the flange (eye-in-hand)
// moves with it, a fixed camera (eye-to-hand) hangs off the base. The camera frame is the optical
// frame of the calibration (x right, y down, z forward: OpenCV's, REP 103's *_optical_frame).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"

namespace handeye::report {

enum class ExportFormat { kUrdf, kRos2, kJson, kMatrix };
const char* ToString(ExportFormat format);  // "urdf", "ros2", "json", "matrix"
// "urdf,ros2,json,matrix" (any subset, any order, or "all") -> the formats in canonical order.
// False with `why` for an empty list, an unknown or a repeated name.
bool ParseExportFormats(const std::string& list, std::vector<ExportFormat>* formats,
                        std::string* why);

// The frame names of the exported transforms.
struct ExportFrames {
  std::string camera_parent;  // eye-in-hand "flange", eye-to-hand "base"
  std::string camera;         // "camera_optical_frame"
  std::string target_parent;  // eye-in-hand "base", eye-to-hand "flange"
  std::string target;         // "calibration_target"
};
ExportFrames DefaultExportFrames(Setup setup);
// Empty when `name` can be a URDF link name and a tf frame id (letters, digits, '_', '-', '.',
// '/' inside; not empty, not starting with '/'), else why not.
std::string FrameNameProblem(const std::string& name);
// Empty when every name is valid and the two names of each transform differ, else why not
// ("camera mount: the parent and the child frame are both 'flange'").
std::string ExportFramesProblem(const ExportFrames& frames);

// One transform to export.
struct FrameTransform {
  std::string role;    // "camera mount" | "target mount"
  std::string name;    // the result's name: "flange_from_cam", "base_from_target", ...
  std::string parent;  // frame names
  std::string child;
  Pose parent_from_child = Pose::Identity();
};

// Where the transforms come from, for the comments of every file.
struct ExportSource {
  std::string method;
  Setup setup = Setup::kEyeInHand;
  std::string dataset;
  std::string tool_version;
};

// The camera mount and, when given, the target mount of a result, named by `frames`.
std::vector<FrameTransform> TransformsOf(Setup setup, const Pose& camera_mount,
                                         const std::optional<Pose>& target_mount,
                                         const ExportFrames& frames);

// URDF's <origin rpy>: roll about x, then pitch about y, then yaw about z, all about the fixed
// axes of the parent frame: R = Rz(yaw) Ry(pitch) Rx(roll). Returns (roll, pitch, yaw) in
// radians with pitch in [-pi/2, pi/2]; they reproduce R to rounding, next to gimbal lock too
// (euler.h). At gimbal lock (pitch = +-pi/2) roll is 0.
Eigen::Vector3d UrdfRpy(const Eigen::Matrix3d& rotation);
Eigen::Matrix3d RotationFromUrdfRpy(const Eigen::Vector3d& roll_pitch_yaw_rad);

struct ExportFile {
  std::string name;  // file name, e.g. "camera_mount.urdf"
  std::string text;
};

// One URDF robot per transform, its two links and the fixed joint between them:
// camera_mount.urdf, target_mount.urdf.
std::string FormatUrdf(const FrameTransform& transform, const ExportSource& source);
// A ROS 2 Python launch file with one tf2_ros static_transform_publisher node per transform
// (new-style flags, Humble and newer).
std::string FormatRos2Launch(const std::vector<FrameTransform>& transforms, const ExportSource& source);
// The same as `ros2 run tf2_ros static_transform_publisher` command lines (a shell script that
// starts one publisher per transform), with the positional form of Foxy and Galactic in comments.
std::string FormatRos2Commands(const std::vector<FrameTransform>& transforms, const ExportSource& source);
// The 4x4 parent_from_child, one row per line, translation in metres, with comment lines ('#')
// that spell out the direction and the units.
std::string FormatMatrix(const FrameTransform& transform, const ExportSource& source);
// Every transform: frames, matrix, translation, quaternion (xyzw), URDF rpy.
nlohmann::json ExportJson(const std::vector<FrameTransform>& transforms, const ExportSource& source);

// The files of `formats` (canonical order): urdf -> one .urdf per transform; ros2 ->
// static_transforms.launch.py and static_transforms.sh; json -> transforms.json; matrix -> one
// .txt per transform.
std::vector<ExportFile> FormatExports(const std::vector<FrameTransform>& transforms,
                                      const std::vector<ExportFormat>& formats,
                                      const ExportSource& source);

}  // namespace handeye::report
