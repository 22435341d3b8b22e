// The duplicate-key and extra-document check every YAML reader runs: io::CheckYamlText on any
// text returns or throws io::IoError, in time linear in the text (aliases are not expanded).
#include "fuzz_support.h"
#include "handeye/io/yaml_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::Expect([&] { io::CheckYamlText(text, "fuzz.yaml", "1"); });
  return 0;
}
