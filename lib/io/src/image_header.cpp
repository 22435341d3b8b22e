#include "handeye/io/image_header.h"

#include <array>
#include <cctype>
#include <cstdint>

namespace handeye::io {
namespace {

std::uint32_t Be32(std::string_view b, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at])} << 24) | (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 2])} << 8) | std::uint32_t{static_cast<unsigned char>(b[at + 3])};
}
std::uint32_t Le32(std::string_view b, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at + 3])} << 24) | (std::uint32_t{static_cast<unsigned char>(b[at + 2])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 8) | std::uint32_t{static_cast<unsigned char>(b[at])};
}
std::uint32_t Be16(std::string_view b, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at])} << 8) | std::uint32_t{static_cast<unsigned char>(b[at + 1])};
}
std::uint32_t Le16(std::string_view b, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 8) | std::uint32_t{static_cast<unsigned char>(b[at])};
}

constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);

std::uint32_t Crc32(std::string_view data) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : data) c = table[(c ^ static_cast<unsigned char>(ch)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::optional<ImageHeader> Jpeg(std::string_view b) {
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[at]) != 0xFF) return std::nullopt;
    const unsigned marker = static_cast<unsigned char>(b[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
      at += 2;
      continue;
    }
    const std::uint32_t length = Be16(b, at + 2);
    if (length < 2) return std::nullopt;
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (at + 9 > b.size()) return std::nullopt;
      return ImageHeader{"jpeg", Be16(b, at + 7), Be16(b, at + 5)};
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // scan data before any frame header
    at += 2 + length;
  }
  return std::nullopt;
}

std::optional<ImageHeader> Pnm(std::string_view b) {
  std::size_t at = 2;
  long long v[2] = {0, 0};
  for (long long& x : v) {
    while (at < b.size()) {  // blanks and # comments
      if (std::isspace(static_cast<unsigned char>(b[at]))) {
        ++at;
      } else if (b[at] == '#') {
        while (at < b.size() && b[at] != '\n') ++at;
      } else {
        break;
      }
    }
    const std::size_t start = at;
    while (at < b.size() && at - start < 12 && std::isdigit(static_cast<unsigned char>(b[at]))) x = 10 * x + (b[at++] - '0');
    if (at == start || (at < b.size() && std::isdigit(static_cast<unsigned char>(b[at])))) return std::nullopt;
  }
  return ImageHeader{"pnm", v[0], v[1]};
}

std::optional<ImageHeader> Tiff(std::string_view b) {
  const bool le = b[0] == 'I';
  auto u16 = [&](std::size_t at) { return le ? Le16(b, at) : Be16(b, at); };
  auto u32 = [&](std::size_t at) { return le ? Le32(b, at) : Be32(b, at); };
  if (u16(2) != 42) return std::nullopt;  // BigTIFF (43) and anything else: the decoder decides
  const std::uint64_t ifd = u32(4);
  if (ifd + 2 > b.size()) return std::nullopt;
  const std::uint32_t entries = u16(static_cast<std::size_t>(ifd));
  ImageHeader h{"tiff", 0, 0};
  for (std::uint32_t k = 0; k < entries; ++k) {
    const std::uint64_t e = ifd + 2 + 12ull * k;
    if (e + 12 > b.size()) return std::nullopt;
    const std::uint32_t tag = u16(static_cast<std::size_t>(e)), type = u16(static_cast<std::size_t>(e + 2));
    if (tag != 256 && tag != 257) continue;
    const long long value = type == 3 ? u16(static_cast<std::size_t>(e + 8)) : type == 4 ? u32(static_cast<std::size_t>(e + 8)) : -1;
    if (value < 0) return std::nullopt;
    (tag == 256 ? h.width : h.height) = value;
  }
  if (h.width == 0 || h.height == 0) return std::nullopt;
  return h;
}

}  // namespace

std::optional<ImageHeader> ReadImageHeader(std::string_view b) {
  if (b.size() >= 24 && b.substr(0, 8) == kPngSignature && b.substr(12, 4) == "IHDR")
    return ImageHeader{"png", Be32(b, 16), Be32(b, 20)};
  if (b.size() >= 4 && static_cast<unsigned char>(b[0]) == 0xFF && static_cast<unsigned char>(b[1]) == 0xD8) return Jpeg(b);
  if (b.size() >= 26 && b[0] == 'B' && b[1] == 'M') {
    const long long w = static_cast<std::int32_t>(Le32(b, 18)), h = static_cast<std::int32_t>(Le32(b, 22));
    return ImageHeader{"bmp", w < 0 ? -w : w, h < 0 ? -h : h};
  }
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return Pnm(b);
  if (b.size() >= 8 && ((b[0] == 'I' && b[1] == 'I') || (b[0] == 'M' && b[1] == 'M'))) return Tiff(b);
  return std::nullopt;
}

bool CheckPngStructure(std::string_view b, std::string* why) {
  auto fail = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  if (b.size() < 8 || b.substr(0, 8) != kPngSignature) return fail("not a PNG file (no PNG signature)");
  std::size_t at = 8;
  bool idat = false;
  for (int chunk = 0;; ++chunk) {
    if (at == b.size()) return fail("truncated: the file ends after " + std::to_string(at) + " bytes without its IEND chunk");
    if (at + 12 > b.size())
      return fail("truncated: a chunk header at byte " + std::to_string(at) + " is cut off (the file has " +
                  std::to_string(b.size()) + " bytes)");
    const std::uint64_t length = Be32(b, at);
    const std::string type(b.substr(at + 4, 4));
    if (length > 0x7FFFFFFFu) return fail("corrupt: chunk at byte " + std::to_string(at) + " claims " + std::to_string(length) + " bytes");
    if (at + 12 + length > b.size())
      return fail("truncated: the " + type + " chunk at byte " + std::to_string(at) + " needs " + std::to_string(length + 12) +
                  " bytes, " + std::to_string(b.size() - at) + " are left");
    if (Crc32(b.substr(at + 4, 4 + static_cast<std::size_t>(length))) != Be32(b, at + 8 + static_cast<std::size_t>(length)))
      return fail("corrupt: the CRC of the " + type + " chunk at byte " + std::to_string(at) + " does not match its data");
    if (chunk == 0 && type != "IHDR") return fail("corrupt: the first chunk is " + type + ", not IHDR");
    if (type == "IDAT") idat = true;
    at += 12 + static_cast<std::size_t>(length);
    if (type == "IEND") break;
  }
  if (!idat) return fail("corrupt: no IDAT chunk (no pixel data)");
  return true;
}

}  // namespace handeye::io
