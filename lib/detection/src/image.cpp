#include "handeye/detection/image.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <opencv2/imgcodecs.hpp>

#include "handeye/io/error.h"
#include "handeye/io/image_header.h"
#include "handeye/io/input_file.h"

namespace handeye::detection {
namespace {

// What the decoders write to stderr themselves (libpng's "Read Error", libjpeg's "Corrupt JPEG
// data") is caught while an image is decoded, so that it can become part of handeye's message
// instead of appearing beside it. The file descriptor is process-wide: one decode at a time.
class StderrCapture {
 public:
  StderrCapture() {
    std::fflush(stderr);
    sink_ = ::memfd_create("handeye-decoder-messages", MFD_CLOEXEC);
    saved_ = sink_ >= 0 ? ::dup(STDERR_FILENO) : -1;
    if (saved_ >= 0 && ::dup2(sink_, STDERR_FILENO) < 0) {
      ::close(saved_);
      saved_ = -1;
    }
  }
  ~StderrCapture() { Restore(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // Puts stderr back and returns what was written meanwhile (at most 4 KiB).
  std::string Restore() {
    std::string text;
    if (saved_ >= 0) {
      std::fflush(stderr);
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
      saved_ = -1;
      text.resize(4096);
      const ssize_t n = ::pread(sink_, &text[0], text.size(), 0);
      text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    }
    if (sink_ >= 0) ::close(sink_);
    sink_ = -1;
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    for (char& c : text)
      if (c == '\n') c = ';';
    return text;
  }

 private:
  int sink_ = -1, saved_ = -1;
};

std::mutex& DecodeMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

cv::Mat LoadImage(const std::string& path) {
  // Through the input gate: a regular file within the image size limit, recorded as an input.
  const std::string bytes = io::ReadInputFile(path, io::InputKind::kImage);
  if (bytes.empty()) throw io::IoError(path, "", "image file is empty");
  if (const auto header = io::ReadImageHeader(bytes)) {
    if (header->width <= 0 || header->height <= 0 || header->width > kMaxImageSidePx || header->height > kMaxImageSidePx ||
        header->width * header->height > kMaxImagePixels)
      throw io::IoError(path, "", "the " + header->format + " header claims " + std::to_string(header->width) + "x" +
                                      std::to_string(header->height) + " px: more than an image handeye reads (" +
                                      std::to_string(kMaxImagePixels / 1000000) + " Mpx, " + std::to_string(kMaxImageSidePx) +
                                      " px a side) or empty");
    std::string why;
    if (header->format == "png" && !io::CheckPngStructure(bytes, &why))
      throw io::IoError(path, "", "cannot decode image: the PNG file is corrupt or truncated (" + why + ")");
  }
  cv::Mat image;
  std::string decoder_says;
  {
    std::lock_guard<std::mutex> lock(DecodeMutex());
    StderrCapture capture;
    try {
      const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
      image = cv::imdecode(buffer, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    } catch (const cv::Exception& e) {
      decoder_says = capture.Restore();
      throw io::IoError(path, "", std::string("cannot decode image: ") + e.what());
    }
    decoder_says = capture.Restore();
  }
  const std::string said = decoder_says.empty() ? "" : " (the decoder says: " + decoder_says + ")";
  if (image.empty()) throw io::IoError(path, "", "cannot decode image (unknown format, corrupt or truncated)" + said);
  // libjpeg fills a cut-off image with grey and says so: that is no image to measure on.
  if (decoder_says.find("Corrupt JPEG data") != std::string::npos || decoder_says.find("Premature end of JPEG") != std::string::npos)
    throw io::IoError(path, "", "the image is corrupt or truncated" + said);
  return image;
}

}  // namespace handeye::detection
