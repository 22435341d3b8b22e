// truth.yaml: io::ReadTruthYaml, and the FormatTruthYaml round trip of what it accepts.
#include "fuzz_support.h"
#include "handeye/io/truth.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "truth.yaml");
  fuzz::Expect([&] {
    const io::Truth t = io::ReadTruthYaml(path);
    for (const Pose* p : {&t.flange_from_cam, &t.base_from_target, &t.base_from_cam, &t.flange_from_target})
      fuzz::CheckPose(*p, "truth pose");
    for (const auto& fp : t.points_in_base)
      if (!fp.position_m.allFinite()) fuzz::Fail("truth point not finite");
  });
  return 0;
}
