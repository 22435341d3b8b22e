// ViSP camera.xml (vpXmlParserCamera layout): io::ReadVispCameraXml, our own XML reader.
#include <cmath>

#include "fuzz_support.h"
#include "handeye/io/camera_files.h"

namespace {
void CheckCamera(const handeye::CameraIntrinsics& c) {
  for (double v : {c.fx_px, c.fy_px, c.cx_px, c.cy_px})
    if (!std::isfinite(v)) handeye::fuzz::Fail("camera parameter not finite");
  for (double v : c.distortion)
    if (!std::isfinite(v)) handeye::fuzz::Fail("distortion not finite");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "camera.xml");
  fuzz::Expect([&] { CheckCamera(io::ReadVispCameraXml(path)); });
  fuzz::Expect([&] { CheckCamera(io::ReadVispCameraXml(path, "Camera")); });
  return 0;
}
