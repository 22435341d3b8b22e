#include "handeye/report/exports.h"

#include <Eigen/Geometry>
#include <cctype>
#include <sstream>

#include "handeye/geometry/euler.h"
#include "handeye/io/file_util.h"

namespace handeye::report {
namespace {

using io::FormatDouble;

constexpr ExportFormat kAllFormats[] = {ExportFormat::kUrdf, ExportFormat::kRos2, ExportFormat::kJson,
                                        ExportFormat::kMatrix};

// Text for a comment line: no line breaks (and, in XML, no "--").
std::string CommentText(std::string text, bool xml) {
  for (char& c : text)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (xml) {
    for (std::size_t p = text.find("--"); p != std::string::npos; p = text.find("--", p)) text.replace(p, 2, "- -");
  }
  return text;
}

std::string SourceLine(const ExportSource& s, bool xml) {
  return CommentText("handeye " + s.tool_version + ", method " + s.method + " (" + ToString(s.setup) +
                         "), dataset " + s.dataset,
                     xml);
}

// "the pose of the camera optical frame (x right, y down, z forward) 'camera' in the frame 'flange'".
std::string PoseText(const FrameTransform& t) {
  const bool camera = t.role == "camera mount";
  return std::string("the pose of the ") + (camera ? "camera optical frame (x right, y down, z forward)" : "target frame") +
         " '" + t.child + "' in the frame '" + t.parent + "'";
}

// PoseText and the equation: "...: x_in_flange = flange_from_cam * x_in_camera".
std::string Meaning(const FrameTransform& t) {
  return PoseText(t) + ": x_in_" + t.parent + " = " + t.name + " * x_in_" + t.child;
}

Eigen::Quaterniond CanonicalQuaternion(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return q;
}

// A ROS node name: letters, digits and '_' only.
std::string NodeName(const FrameTransform& t) {
  std::string name = "handeye_" + t.parent + "_to_" + t.child;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  return name;
}

std::vector<std::string> PublisherArguments(const FrameTransform& t) {
  const Eigen::Vector3d& p = t.parent_from_child.translation();
  const Eigen::Quaterniond q = CanonicalQuaternion(t.parent_from_child.linear());
  return {"--x", FormatDouble(p.x()), "--y", FormatDouble(p.y()), "--z", FormatDouble(p.z()),
          "--qx", FormatDouble(q.x()), "--qy", FormatDouble(q.y()), "--qz", FormatDouble(q.z()),
          "--qw", FormatDouble(q.w()), "--frame-id", t.parent, "--child-frame-id", t.child};
}

std::string FileStem(const FrameTransform& t) { return t.role == "camera mount" ? "camera_mount" : "target_mount"; }

}  // namespace

const char* ToString(ExportFormat format) {
  switch (format) {
    case ExportFormat::kUrdf: return "urdf";
    case ExportFormat::kRos2: return "ros2";
    case ExportFormat::kJson: return "json";
    case ExportFormat::kMatrix: return "matrix";
  }
  return "unknown";
}

bool ParseExportFormats(const std::string& list, std::vector<ExportFormat>* formats, std::string* why) {
  std::vector<bool> seen(4, false);
  std::stringstream ss(list);
  int count = 0;
  for (std::string name; std::getline(ss, name, ',');) {
    ++count;
    if (name == "all") {
      seen.assign(4, true);
      continue;
    }
    bool known = false;
    for (int k = 0; k < 4; ++k) {
      if (name != ToString(kAllFormats[k])) continue;
      known = true;
      if (seen[static_cast<std::size_t>(k)]) {
        *why = "'" + name + "' is given twice";
        return false;
      }
      seen[static_cast<std::size_t>(k)] = true;
    }
    if (!known) {
      *why = "unknown format '" + name + "' (expected urdf, ros2, json, matrix or all, comma-separated)";
      return false;
    }
  }
  if (count == 0) {
    *why = "no format given (expected urdf, ros2, json, matrix or all, comma-separated)";
    return false;
  }
  formats->clear();
  for (int k = 0; k < 4; ++k)
    if (seen[static_cast<std::size_t>(k)]) formats->push_back(kAllFormats[k]);
  return true;
}

ExportFrames DefaultExportFrames(Setup setup) {
  ExportFrames f;
  const bool in_hand = setup == Setup::kEyeInHand;
  f.camera_parent = in_hand ? "flange" : "base";
  f.camera = "camera_optical_frame";
  f.target_parent = in_hand ? "base" : "flange";
  f.target = "calibration_target";
  return f;
}

std::string FrameNameProblem(const std::string& name) {
  if (name.empty()) return "a frame name must not be empty";
  if (name.front() == '/') return "frame '" + name + "' starts with '/' (tf2 frame ids must not)";
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/') continue;
    return "frame '" + name + "' has the character '" + std::string(1, c) +
           "' (allowed: letters, digits, '_', '-', '.', '/')";
  }
  return "";
}

std::string ExportFramesProblem(const ExportFrames& f) {
  for (const std::string* name : {&f.camera_parent, &f.camera, &f.target_parent, &f.target}) {
    const std::string why = FrameNameProblem(*name);
    if (!why.empty()) return why;
  }
  if (f.camera_parent == f.camera) return "camera mount: the parent and the child frame are both '" + f.camera + "'";
  if (f.target_parent == f.target) return "target mount: the parent and the child frame are both '" + f.target + "'";
  return "";
}

std::vector<FrameTransform> TransformsOf(Setup setup, const Pose& camera_mount, const std::optional<Pose>& target_mount,
                                         const ExportFrames& frames) {
  const bool in_hand = setup == Setup::kEyeInHand;
  std::vector<FrameTransform> out;
  out.push_back({"camera mount", in_hand ? "flange_from_cam" : "base_from_cam", frames.camera_parent, frames.camera,
                 camera_mount});
  if (target_mount)
    out.push_back({"target mount", in_hand ? "base_from_target" : "flange_from_target", frames.target_parent,
                   frames.target, *target_mount});
  return out;
}

Eigen::Vector3d UrdfRpy(const Eigen::Matrix3d& rotation) {
  // EulerConvention zyx: R = Rz(az) Ry(ay) Rx(ax) with the angles by axis, (ax, ay, az) = (roll,
  // pitch, yaw).
  return RotationToEuler(*ParseEulerConvention("zyx"), rotation);
}

Eigen::Matrix3d RotationFromUrdfRpy(const Eigen::Vector3d& rpy) {
  return EulerToRotation(*ParseEulerConvention("zyx"), rpy);
}

std::string FormatUrdf(const FrameTransform& t, const ExportSource& source) {
  const Eigen::Vector3d& p = t.parent_from_child.translation();
  const Eigen::Vector3d rpy = UrdfRpy(t.parent_from_child.linear());
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n"
     << "<!-- " << SourceLine(source, true) << "\n"
     << "     " << t.role << ": " << CommentText(t.name + ", " + Meaning(t), true) << ".\n"
     << "     <origin>: xyz in metres, rpy in radians with R = Rz(yaw) Ry(pitch) Rx(roll) (roll about\n"
     << "     the parent's x axis, then pitch about its y, then yaw about its z: fixed axes).\n"
     << "     Paste the <joint> and the child <link> into your robot description. -->\n"
     << "<robot name=\"handeye_" << FileStem(t) << "\">\n"
     << "  <link name=\"" << t.parent << "\"/>\n"
     << "  <link name=\"" << t.child << "\"/>\n"
     << "  <joint name=\"" << t.parent << "_to_" << t.child << "\" type=\"fixed\">\n"
     << "    <parent link=\"" << t.parent << "\"/>\n"
     << "    <child link=\"" << t.child << "\"/>\n"
     << "    <origin xyz=\"" << FormatDouble(p.x()) << " " << FormatDouble(p.y()) << " " << FormatDouble(p.z())
     << "\" rpy=\"" << FormatDouble(rpy.x()) << " " << FormatDouble(rpy.y()) << " " << FormatDouble(rpy.z())
     << "\"/>\n"
     << "  </joint>\n"
     << "</robot>\n";
  return os.str();
}

std::string FormatRos2Launch(const std::vector<FrameTransform>& transforms, const ExportSource& source) {
  std::ostringstream os;
  os << "# ROS 2 launch file (Humble and newer): publishes the calibrated transforms on /tf_static.\n"
     << "#   ros2 launch ./static_transforms.launch.py\n"
     << "# " << SourceLine(source, false) << "\n"
     << "from launch import LaunchDescription\n"
     << "from launch_ros.actions import Node\n\n\n"
     << "def generate_launch_description():\n"
     << "    return LaunchDescription([\n";
  for (const FrameTransform& t : transforms) {
    os << "        # " << t.role << ": " << CommentText(t.name + ", " + Meaning(t), false) << "\n"
       << "        Node(\n"
       << "            package=\"tf2_ros\",\n"
       << "            executable=\"static_transform_publisher\",\n"
       << "            name=\"" << NodeName(t) << "\",\n"
       << "            arguments=[";
    const std::vector<std::string> args = PublisherArguments(t);
    for (std::size_t k = 0; k < args.size(); k += 2) {
      if (k > 0) os << (k % 8 == 0 ? ",\n                       " : ", ");
      os << "\"" << args[k] << "\", \"" << args[k + 1] << "\"";
    }
    os << "],\n"
       << "        ),\n";
  }
  os << "    ])\n";
  return os.str();
}

std::string FormatRos2Commands(const std::vector<FrameTransform>& transforms, const ExportSource& source) {
  std::ostringstream os;
  os << "#!/bin/sh\n"
     << "# The calibrated transforms as `ros2 run tf2_ros static_transform_publisher` command lines\n"
     << "# (new-style flags, ROS 2 Humble and newer); running this script starts one publisher each.\n"
     << "# " << SourceLine(source, false) << "\n";
  for (const FrameTransform& t : transforms) {
    const std::vector<std::string> args = PublisherArguments(t);
    os << "\n# " << t.role << ": " << CommentText(t.name + ", " + Meaning(t), false) << "\n"
       << "ros2 run tf2_ros static_transform_publisher";
    for (const std::string& a : args) os << " " << a;
    os << " &\n"
       << "# Foxy and Galactic take positional arguments, x y z qx qy qz qw frame_id child_frame_id:\n"
       << "#   ros2 run tf2_ros static_transform_publisher";
    for (std::size_t k = 1; k < 14; k += 2) os << " " << args[k];
    os << " " << t.parent << " " << t.child << "\n";
  }
  os << "\nwait\n";
  return os.str();
}

std::string FormatMatrix(const FrameTransform& t, const ExportSource& source) {
  const Eigen::Matrix4d& m = t.parent_from_child.matrix();
  const Eigen::Vector3d p = 1000.0 * t.parent_from_child.translation();
  std::ostringstream os;
  os << "# " << SourceLine(source, false) << "\n"
     << "# " << t.role << ": " << t.name << " = " << t.parent << "_from_" << t.child
     << ", the 4x4 homogeneous transform below (rotation, then translation in metres in the last column).\n"
     << "# It maps coordinates in the '" << t.child << "' frame to the '" << t.parent << "' frame: x_in_"
     << t.parent << " = T * x_in_" << t.child << ";\n"
     << "# Equivalently it is " << CommentText(PoseText(t), false) << ".\n"
     << "# Its inverse maps '" << t.parent << "' coordinates to '" << t.child << "' coordinates.\n"
     << "# Translation in millimetres: " << FormatDouble(p.x()) << " " << FormatDouble(p.y()) << " "
     << FormatDouble(p.z()) << "\n";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) os << (c ? " " : "") << FormatDouble(m(r, c));
    os << "\n";
  }
  return os.str();
}

nlohmann::json ExportJson(const std::vector<FrameTransform>& transforms, const ExportSource& source) {
  nlohmann::json list = nlohmann::json::array();
  for (const FrameTransform& t : transforms) {
    nlohmann::json matrix = nlohmann::json::array();
    for (int r = 0; r < 4; ++r)
      matrix.push_back({t.parent_from_child.matrix()(r, 0), t.parent_from_child.matrix()(r, 1),
                        t.parent_from_child.matrix()(r, 2), t.parent_from_child.matrix()(r, 3)});
    const Eigen::Vector3d& p = t.parent_from_child.translation();
    const Eigen::Quaterniond q = CanonicalQuaternion(t.parent_from_child.linear());
    const Eigen::Vector3d rpy = UrdfRpy(t.parent_from_child.linear());
    list.push_back({{"role", t.role},
                    {"name", t.name},
                    {"parent_frame", t.parent},
                    {"child_frame", t.child},
                    {"meaning", Meaning(t)},
                    {"matrix", matrix},
                    {"translation_m", {p.x(), p.y(), p.z()}},
                    {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
                    {"urdf_rpy_rad", {rpy.x(), rpy.y(), rpy.z()}}});
  }
  return {{"format", "handeye transforms"},
          {"method", source.method},
          {"setup", ToString(source.setup)},
          {"dataset", source.dataset},
          {"tool_version", source.tool_version},
          {"convention", "parent_from_child: x_in_parent = matrix * x_in_child; metres; urdf_rpy_rad: "
                         "R = Rz(yaw) Ry(pitch) Rx(roll)"},
          {"transforms", list}};
}

std::vector<ExportFile> FormatExports(const std::vector<FrameTransform>& transforms,
                                      const std::vector<ExportFormat>& formats, const ExportSource& source) {
  std::vector<ExportFile> files;
  for (ExportFormat f : formats) {
    switch (f) {
      case ExportFormat::kUrdf:
        for (const FrameTransform& t : transforms) files.push_back({FileStem(t) + ".urdf", FormatUrdf(t, source)});
        break;
      case ExportFormat::kRos2:
        files.push_back({"static_transforms.launch.py", FormatRos2Launch(transforms, source)});
        files.push_back({"static_transforms.sh", FormatRos2Commands(transforms, source)});
        break;
      case ExportFormat::kJson:
        files.push_back({"transforms.json", ExportJson(transforms, source).dump(2) + "\n"});
        break;
      case ExportFormat::kMatrix:
        for (const FrameTransform& t : transforms) files.push_back({FileStem(t) + ".txt", FormatMatrix(t, source)});
        break;
    }
  }
  return files;
}

}  // namespace handeye::report
