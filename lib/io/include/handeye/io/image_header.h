// What an image file says about itself before it is decoded (detection::LoadImage reads images
// through these checks): its size, so that a small file claiming a huge image is refused without
// allocating it, and, for PNG, whether its chunks are whole, so that a truncated or corrupt PNG
// is refused in handeye's words before libpng prints its own ("libpng error: Read Error").
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace handeye::io {

struct ImageHeader {
  std::string format;  // "png", "jpeg", "bmp", "pnm", "tiff"
  long long width = 0, height = 0;
};

// The size from the header of a PNG, JPEG, BMP, PNM (P1-P6) or TIFF; nullopt for another format or
// a header too short or malformed to tell (the decoder then decides).
std::optional<ImageHeader> ReadImageHeader(std::string_view bytes);

// For a file that starts with the PNG signature: every chunk lies within the file with a correct
// CRC, IHDR comes first, at least one IDAT follows, and IEND ends it. False with the reason
// otherwise ("truncated: the IDAT chunk at byte 57 needs 8192 bytes, 1000 are left").
bool CheckPngStructure(std::string_view bytes, std::string* why);

}  // namespace handeye::io
