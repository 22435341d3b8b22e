// Image loading for the detection layer.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace handeye::detection {

// Largest image LoadImage decodes: 100 Mpx and 100 000 px a side (a 50 Mpx machine-vision
// camera is 8192 x 6144), checked from the file's header before decoding.
constexpr long long kMaxImagePixels = 100'000'000;
constexpr long long kMaxImageSidePx = 100'000;

// Loads an image with its own depth and colour (8/16 bit, gray or colour; alpha is dropped).
// The bytes are read through the input gate (io/input_file.h: a regular file within the image
// limit), its header checked (io/image_header.h: size, and a PNG's chunks whole), then decoded
// from memory with whatever the decoder prints to stderr caught and put into the message. Throws
// io::IoError (a std::runtime_error) naming the file when it is missing, not a regular file, too
// large, empty, claims too many pixels, is truncated or corrupt, or cannot be decoded.
cv::Mat LoadImage(const std::string& path);

}  // namespace handeye::detection
