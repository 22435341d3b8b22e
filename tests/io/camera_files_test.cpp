#include "handeye/io/camera_files.h"

#include <gtest/gtest.h>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpXmlParserCamera.h>

#include <cmath>
#include <filesystem>

#include "handeye/test/datasets.h"
#include "io_test_util.h"

namespace handeye::io {
namespace {

using handeye::test::ScratchDir;
using test::CatchIoError;
using test::MessageNames;
using test::WriteText;

CameraIntrinsics MakeCamera(double k1) {
  CameraIntrinsics c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx_px = 605.146728515625;
  c.fy_px = 604.79150390625;
  c.cx_px = 325.53253173828125;
  c.cy_px = 244.95083618164062;
  c.distortion[0] = k1;
  return c;
}

void ExpectSameCamera(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  EXPECT_EQ(a.width_px, b.width_px);
  EXPECT_EQ(a.height_px, b.height_px);
  EXPECT_EQ(a.fx_px, b.fx_px);
  EXPECT_EQ(a.fy_px, b.fy_px);
  EXPECT_EQ(a.cx_px, b.cx_px);
  EXPECT_EQ(a.cy_px, b.cy_px);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a.distortion[i], b.distortion[i]) << "term " << i;
}

TEST(CameraXml, ReadsTheVispTutorialCamera) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const CameraIntrinsics c = ReadVispCameraXml(dir + "/camera.xml");
  ExpectSameCamera(c, MakeCamera(0.0));
  EXPECT_FALSE(std::signbit(c.distortion[0]));  // "-0" in the file is plain zero for us
}

TEST(CameraXml, VispReadsWhatWeWrite) {
  const std::string dir = ScratchDir("camera_xml_ours_to_visp");
  const CameraIntrinsics c = MakeCamera(-0.0421);
  WriteVispCameraXml(dir + "/camera.xml", c, "D435");
  vpXmlParserCamera parser;
  vpCameraParameters cam;
  ASSERT_EQ(parser.parse(cam, dir + "/camera.xml", "D435",
                         vpCameraParameters::perspectiveProjWithDistortion, 640, 480),
            vpXmlParserCamera::SEQUENCE_OK);
  EXPECT_EQ(cam.get_px(), c.fx_px);
  EXPECT_EQ(cam.get_py(), c.fy_px);
  EXPECT_EQ(cam.get_u0(), c.cx_px);
  EXPECT_EQ(cam.get_v0(), c.cy_px);
  EXPECT_EQ(cam.get_kud(), c.distortion[0]);
  // kdu is the inverse model: undistorting a distorted edge point comes back within 0.05 px.
  const double x_u = 0.5, y_u = 0.4, r2 = x_u * x_u + y_u * y_u;
  const double x_d = x_u * (1 + cam.get_kud() * r2), y_d = y_u * (1 + cam.get_kud() * r2);
  const double rd2 = x_d * x_d + y_d * y_d;
  EXPECT_NEAR(x_d * (1 + cam.get_kdu() * rd2) * c.fx_px, x_u * c.fx_px, 0.05);
  EXPECT_EQ(ReadVispCameraXml(dir + "/camera.xml", "D435").distortion[0], c.distortion[0]);
}

TEST(CameraXml, WeReadWhatVispWrites) {
  const std::string dir = ScratchDir("camera_xml_visp_to_ours");
  vpCameraParameters cam;
  cam.initPersProjWithDistortion(612.25, 611.5, 321.125, 239.75, -0.0625, 0.0640625);
  vpXmlParserCamera parser;
  ASSERT_EQ(parser.save(cam, dir + "/camera.xml", "Realsense", 640, 480), vpXmlParserCamera::SEQUENCE_OK);
  vpCameraParameters plain;
  plain.initPersProjWithoutDistortion(100.5, 101.5, 50.25, 40.75);
  ASSERT_EQ(parser.save(plain, dir + "/camera.xml", "Plain", 100, 80), vpXmlParserCamera::SEQUENCE_OK);

  const CameraIntrinsics c = ReadVispCameraXml(dir + "/camera.xml", "Realsense");
  EXPECT_EQ(c.fx_px, 612.25);
  EXPECT_EQ(c.fy_px, 611.5);
  EXPECT_EQ(c.cx_px, 321.125);
  EXPECT_EQ(c.cy_px, 239.75);
  EXPECT_EQ(c.distortion[0], -0.0625);
  EXPECT_EQ(c.width_px, 640);
  const CameraIntrinsics p = ReadVispCameraXml(dir + "/camera.xml", "Plain");
  EXPECT_EQ(p.fx_px, 100.5);
  EXPECT_EQ(p.distortion[0], 0.0);
  EXPECT_EQ(p.height_px, 80);
}

TEST(CameraXml, OurFormatReadsBackExactly) {
  const CameraIntrinsics c = MakeCamera(0.1234567890123);
  const std::string dir = ScratchDir("camera_xml_self");
  WriteVispCameraXml(dir + "/camera.xml", c);
  ExpectSameCamera(ReadVispCameraXml(dir + "/camera.xml"), c);
}

TEST(CameraXml, RefusesTermsItCannotHold) {
  CameraIntrinsics c = MakeCamera(-0.1);
  c.distortion[1] = 0.17;
  const IoError e = CatchIoError([&] { FormatVispCameraXml(c); });
  EXPECT_NE(std::string(e.what()).find("OpenCV YAML"), std::string::npos) << e.what();
  const std::string dir = ScratchDir("camera_xml_refuse");
  const IoError w = CatchIoError([&] { WriteVispCameraXml(dir + "/camera.xml", c); });
  EXPECT_TRUE(MessageNames(w, "camera.xml", "", "k2=0.17"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/camera.xml"));
}

TEST(CameraXml, MalformedXmlGivesLine) {
  const std::string dir = ScratchDir("camera_xml_malformed");
  WriteText(dir + "/camera.xml", "<?xml version=\"1.0\"?>\n<root>\n  <camera>\n    <name>Camera</nam>\n");
  const IoError e = CatchIoError([&] { ReadVispCameraXml(dir + "/camera.xml"); });
  EXPECT_TRUE(MessageNames(e, "camera.xml", "", "malformed XML at line 4"));
}

TEST(CameraXml, MissingParameterIsNamed) {
  const std::string dir = ScratchDir("camera_xml_missing_px");
  WriteText(dir + "/camera.xml",
            "<root><camera><name>Camera</name><model><type>perspectiveProjWithoutDistortion</type>"
            "<py>1</py><u0>2</u0><v0>3</v0></model></camera></root>\n");
  const IoError e = CatchIoError([&] { ReadVispCameraXml(dir + "/camera.xml"); });
  EXPECT_TRUE(MessageNames(e, "camera.xml", "", "has no <px>"));
}

TEST(CameraXml, NonNumericParameterIsNamed) {
  const std::string dir = ScratchDir("camera_xml_text_px");
  WriteText(dir + "/camera.xml",
            "<root><camera><name>Camera</name><model><type>perspectiveProjWithoutDistortion</type>"
            "<px>six</px><py>1</py><u0>2</u0><v0>3</v0></model></camera></root>\n");
  const IoError e = CatchIoError([&] { ReadVispCameraXml(dir + "/camera.xml"); });
  EXPECT_TRUE(MessageNames(e, "camera.xml", "", "<px> at line 1 is not a number: 'six'"));
}

TEST(CameraXml, UnknownCameraNameListsTheNames) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const IoError e = CatchIoError([&] { ReadVispCameraXml(dir + "/camera.xml", "D405"); });
  EXPECT_TRUE(MessageNames(e, "camera.xml", "", "no camera named 'D405' (found 'Camera')"));
}

TEST(CameraXml, UnsupportedModelIsNamed) {
  const std::string dir = ScratchDir("camera_xml_kb");
  WriteText(dir + "/camera.xml",
            "<root><camera><name>Camera</name><model><type>ProjWithKannalaBrandtDistortion</type>"
            "<px>1</px></model></camera></root>\n");
  const IoError e = CatchIoError([&] { ReadVispCameraXml(dir + "/camera.xml"); });
  EXPECT_TRUE(MessageNames(e, "camera.xml", "", "'ProjWithKannalaBrandtDistortion'"));
}

TEST(OpenCvYaml, RoundTripsTheFullModel) {
  CameraIntrinsics c = MakeCamera(-0.1185);
  c.width_px = 1928;
  c.height_px = 1208;
  c.distortion = {-0.1185, 0.1766, 0.00024, 0.00005, -0.0878};
  const std::string dir = ScratchDir("opencv_yaml_roundtrip");
  WriteOpenCvCameraYaml(dir + "/intrinsics.yaml", c);
  ExpectSameCamera(ReadOpenCvCameraYaml(dir + "/intrinsics.yaml"), c);
  ExpectSameCamera(ReadCameraFile(dir + "/intrinsics.yaml"), c);
}

TEST(OpenCvYaml, ReadsTheCalibrationSampleLayout) {
  // What OpenCV's samples/cpp/calibration.cpp writes (extra keys are ignored, 1x5 row vector).
  const std::string dir = ScratchDir("opencv_yaml_sample");
  WriteText(dir + "/out_camera_data.yml",
            "%YAML:1.0\n---\ncalibration_time: \"x\"\nimage_width: 640\nimage_height: 480\n"
            "board_width: 9\nboard_height: 6\nsquare_size: 2.6e-02\nflags: 0\n"
            "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
            "   data: [ 600., 0., 320., 0., 601., 240., 0., 0., 1. ]\n"
            "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
            "   data: [ -0.1, 0.01, 0., 0., 0. ]\navg_reprojection_error: 0.2\n");
  const CameraIntrinsics c = ReadOpenCvCameraYaml(dir + "/out_camera_data.yml");
  EXPECT_EQ(c.fx_px, 600.0);
  EXPECT_EQ(c.fy_px, 601.0);
  EXPECT_EQ(c.cx_px, 320.0);
  EXPECT_EQ(c.cy_px, 240.0);
  EXPECT_EQ(c.distortion[0], -0.1);
  EXPECT_EQ(c.distortion[1], 0.01);
  EXPECT_EQ(c.width_px, 640);
}

TEST(OpenCvYaml, ReadsTheRosCameraInfoLayout) {
  // What ROS camera_calibration writes: no %YAML line, no !!opencv-matrix tag, no 'dt', other keys.
  const std::string dir = ScratchDir("opencv_yaml_ros");
  const std::string head =
      "image_width: 1280\nimage_height: 720\ncamera_name: d405\n"
      "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [650.5, 0, 640.25, 0, 651, 360.5, 0, 0, 1]\n";
  const std::string rest =
      "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [-0.05, 0.02, 0.001, -0.002, 0]\n"
      "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n";
  WriteText(dir + "/plumb_bob.yaml", head + "distortion_model: plumb_bob\n" + rest);
  const CameraIntrinsics c = ReadOpenCvCameraYaml(dir + "/plumb_bob.yaml");
  EXPECT_EQ(c.fx_px, 650.5);
  EXPECT_EQ(c.fy_px, 651.0);
  EXPECT_EQ(c.cx_px, 640.25);
  EXPECT_EQ(c.cy_px, 360.5);
  EXPECT_EQ(c.distortion[0], -0.05);
  EXPECT_EQ(c.distortion[3], -0.002);
  EXPECT_EQ(c.height_px, 720);
  // The fisheye model's 4 coefficients are not k1 k2 p1 p2: refused, not misread.
  WriteText(dir + "/equidistant.yaml", head + "distortion_model: equidistant\n" + rest);
  const IoError e = CatchIoError([&] { ReadOpenCvCameraYaml(dir + "/equidistant.yaml"); });
  EXPECT_TRUE(MessageNames(e, "equidistant.yaml", "", "'equidistant' is not supported"));
}

TEST(OpenCvYaml, MisspeltDistortionKeyIsNotSilentlyNoDistortion) {
  const std::string dir = ScratchDir("opencv_yaml_misspelt");
  WriteText(dir + "/intrinsics.yaml",
            "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
            "   data: [ 600., 0., 320., 0., 601., 240., 0., 0., 1. ]\n"
            "distortion_coeficients: [ -0.1, 0.01, 0., 0., 0. ]\n");
  const IoError e = CatchIoError([&] { ReadOpenCvCameraYaml(dir + "/intrinsics.yaml"); });
  EXPECT_TRUE(MessageNames(e, "intrinsics.yaml", "",
                           "unknown key 'distortion_coeficients' (did you mean 'distortion_coefficients'?)"));
}

TEST(OpenCvYaml, MissingCameraMatrixIsNamed) {
  const std::string dir = ScratchDir("opencv_yaml_missing_k");
  WriteText(dir + "/intrinsics.yaml", "%YAML:1.0\n---\nimage_width: 640\n");
  const IoError e = CatchIoError([&] { ReadOpenCvCameraYaml(dir + "/intrinsics.yaml"); });
  EXPECT_TRUE(MessageNames(e, "intrinsics.yaml", "", "no 'camera_matrix'"));
}

TEST(OpenCvYaml, MalformedYamlIsAnIoError) {
  const std::string dir = ScratchDir("opencv_yaml_malformed");
  WriteText(dir + "/intrinsics.yaml", "%YAML:1.0\n---\ncamera_matrix: [1, 2\n");
  const IoError e = CatchIoError([&] { ReadOpenCvCameraYaml(dir + "/intrinsics.yaml"); });
  EXPECT_TRUE(MessageNames(e, "intrinsics.yaml", "", ""));
}

}  // namespace
}  // namespace handeye::io
