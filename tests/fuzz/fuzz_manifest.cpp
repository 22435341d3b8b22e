// dataset.yaml (the manifest): io::ReadManifest, and FormatManifest round trip of what it accepts.
#include "fuzz_support.h"
#include "handeye/io/manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "dataset.yaml");
  fuzz::Expect([&] {
    const io::Manifest m = io::ReadManifest(path);
    // Whatever was accepted must be written back in a form the reader accepts again.
    const std::string again = io::FormatManifest(m);
    const std::string path2 = fuzz::WriteInput(reinterpret_cast<const uint8_t*>(again.data()),
                                               again.size(), "dataset2.yaml");
    try {
      io::ReadManifest(path2);
    } catch (const io::IoError& e) {
      fuzz::Fail(e.what());
    }
  });
  return 0;
}
