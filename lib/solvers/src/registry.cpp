#include "handeye/solvers/registry.h"

#include "handeye/solvers/baselines.h"

namespace handeye {
namespace {

constexpr const char* kPoseInput = "robot poses + target poses (cam_from_target: pose_cPo files or "
                                   "chessboard images with intrinsics)";

MethodInfo OpenCv(const char* name, const char* description, OpenCvMethod method,
                  const char* notes = "") {
  return {name, description, kPoseInput, notes, MethodInput::kTargetPoses,
          [method](const std::vector<PoseSample>& s, const SolverOptions& o) {
            return SolveOpenCv(s, method, o);
          },
          nullptr};
}

}  // namespace

const std::vector<MethodInfo>& Methods() {
  static const std::vector<MethodInfo> methods = {
      OpenCv("opencv-tsai", "Tsai-Lenz 1989 (OpenCV 4.6 cv::calibrateHandEye)", OpenCvMethod::kTsai),
      OpenCv("opencv-park", "Park-Martin 1994, Lie-group least squares (OpenCV)", OpenCvMethod::kPark),
      OpenCv("opencv-horaud", "Horaud-Dornaika 1995, quaternion rotation (OpenCV)",
             OpenCvMethod::kHoraud),
      OpenCv("opencv-andreff", "Andreff et al. 1999, linear Kronecker formulation (OpenCV)",
             OpenCvMethod::kAndreff, "weak with few poses: prefer 15 or more"),
      OpenCv("opencv-daniilidis", "Daniilidis 1999, dual quaternions (OpenCV)",
             OpenCvMethod::kDaniilidis),
      {"visp", "ViSP 3.5 vpHandEyeCalibration: Tsai + linear translation, refined by VVS",
       kPoseInput, "uses all n(n-1)/2 pose pairs: slow beyond ~100 samples",
       MethodInput::kTargetPoses, [](const std::vector<PoseSample>& s, const SolverOptions& o) { return SolveVisp(s, o); }},
  };
  return methods;
}

const MethodInfo* FindMethod(const std::string& name) {
  for (const MethodInfo& m : Methods())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace handeye
