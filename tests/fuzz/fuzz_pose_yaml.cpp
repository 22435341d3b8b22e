// vpPoseVector YAML (pose_fPe_<i>.yaml, pose_cPo_<i>.yaml): io::ReadVispPoseYaml.
#include "fuzz_support.h"
#include "handeye/io/pose_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "pose_fPe_1.yaml");
  fuzz::Expect([&] { fuzz::CheckPose(io::ReadVispPoseYaml(path, "1"), "pose"); });
  return 0;
}
