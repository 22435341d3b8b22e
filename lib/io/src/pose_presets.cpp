#include "handeye/io/pose_presets.h"

#include <algorithm>
#include <cctype>

namespace handeye::io {
namespace {

PoseReading Euler(const char* axes, bool intrinsic, double scale, bool deg) {
  PoseReading r;
  r.format = RotationFormat::kEuler;
  r.euler = *ParseEulerSequence(axes, intrinsic);
  r.angles_deg = deg;
  r.translation_scale_to_m = scale;
  return r;
}

PoseReading Quaternion(QuaternionOrder order, double scale) {
  PoseReading r;
  r.format = RotationFormat::kQuaternion;
  r.quaternion_order = order;
  r.translation_scale_to_m = scale;
  return r;
}

std::vector<PosePreset> Make() {
  const char* kBasler = "Basler/Roboception rc_visard and rc_cube manual, \"Pose formats\": ";
  std::vector<PosePreset> p;
  p.push_back({"kuka", "KUKA KRL (E6POS, FRAME)", Euler("ZYX", true, 1e-3, true), "X Y Z A B C",
               "R = Rz(A) Ry(B) Rx(C): A about z, B about the new y, C about the newest x (intrinsic z-y'-x''), mm and deg",
               std::string(kBasler) + "\"KUKA XYZ-ABC format\""});
  p.push_back({"abb", "ABB RAPID (robtarget, pose)", Quaternion(QuaternionOrder::kWxyz, 1e-3), "x y z q1 q2 q3 q4",
               "unit quaternion with q1 = w (scalar first), mm",
               std::string(kBasler) + "\"ABB pose format\" (q = (x y z w) = (q2 q3 q4 q1))"});
  p.push_back({"fanuc", "FANUC (XYZWPR position)", Euler("xyz", false, 1e-3, true), "X Y Z W P R",
               "R = Rz(R) Ry(P) Rx(W): W about x, P about y, R about z, fixed axes, mm and deg",
               std::string(kBasler) + "\"FANUC XYZ-WPR format\""});
  p.push_back({"yaskawa", "Yaskawa / Motoman (and Omron TM)", Euler("xyz", false, 1e-3, true), "X Y Z Rx Ry Rz",
               "R = Rz(Rz) Ry(Ry) Rx(Rx), fixed axes, mm and deg",
               std::string(kBasler) + "\"Yaskawa pose format\""});
  p.push_back({"doosan", "Doosan (DRL posx)", Euler("ZYZ", true, 1e-3, true), "X Y Z A B C",
               "R = Rz(A) Ry(B) Rz(C): Z-Y-Z Euler angles, mm and deg",
               "Doosan DRL posx (x, y, z, A, B, C) with ZYZ Euler angles, as collected in "
               "docs.vathos.net \"robots/rotations\""});
  PoseReading ur;
  ur.format = RotationFormat::kRotationVector;
  p.push_back({"ur", "Universal Robots (URScript pose p[x, y, z, rx, ry, rz], RTDE actual_TCP_pose)", ur,
               "x y z rx ry rz", "rotation vector (axis * angle, rad), m",
               "URScript manual (pose data type: metres and a rotation vector in radians); the teach pendant "
               "shows mm; " + std::string(kBasler) + "\"Universal Robots pose format\""});
  PoseReading franka;
  franka.format = RotationFormat::kMatrix;
  franka.matrix_order = MatrixOrder::kColumnMajor;
  p.push_back({"franka", "Franka Emika (libfranka RobotState::O_T_EE)", franka, "16 values of O_T_EE",
               "4x4 homogeneous matrix, column-major (element (i, j) at j * 4 + i), m",
               "libfranka robot_state.h: \"O_T_EE: measured end effector pose in base frame. Pose is represented "
               "as a 4x4 matrix in column-major format\""});
  p.push_back({"ros", "ROS tf / geometry_msgs Pose (x y z qx qy qz qw)", Quaternion(QuaternionOrder::kXyzw, 1.0),
               "x y z qx qy qz qw", "unit quaternion, scalar last, m",
               "ROS REP 103 (SI units: metres) and geometry_msgs/Quaternion (x, y, z, w)"});
  p.push_back({"kawasaki", "Kawasaki AS (XYZOAT)", Euler("ZYZ", true, 1e-3, true), "X Y Z O A T",
               "R = Rz(O) Ry(A) Rz(T): O about z, A about the new y, T about the new z, mm and deg",
               std::string(kBasler) + "\"Kawasaki XYZ-OAT format\""});
  return p;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

const std::vector<PosePreset>& PosePresets() {
  static const std::vector<PosePreset> presets = Make();
  return presets;
}

const PosePreset* FindPosePreset(const std::string& name_in) {
  std::string name = Lower(name_in);
  if (name == "motoman") name = "yaskawa";
  if (name == "ros-tf" || name == "tf") name = "ros";
  if (name == "universal-robots") name = "ur";
  for (const PosePreset& p : PosePresets())
    if (p.name == name) return &p;
  return nullptr;
}

std::string PosePresetNames() {
  std::string s;
  for (const PosePreset& p : PosePresets()) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}

}  // namespace handeye::io
