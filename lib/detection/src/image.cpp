#include "handeye/detection/image.h"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace handeye::detection {

cv::Mat LoadImage(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error("image file not found: " + path);
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error("not a regular file: " + path);
  if (fs::file_size(path, ec) == 0) throw std::runtime_error("image file is empty: " + path);
  if (!std::ifstream(path, std::ios::binary).good())
    throw std::runtime_error("image file cannot be opened: " + path);
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot decode image " + path + ": " + e.what());
  }
  if (image.empty())
    throw std::runtime_error("cannot decode image (unknown format, corrupt or truncated): " + path);
  return image;
}

}  // namespace handeye::detection
