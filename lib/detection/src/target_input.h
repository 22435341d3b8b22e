// The checks every target detector makes before it looks at the image (internal to
// lib/detection): the target is of the detector's kind and valid, the image is not empty and
// has a supported channel count.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "handeye/detection/chessboard.h"
#include "handeye/geometry/target_spec.h"

namespace handeye::detection {

// The image as 8-bit grey, or an empty Mat with *reason set: "not <kind>: <type>" when
// `right_kind` is false, "invalid target: ...", "empty image", "unsupported image with N
// channels".
inline cv::Mat CheckedGray(const cv::Mat& image, const TargetSpec& target, bool right_kind, const char* kind,
                           std::string* reason) {
  std::string why;
  if (!right_kind) {
    *reason = std::string("not ") + kind + ": " + ToString(target.type);
    return {};
  }
  if (!target.IsValid(&why)) {
    *reason = "invalid target: " + why;
    return {};
  }
  if (image.empty()) {
    *reason = "empty image";
    return {};
  }
  cv::Mat gray = ToGray8(image);
  if (gray.empty()) *reason = "unsupported image with " + std::to_string(image.channels()) + " channels";
  return gray;
}

}  // namespace handeye::detection
