// Float depth maps and organized XYZ clouds (depth.h): the robust read gives the plane's depth at
// the subpixel point to float rounding, skips 0, NaN and infinity as no data, and reads Z from a
// 3-channel TIFF whose samples are X, Y, Z as other tools write it (a file written byte by byte
// here, not by OpenCV, so the channel order cv::imread returns is pinned).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "handeye/detection/depth.h"
#include "handeye/detection/image.h"
#include "handeye/test/datasets.h"

namespace handeye::detection {
namespace {

constexpr int kW = 40, kH = 30;

// z of the plane 1/z = a + b u + c v (a tilted plane seen by a pinhole camera).
double PlaneZ(double u, double v) { return 1.0 / (2.0 + 0.004 * u - 0.003 * v); }

// Little-endian TIFF, one strip, `channels` float32 samples per pixel, chunky.
void WriteFloatTiff(const std::string& path, const std::vector<float>& values, int channels) {
  std::vector<std::uint8_t> b;
  auto put16 = [&](std::uint16_t v) { b.push_back(v & 255); b.push_back(static_cast<std::uint8_t>(v >> 8)); };
  auto put32 = [&](std::uint32_t v) { for (int i = 0; i < 4; ++i) b.push_back((v >> (8 * i)) & 255); };
  const std::uint16_t entries = 11;
  const std::uint32_t after = 8 + 2 + entries * 12 + 4, bps = after, fmt = after + 6, data = after + 12;
  b.push_back('I');
  b.push_back('I');
  put16(42);
  put32(8);
  put16(entries);
  auto entry = [&](std::uint16_t tag, std::uint16_t type, std::uint32_t count, std::uint32_t value) {
    put16(tag);
    put16(type);
    put32(count);
    put32(value);
  };
  const std::uint32_t c = static_cast<std::uint32_t>(channels);
  entry(256, 3, 1, kW);                                  // width
  entry(257, 3, 1, kH);                                  // height
  entry(258, 3, c, c == 1 ? 32 : bps);                   // bits per sample
  entry(259, 3, 1, 1);                                   // no compression
  entry(262, 3, 1, c == 1 ? 1 : 2);                      // grey or RGB
  entry(273, 4, 1, data);                                // strip offset
  entry(277, 3, 1, c);                                   // samples per pixel
  entry(278, 3, 1, kH);                                  // rows per strip
  entry(279, 4, 1, static_cast<std::uint32_t>(4 * values.size()));
  entry(284, 3, 1, 1);                                   // chunky
  entry(339, 3, c, c == 1 ? 3 : fmt);                    // sample format: IEEE float
  put32(0);
  for (int k = 0; k < 3; ++k) put16(32);
  for (int k = 0; k < 3; ++k) put16(3);
  const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
  b.insert(b.end(), p, p + 4 * values.size());
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// The plane in millimetres with no-data pixels: 0, NaN and infinity near the point read.
std::vector<float> PlaneValues(int channels) {
  std::vector<float> v;
  for (int r = 0; r < kH; ++r) {
    for (int u = 0; u < kW; ++u) {
      float z = static_cast<float>(1000.0 * PlaneZ(u, r));
      if (r == 15 && u == 20) z = 0.0f;
      if (r == 14 && u == 21) z = std::numeric_limits<float>::quiet_NaN();
      if (r == 16 && u == 19) z = std::numeric_limits<float>::infinity();
      const float x = 0.001f * static_cast<float>(u) * z, y = 0.002f * static_cast<float>(r) * z;
      if (channels == 1) v.push_back(z);
      else v.insert(v.end(), {x, y, z});
    }
  }
  return v;
}

// float32 keeps 24 bits: a relative rounding of 6e-8 per value; the plane fit over 46 pixels
// does not make it worse than a few of those.
constexpr double kFloatRelative = 3e-7;

TEST(FloatDepth, DepthMapAndXyzCloudFromTiffGiveThePlaneDepth) {
  const std::string dir = test::ScratchDir("float_depth");
  const Eigen::Vector2d at(20.3, 15.6);
  for (int channels : {1, 3}) {
    SCOPED_TRACE(channels);
    const std::string path = dir + "/depth-" + std::to_string(channels) + ".tif";
    WriteFloatTiff(path, PlaneValues(channels), channels);
    const cv::Mat image = LoadImage(path);
    ASSERT_EQ(image.type(), channels == 1 ? CV_32FC1 : CV_32FC3);
    ASSERT_TRUE(IsDepthImageType(image.type()));
    const DepthReading r = ReadDepthAt(image, 0.001, at);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(r.valid_pixels, 49 - 3);  // 7x7 window without the three no-data pixels
    EXPECT_EQ(r.inliers, r.valid_pixels);
    EXPECT_NEAR(r.z_m, PlaneZ(at.x(), at.y()), kFloatRelative * PlaneZ(at.x(), at.y()));
  }
}

TEST(FloatDepth, NoDataEverywhereAndOtherTypesAreReasons) {
  cv::Mat nan(kH, kW, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const DepthReading r = ReadDepthAt(nan, 1.0, {20, 15});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("zero depth (no measurement)"), std::string::npos) << r.reason;
  for (int type : {CV_8UC1, CV_64FC1, CV_32FC2, CV_16UC3}) {
    EXPECT_FALSE(IsDepthImageType(type));
    const DepthReading bad = ReadDepthAt(cv::Mat(kH, kW, type, cv::Scalar::all(1)), 1.0, {20, 15});
    EXPECT_FALSE(bad.ok);
    EXPECT_NE(bad.reason.find("not 16-bit or 32-bit float"), std::string::npos) << bad.reason;
  }
}

}  // namespace
}  // namespace handeye::detection
