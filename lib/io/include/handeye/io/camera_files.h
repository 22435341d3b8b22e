// Camera intrinsics files.
//
// ViSP camera.xml (vpXmlParserCamera): models perspectiveProjWithDistortion (px, py, u0, v0, kud,
// kdu) and perspectiveProjWithoutDistortion (px, py, u0, v0). ViSP's kud maps undistorted to
// distorted normalised coordinates, u = u0 + px * x * (1 + kud * r^2): that is OpenCV's k1 with
// fx = px, fy = py, cx = u0, cy = v0 and k2 = p1 = p2 = k3 = 0. kdu (the inverse direction) is not
// needed by handeye and is ignored on read.
//
// OpenCV YAML (cv::FileStorage, the names of OpenCV's calibration.cpp sample): camera_matrix (3x3),
// distortion_coefficients (4, 5 or more; terms beyond k3 must be zero), image_width, image_height.
// It carries the full 5-term model; camera.xml can only carry k1.
#pragma once

#include <string>

#include "handeye/geometry/camera.h"

namespace handeye::io {

// Reads the camera named `camera_name` (the first <camera> when empty). When a camera has both
// models, the one with distortion wins. IoError for a missing file, malformed XML, no such camera,
// an unsupported model (e.g. Kannala-Brandt), missing or non-numeric parameters.
CameraIntrinsics ReadVispCameraXml(const std::string& path, const std::string& camera_name = "");

// Writes the vpXmlParserCamera::save layout: perspectiveProjWithDistortion when k1 != 0 (kdu is the
// least-squares inverse of kud over the image), perspectiveProjWithoutDistortion otherwise. Throws
// IoError when k2, p1, p2 or k3 is non-zero: camera.xml would lose them; use the OpenCV YAML.
std::string FormatVispCameraXml(const CameraIntrinsics& camera,
                                const std::string& camera_name = "Camera");
void WriteVispCameraXml(const std::string& path, const CameraIntrinsics& camera,
                        const std::string& camera_name = "Camera");  // atomic

CameraIntrinsics ReadOpenCvCameraYaml(const std::string& path);
std::string FormatOpenCvCameraYaml(const CameraIntrinsics& camera);
void WriteOpenCvCameraYaml(const std::string& path, const CameraIntrinsics& camera);  // atomic

// Dispatches on the extension: .xml -> ReadVispCameraXml, .yaml/.yml -> ReadOpenCvCameraYaml.
CameraIntrinsics ReadCameraFile(const std::string& path);

}  // namespace handeye::io
