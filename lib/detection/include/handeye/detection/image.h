// Image loading for the detection layer.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace handeye::detection {

// Loads an image with its own depth and colour (8/16 bit, gray or colour; alpha is dropped).
// Throws std::runtime_error naming the file when it is missing, unreadable, empty or truncated.
cv::Mat LoadImage(const std::string& path);

}  // namespace handeye::detection
