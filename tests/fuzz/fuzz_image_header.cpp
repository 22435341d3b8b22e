// Image headers read before decoding (image_header.h): io::ReadImageHeader and
// io::CheckPngStructure on any bytes. Sizes must be non-negative; nothing may read out of bounds.
#include "fuzz_support.h"
#include "handeye/io/image_header.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  if (const auto h = io::ReadImageHeader(bytes); h && (h->width < 0 || h->height < 0)) fuzz::Fail("negative image size");
  std::string why;
  if (!io::CheckPngStructure(bytes, &why) && why.empty()) fuzz::Fail("a refused PNG without a reason");
  return 0;
}
