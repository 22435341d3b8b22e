// OpenCV camera YAML (cv::FileStorage): io::ReadOpenCvCameraYaml.
#include <cmath>

#include "fuzz_support.h"
#include "handeye/io/camera_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "camera.yaml");
  fuzz::Expect([&] {
    const CameraIntrinsics c = io::ReadOpenCvCameraYaml(path);
    for (double v : {c.fx_px, c.fy_px, c.cx_px, c.cy_px})
      if (!std::isfinite(v)) fuzz::Fail("camera parameter not finite");
  });
  return 0;
}
