// Intrinsics calibration on rwhe-kuka1 (27 images, 1928x1208 px, 28x17 corners), against the
// values in its PROVENANCE.md (OpenCV calibrateCamera: RMS 0.076 px, fx = 2057.7, fy = 2058.0,
// cx = 959.6, cy = 610.3). Own executable because it reads 80 MB of PNG.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "handeye/detection/intrinsics.h"
#include "handeye/test/datasets.h"

namespace handeye::detection {
namespace {

TEST(RwheKuka1, IntrinsicsMatchProvenance) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "rwhe-kuka1");
  std::vector<ImageInput> inputs;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".png")
      inputs.push_back({entry.path().stem().string(), entry.path().string()});
  std::sort(inputs.begin(), inputs.end(),
            [](const ImageInput& a, const ImageInput& b) { return a.id < b.id; });
  ASSERT_EQ(inputs.size(), 27u);
  const IntrinsicsResult result = CalibrateIntrinsics(inputs, BoardSpec{28, 17, 0.020});
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_EQ(result.used_ids.size(), 27u);
  EXPECT_TRUE(result.dropped.empty());
  EXPECT_EQ(result.camera.width_px, 1928);
  EXPECT_EQ(result.camera.height_px, 1208);
  EXPECT_NEAR(result.camera.fx_px, 2057.7, 0.005 * 2057.7);
  EXPECT_NEAR(result.camera.fy_px, 2058.0, 0.005 * 2058.0);
  EXPECT_NEAR(result.camera.cx_px, 959.6, 5.0);
  EXPECT_NEAR(result.camera.cy_px, 610.3, 5.0);
  EXPECT_NEAR(result.camera.distortion[0], -0.1185, 0.01);  // k1, the dominant term
  // Measured: 0.111 px with classic + cornerSubPix corners (PROVENANCE: 0.076 px with OpenCV 5.1).
  EXPECT_LT(result.rms_px, 0.2);
  ASSERT_EQ(result.per_image_rms_px.size(), 27u);
  for (const auto& [id, rms] : result.per_image_rms_px) EXPECT_LT(rms, 0.3) << id;
}

}  // namespace
}  // namespace handeye::detection
