// result.json read back (report::ParseResultJson, used by `handeye evaluate`), both setups.
#include "fuzz_support.h"
#include "handeye/report/result_read.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    fuzz::Expect([&] {
      const report::ResultRecord r = report::ParseResultJson(text, "result.json", setup, "m");
      fuzz::CheckPose(r.camera_mount, "result mount");
    });
  }
  return 0;
}
