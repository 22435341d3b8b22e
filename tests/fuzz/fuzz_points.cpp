// handeye's own point and flange files: points_<i>.txt (io::ReadPointsTxt, m and mm), the
// flange-pose text file of `handeye tcp` (io::ReadFlangePoses) and tcp.yaml (io::ReadTcpYaml).
#include "fuzz_support.h"
#include "handeye/io/points.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "points_1.txt");
  fuzz::Expect([&] {
    for (const io::PointRecord& p : io::ReadPointsTxt(path, "1"))
      if (!p.p_in_cam_m.allFinite()) fuzz::Fail("point not finite");
  });
  fuzz::Expect([&] {
    for (const io::PointRecord& p : io::ReadPointsTxt(path, "1", 1e-3, "mm"))
      if (!p.p_in_cam_m.allFinite()) fuzz::Fail("point not finite");
  });
  fuzz::Expect([&] {
    for (const io::FlangePose& f : io::ReadFlangePoses(path)) fuzz::CheckPose(f.base_from_flange, "flange pose");
  });
  fuzz::Expect([&] {
    const io::TcpFile t = io::ReadTcpYaml(path);
    if (!t.p_in_flange_m.allFinite() || !t.p_in_base_m.allFinite()) fuzz::Fail("tcp not finite");
  });
  return 0;
}
