// Every target type through the command line: handeye simulate --images --target renders it,
// handeye detect and calibrate read it from dataset.yaml (or --target), detections.json records the
// point ids per image, and bad target descriptions are usage errors (docs/DETECTION.md, CLI.md).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <opencv2/imgcodecs.hpp>

#include "cli_helpers.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

nlohmann::json Result(const std::string& out, const std::string& method) {
  return test::ReadJson(out + "/" + method + "/result.json");
}

void ExpectNearTruth(const std::string& out, const std::string& method, double deg, double m) {
  SCOPED_TRACE(method);
  const nlohmann::json j = Result(out, method);
  ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
  EXPECT_LT(j.at("error_vs_truth").at("rotation_deg").get<double>(), deg);
  EXPECT_LT(j.at("error_vs_truth").at("translation_m").get<double>(), m);
}

TEST(TargetsCli, AsymmetricCircleGridFromImagesToCalibration) {
  const std::string root = test::ScratchDir("targets_circles_asym");
  const test::CliRun sim = RunCli({"simulate", "--images", "--target", "circles-asym:4x11:0.02", "--samples", "8",
                                   "--seed", "3", "--image-noise-dn", "2", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_NE(test::ReadText(root + "/sim/dataset.yaml").find("type: circles-asym"), std::string::npos);
  const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs", "--annotate"});
  ASSERT_EQ(det.code, 0) << det.err;
  EXPECT_NE(det.out.find("8 of 8 images give a target pose"), std::string::npos) << det.out;
  const nlohmann::json d = test::ReadJson(root + "/obs/detections.json");
  EXPECT_EQ(d.at("target").get<std::string>(), "circles-asym:4x11:0.02");
  for (const auto& s : d.at("samples")) {
    ASSERT_TRUE(s.at("usable").get<bool>()) << s;
    ASSERT_EQ(s.at("point_ids").size(), 44u);
    EXPECT_EQ(s.at("point_ids").back().get<int>(), 43);
  }
  EXPECT_NE(test::ReadText(root + "/obs/corners_1.txt").find("\n43 "), std::string::npos);
  // Straight from the images (the target from dataset.yaml), and from detect's output.
  const test::CliRun cal = RunCli({"calibrate", "--dataset", root + "/sim", "--method", "opencv-park,closed-loop,reprojection",
                                   "--out", root + "/res"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  EXPECT_NE(cal.out.find("target: circles-asym:4x11:0.02 (dataset.yaml)"), std::string::npos) << cal.out;
  const nlohmann::json images = test::ReadJson(root + "/res/detections.json");
  EXPECT_EQ(images.at("images").size(), 8u);
  EXPECT_EQ(images.at("images").at(0).at("point_ids").size(), 44u);
  // The PnP residuals of these views are 0.008-0.010 px RMS (detections.json). Recorded run (seed
  // 3): park 0.0079 deg / 0.13 mm, closed-loop and reprojection 0.0024 deg / 0.10 mm; the bounds
  // keep about 3x (the chessboard's CLI test: 0.05 deg / 0.5 mm at 0.03 px).
  for (const char* m : {"opencv-park", "closed-loop", "reprojection"}) ExpectNearTruth(root + "/res", m, 0.025, 4e-4);
  const test::CliRun cal2 = RunCli({"calibrate", "--dataset", root + "/obs", "--method", "opencv-park", "--out", root + "/res2"});
  ASSERT_EQ(cal2.code, 0) << cal2.err;
  ExpectNearTruth(root + "/res2", "opencv-park", 0.025, 4e-4);
}

TEST(TargetsCli, SymmetricLightOnDarkGridWithDepthResolvesTheHalfTurn) {
  // A symmetric grid looks the same turned by 180 degrees: detect keeps, per view, the order that
  // matches the robot motion; the depth frames give every circle centre as a fixed point.
  const std::string root = test::ScratchDir("targets_circles_sym");
  const test::CliRun sim = RunCli({"simulate", "--images", "--target", "circles:7x5:0.03:light-on-dark", "--samples", "8",
                                   "--seed", "4", "--depth-frames", "2", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs"});
  ASSERT_EQ(det.code, 0) << det.err;
  EXPECT_NE(det.out.find("is symmetric under a 180-degree turn"), std::string::npos) << det.out;
  EXPECT_NE(det.out.find("8 of 8 images give a target pose, 8 give fixed points from depth"), std::string::npos) << det.out;
  const test::CliRun cal = RunCli({"calibrate", "--dataset", root + "/obs", "--method", "opencv-park,closed-loop", "--out",
                                   root + "/res"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  // Recorded run (seed 4): park 0.0051 deg / 0.17 mm from the PnP poses; closed-loop 0.0082 deg /
  // 0.15 mm from the depth points (2.5 mm at 0.5 m per pixel, 2 frames, 35 centres in 8 views).
  // Bounds about 3x.
  ExpectNearTruth(root + "/res", "opencv-park", 0.02, 5e-4);
  ExpectNearTruth(root + "/res", "closed-loop", 0.025, 5e-4);
}

// Within `k` of the method's own 1-sigma (result.json "uncertainty").
void ExpectWithinOwnSigma(const std::string& out, const std::string& method, double k) {
  SCOPED_TRACE(method);
  const nlohmann::json r = Result(out, method);
  ASSERT_TRUE(r.at("usable").get<bool>()) << r.at("message");
  const nlohmann::json& u = r.at("uncertainty");
  ASSERT_TRUE(u.at("available").get<bool>());
  EXPECT_LT(r.at("error_vs_truth").at("rotation_deg").get<double>(), k * u.at("rotation_sigma_deg").get<double>());
  EXPECT_LT(1e3 * r.at("error_vs_truth").at("translation_m").get<double>(), k * u.at("translation_sigma_mm").get<double>());
}

// ChArUco boards and AprilTag grids: rendered, detected with their ids, calibrated by the pose
// method (bounds about 3x the recorded run's errors, as for the circle grid above) and the corner
// method (within 4 of its own 1-sigma, which it derives from the residuals).
void MarkerTargetRoundTrip(const std::string& name, const std::string& target, std::size_t points, double park_deg,
                           double park_m) {
  const std::string root = test::ScratchDir(name);
  const test::CliRun sim = RunCli({"simulate", "--images", "--target", target, "--samples", "8", "--seed", "6",
                                   "--image-noise-dn", "2", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs"});
  ASSERT_EQ(det.code, 0) << det.err;
  EXPECT_NE(det.out.find("8 of 8 images give a target pose"), std::string::npos) << det.out;
  const nlohmann::json d = test::ReadJson(root + "/obs/detections.json");
  EXPECT_EQ(d.at("target").get<std::string>(), target);
  for (const auto& s : d.at("samples")) {
    ASSERT_TRUE(s.at("usable").get<bool>()) << s;
    ASSERT_GE(s.at("point_ids").size(), 6u);
    ASSERT_LE(s.at("point_ids").size(), points);
    EXPECT_LT(s.at("point_ids").back().get<std::size_t>(), points);
  }
  const test::CliRun cal = RunCli({"calibrate", "--dataset", root + "/sim", "--method", "opencv-park,reprojection", "--out",
                                   root + "/res"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  EXPECT_NE(cal.out.find("target: " + target + " (dataset.yaml)"), std::string::npos) << cal.out;
  ExpectNearTruth(root + "/res", "opencv-park", park_deg, park_m);
  ExpectWithinOwnSigma(root + "/res", "reprojection", 4.0);
}

// Recorded run (seed 6, 2 DN of sensor noise, PnP RMS 0.04-0.08 px, every view all 24 corners):
// park 0.036 deg / 0.31 mm; reprojection 0.011 deg / 0.06 mm against its 1-sigma of 0.010 deg /
// 0.056 mm.
TEST(TargetsCli, CharucoBoardFromImagesToCalibration) {
  MarkerTargetRoundTrip("targets_charuco", "charuco:DICT_5X5_100:7x5:0.04:0.03", 24, 0.1, 1e-3);
}

// The pose method's bounds are the ChArUco board's (48 tag corners per view against 24 ChArUco
// corners, both refined to a few tenths of a pixel: detection/target_views).
TEST(TargetsCli, AprilTagGridFromImagesToCalibration) {
  MarkerTargetRoundTrip("targets_apriltag", "apriltag:tag36h11:4x3:0.04:0.012", 48, 0.1, 1e-3);
}

// Float depth maps and XYZ clouds (32-bit float TIFF, NaN = no data, in mm) give the fixed points:
// closed-loop calibrates from them within 4 of its own 1-sigma, image and depth agree on the
// target, and the XYZ cloud (its Z channel) gives the depth map's result exactly (the same frames).
TEST(TargetsCli, FloatTiffDepthAndXyzCloudsGiveTheFixedPoints) {
  nlohmann::json mounts[2];
  int i = 0;
  for (const char* format : {"tiff", "xyz"}) {
    SCOPED_TRACE(format);
    const std::string root = test::ScratchDir(std::string("targets_depth_") + format);
    const test::CliRun sim = RunCli({"simulate", "--images", "--target", "circles-asym:4x11:0.02", "--samples", "8", "--seed",
                                     "7", "--depth-frames", "2", "--depth-format", format, "--depth-unit", "mm", "--out",
                                     root + "/sim"});
    ASSERT_EQ(sim.code, 0) << sim.err;
    ASSERT_TRUE(fs::exists(root + "/sim/depth-1_1.tif"));
    EXPECT_NE(test::ReadText(root + "/sim/dataset.yaml").find("unit: mm"), std::string::npos);
    const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs"});
    ASSERT_EQ(det.code, 0) << det.err;
    EXPECT_NE(det.out.find("8 of 8 images give a target pose, 8 give fixed points from depth"), std::string::npos) << det.out;
    EXPECT_NE(det.out.find("image and depth agree on the target (8 views)"), std::string::npos) << det.out;
    const nlohmann::json g = test::ReadJson(root + "/obs/detections.json").at("target_geometry");
    EXPECT_FALSE(g.at("disagrees").get<bool>()) << g.at("summary");
    EXPECT_EQ(g.at("views").size(), 8u);
    const test::CliRun cal = RunCli({"calibrate", "--dataset", root + "/sim", "--method", "closed-loop", "--out", root + "/res"});
    ASSERT_EQ(cal.code, 0) << cal.err;
    EXPECT_NE(cal.out.find("image and depth agree on the target"), std::string::npos) << cal.out;
    // Recorded run (seed 7): 0.0019 deg / 0.11 mm against a 1-sigma of 0.026 deg / 0.20 mm.
    ExpectWithinOwnSigma(root + "/res", "closed-loop", 4.0);
    const nlohmann::json r = Result(root + "/res", "closed-loop");
    mounts[i++] = r.at("flange_from_cam");
    if (std::string(format) != "tiff") continue;
    // compare reports the same comparison with the dataset, before the methods' results.
    const test::CliRun cmp = RunCli({"compare", "--dataset", root + "/sim", "--methods", "closed-loop", "--out", root + "/cmp"});
    ASSERT_EQ(cmp.code, 0) << cmp.err;
    const std::string md = test::ReadText(root + "/cmp/report.md");
    EXPECT_NE(md.find("note: image and depth agree on the target (8 views)"), std::string::npos) << md.substr(0, 2000);
  }
  EXPECT_EQ(mounts[0], mounts[1]);
}

TEST(TargetsCli, FloatDepthWithoutItsUnitIsAnErrorNamingTheFile) {
  const std::string root = test::ScratchDir("targets_depth_unit");
  const test::CliRun sim = RunCli({"simulate", "--images", "--target", "circles-asym:4x11:0.02", "--samples", "4", "--seed", "8",
                                   "--depth-frames", "1", "--depth-format", "tiff", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  std::string yaml = test::ReadText(root + "/sim/dataset.yaml");
  const std::size_t at = yaml.find("depth:\n  unit: m\n");
  ASSERT_NE(at, std::string::npos) << yaml;
  yaml.erase(at, std::string("depth:\n  unit: m\n").size());
  test::WriteText(root + "/sim/dataset.yaml", yaml);
  const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs"});
  EXPECT_EQ(det.code, 2);
  EXPECT_NE(det.err.find("depth-1_1.tif"), std::string::npos) << det.err;
  EXPECT_NE(det.err.find("float depth image without a unit: add 'depth: {unit: m}'"), std::string::npos) << det.err;
  EXPECT_FALSE(fs::exists(root + "/obs"));
}

// A float depth TIFF goes through the input gate as every image does: a header claiming more
// pixels than handeye reads, a FIFO in its place and an 8-bit TIFF are errors naming the file.
TEST(TargetsCli, BadDepthTiffsAreErrorsNamingTheFile) {
  const std::string root = test::ScratchDir("targets_depth_bad");
  const test::CliRun sim = RunCli({"simulate", "--images", "--target", "circles-asym:4x11:0.02", "--samples", "4", "--seed", "8",
                                   "--depth-frames", "1", "--depth-format", "tiff", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  const std::string depth = root + "/sim/depth-2_1.tif";
  ASSERT_TRUE(fs::exists(depth));
  struct Case {
    const char* what;
    std::function<void()> make;
    std::string says;
  };
  const Case cases[] = {
      {"huge header",
       [&] {
         // Little-endian TIFF, one IFD at byte 8: ImageWidth and ImageLength (LONG) 60000.
         const unsigned char tiff[] = {'I', 'I', 42, 0, 8, 0, 0, 0, 2, 0,
                                       0x00, 0x01, 4, 0, 1, 0, 0, 0, 0x60, 0xEA, 0, 0,
                                       0x01, 0x01, 4, 0, 1, 0, 0, 0, 0x60, 0xEA, 0, 0, 0, 0, 0, 0};
         test::WriteText(depth, std::string(reinterpret_cast<const char*>(tiff), sizeof tiff));
       },
       "the tiff header claims 60000x60000 px"},
      {"fifo",
       [&] { ASSERT_EQ(::mkfifo(depth.c_str(), 0600), 0); },
       "is a named pipe (FIFO), not a regular file"},
      {"8-bit",
       [&] { ASSERT_TRUE(cv::imwrite(depth, cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)))); },
       "depth image must be 16-bit single-channel (aligned RealSense depth), 32-bit float single-channel"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    fs::remove(depth);
    c.make();
    const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs"});
    EXPECT_EQ(det.code, 2);
    EXPECT_NE(det.err.find(depth), std::string::npos) << det.err;
    EXPECT_NE(det.err.find("sample 2"), std::string::npos) << det.err;
    EXPECT_NE(det.err.find(c.says), std::string::npos) << det.err;
    EXPECT_FALSE(fs::exists(root + "/obs"));
  }
}

TEST(TargetsCli, TargetFlagOverridesTheManifestAndIntrinsicsTakeAnyTarget) {
  const std::string root = test::ScratchDir("targets_flag");
  const test::CliRun sim = RunCli({"simulate", "--images", "--target", "circles-asym:4x11:0.02", "--samples", "6",
                                   "--seed", "5", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  // The same target given on the command line; a wrong one finds nothing.
  const test::CliRun ok = RunCli({"calibrate", "--dataset", root + "/sim", "--target", "circles-asym:4x11:20mm", "--method",
                                  "opencv-park", "--out", root + "/res"});
  ASSERT_EQ(ok.code, 0) << ok.err;
  const test::CliRun wrong = RunCli({"calibrate", "--dataset", root + "/sim", "--target", "circles:7x5:0.03", "--method",
                                     "opencv-park", "--out", root + "/wrong"});
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("no 7x5 symmetric circle grid (dark-on-light) found"), std::string::npos) << wrong.err;
  EXPECT_NE(wrong.err.find("dataset.yaml says the target is circles-asym:4x11:0.02; using circles:7x5:0.03"), std::string::npos)
      << wrong.err;
  const test::CliRun intr = RunCli({"intrinsics", "--dataset", root + "/sim", "--out", root + "/K.yaml"});
  ASSERT_EQ(intr.code, 0) << intr.err;
  EXPECT_NE(intr.out.find("calibrated 640x480 camera from 6 images"), std::string::npos) << intr.out;
}

TEST(TargetsCli, BadTargetDescriptionsAreUsageErrors) {
  const std::string root = test::ScratchDir("targets_bad");
  const test::CliRun sim = RunCli({"simulate", "--samples", "4", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const Case cases[] = {
      {{"--target", "circles-asym:4x11:0.02", "--board", "9x6"}, "give it or --board/--square, not both"},
      {{"--target", "circles-asym:4x11"}, "--target: target 'circles-asym:4x11': circles-asym takes 2 or 3 fields"},
      {{"--target", "charuco:DICT_5X5_100:8x11:0.03:0.04"}, "marker size must be positive and smaller than the square"},
      {{"--target", "dots:4x11:0.02"}, "unknown type 'dots'"},
      {{"--target", "circles:700x5:0.03"}, "more than 500 a side"},
      {{"--target", "charuco:DICT_5X5_100:8x11:30:22"}, "looks like mm given as m"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.says);
    std::vector<std::string> args = {"calibrate", "--dataset", root + "/sim", "--out", root + "/res"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const test::CliRun r = RunCli(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(root + "/res"));
  }
  const test::CliRun scenario = RunCli({"simulate", "--scenario", "yang2025", "--target", "circles:7x5:0.03", "--out", root + "/y"});
  EXPECT_EQ(scenario.code, 2);
  EXPECT_NE(scenario.err.find("--target is for the plain scene"), std::string::npos) << scenario.err;
}

}  // namespace
}  // namespace handeye
