// RWHE-Calib RobotPosesVec.txt (16 numbers per row): io::ReadRwheRobotPoses, in m and in mm.
#include "fuzz_support.h"
#include "handeye/io/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "RobotPosesVec.txt");
  for (double scale : {1.0, 1e-3}) {
    fuzz::Expect([&] {
      for (const Pose& p : io::ReadRwheRobotPoses(path, scale)) fuzz::CheckPose(p, "rwhe pose");
    });
  }
  return 0;
}
