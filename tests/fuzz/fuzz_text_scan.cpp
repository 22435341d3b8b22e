// The hand-written scanners (text_scan.h): board sizes, lengths, sample file names and
// dataset.yaml name patterns, on any text up to the fuzzer's length limit. They return, never
// throw, never recurse per character; what they accept must be what they claim.
#include <cmath>
#include <string>

#include "fuzz_support.h"
#include "handeye/io/text_scan.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string text(reinterpret_cast<const char*>(data), size);
  long cols = 0, rows = 0;
  if (io::ScanBoardSize(text, &cols, &rows) && (cols < 0 || rows < 0)) fuzz::Fail("negative board size");
  double v = 0;
  std::string unit;
  if (io::ScanLength(text, {"m", "mm", "cm"}, true, &v, &unit) && (!std::isfinite(v) || (unit != "" && unit != "m" && unit != "mm" && unit != "cm")))
    fuzz::Fail("length");
  std::string id, prefix, frame;
  if (io::MatchNumbered(text, "pose_fPe_", ".yaml", &id) && (id.empty() || id.find_first_not_of("0123456789") != std::string::npos))
    fuzz::Fail("numbered id");
  if (io::MatchAfterPrefix(text, "pose_rPe_", ".yaml", &prefix, &id) && prefix + "pose_rPe_" + id + ".yaml" != text)
    fuzz::Fail("prefixed name");
  io::MatchNumberedWithExtension(text, "image-", {"png", "jpg"}, &id);
  // The first line as a pattern, the rest as a name (names are short: at most 255 bytes).
  const std::size_t nl = text.find('\n');
  if (nl != std::string::npos && text.size() - nl - 1 <= 255) {
    const io::NamePattern pattern(text.substr(0, nl));
    pattern.Match(text.substr(nl + 1), &id, &frame);
  }
  return 0;
}
