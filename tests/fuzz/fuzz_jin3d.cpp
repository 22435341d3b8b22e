// jin3d layout: pointUndistort/<k>_undistort.txt (io::ReadJin3dPointFile) and robot/tcp.txt
// (io::ReadEulerPoseRows, zyx, mm).
#include "fuzz_support.h"
#include "handeye/io/points.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "1_undistort.txt");
  fuzz::Expect([&] {
    for (const io::PointRecord& p : io::ReadJin3dPointFile(path, "1"))
      if (!p.p_in_cam_m.allFinite()) fuzz::Fail("jin3d point not finite");
  });
  fuzz::Expect([&] {
    for (const Pose& p : io::ReadEulerPoseRows(path, *ParseEulerConvention("zyx"), 1e-3))
      fuzz::CheckPose(p, "tcp.txt pose");
  });
  return 0;
}
