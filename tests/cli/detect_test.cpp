// handeye simulate --images -> handeye detect -> handeye calibrate, the real datasets through
// handeye detect, and the bad image and depth inputs (docs/IMAGES_AND_DEPTH.md, docs/BAD_INPUT.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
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

TEST(DetectCli, Seed000ScenarioFromDepthImagesAloneRunsEveryFixedPointMethod) {
  // 8 stations at 640x360, 5 depth frames each (seed 000 averages 5 readings), every corner.
  // The detect output has no file from the simulation but the robot poses: the fixed points come
  // from the depth images alone.
  const std::string root = test::ScratchDir("detect_seed000");
  const test::CliRun sim = RunCli({"simulate", "--scenario", "yang2025", "--images", "--image-scale", "0.5",
                                   "--samples", "8", "--test-samples", "0", "--seed", "5", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  for (const std::string& f : test::ListFiles(root + "/sim")) {
    EXPECT_EQ(f.find("points_"), std::string::npos) << f;
    EXPECT_EQ(f.find("pose_cPo"), std::string::npos) << f;
  }
  const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs", "--annotate"});
  ASSERT_EQ(det.code, 0) << det.err;
  EXPECT_NE(det.out.find("8 of 8 images give a target pose, 8 give fixed points from depth"), std::string::npos) << det.out;
  EXPECT_TRUE(fs::exists(root + "/obs/annotated/image-1.png"));
  const nlohmann::json d = test::ReadJson(root + "/obs/detections.json");
  ASSERT_EQ(d.at("samples").size(), 8u);
  for (const auto& s : d.at("samples")) {
    EXPECT_TRUE(s.at("usable").get<bool>()) << s;
    EXPECT_EQ(s.at("depth").at("frames").get<int>(), 5);
    // Noise-free colour images: the Harris path leaves under 0.05 px RMS.
    EXPECT_LT(s.at("reprojection_rms_px").get<double>(), 0.05) << s;
  }
  const test::CliRun cal = RunCli({"calibrate", "--dataset", root + "/obs", "--method",
                                   "yang2025,method-a,method-b,closed-loop", "--out", root + "/res"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  EXPECT_NE(cal.out.find("8 with fixed points (point files)"), std::string::npos) << cal.out;
  // Bound: depth noise 2.5 mm (1 sigma at 0.5 m) per pixel, about 0.7 of it after the window
  // fit (tests/evaluation/image_vs_pose_test.cpp measures the factor), over sqrt(5) frames: 0.8 mm
  // per point; 88 points in 8 views pin X to a fraction of that. 1 mm / 0.2 deg is several times
  // the RMS error that test measures for method-b (0.21 mm / 0.056 deg on one frame, 0.095 mm /
  // 0.025 deg on five; docs/IMAGES_AND_DEPTH.md).
  for (const char* m : {"yang2025", "method-a", "method-b", "closed-loop"}) {
    SCOPED_TRACE(m);
    const nlohmann::json j = Result(root + "/res", m);
    ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
    EXPECT_LT(j.at("error_vs_truth").at("translation_m").get<double>(), 1e-3);
    EXPECT_LT(j.at("error_vs_truth").at("rotation_deg").get<double>(), 0.2);
  }
}

TEST(DetectCli, PlainSceneWithLightingAndNoiseCalibratesFromImages) {
  const std::string root = test::ScratchDir("detect_plain");
  const test::CliRun sim = RunCli({"simulate", "--images", "--samples", "8", "--seed", "3", "--lighting",
                                   "--image-noise-dn", "2", "--blur-px", "0.7", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs"});
  ASSERT_EQ(det.code, 0) << det.err;
  EXPECT_NE(det.out.find("8 of 8 images give a target pose"), std::string::npos) << det.out;
  EXPECT_TRUE(fs::exists(root + "/obs/corners_1.txt"));
  EXPECT_FALSE(fs::exists(root + "/obs/points_1.txt"));  // no depth in this dataset
  const test::CliRun cal = RunCli({"calibrate", "--dataset", root + "/obs", "--method", "opencv-park", "--out", root + "/res"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  const nlohmann::json j = Result(root + "/res", "opencv-park");
  ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
  // Corner noise here is a few hundredths of a pixel (tests/evaluation/image_vs_pose_test.cpp
  // measures 0.03 px on grey images at 8 DN); DESIGN.md's full-board methods reach 0.05 deg /
  // 0.5 mm at 0.3 px, so 0.05 deg / 0.5 mm is a loose bound at a tenth of that noise.
  EXPECT_LT(j.at("error_vs_truth").at("translation_m").get<double>(), 5e-4);
  EXPECT_LT(j.at("error_vs_truth").at("rotation_deg").get<double>(), 0.05);
}

TEST(DetectCli, Seed002Jia2024ScenarioFromImagesRunsTheGridMethod) {
  // Seed 002's scenario rendered at a quarter of its 1280x1024 (320x256, f = 500 px), 4 DN sensor
  // noise: every pose of the grid plan as an image, no pose_cPo file. The 9x7 board is
  // symmetric, so detect must bring the turned views into one target frame from the robot motion.
  const std::string root = test::ScratchDir("detect_seed002");
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--depth-frames", "2"}, {"--noise-px", "0.1"}, {"--k1", "0.1"}}) {
    std::vector<std::string> args = {"simulate", "--scenario", "jia2024", "--images", "--out", root + "/bad"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CliRun bad = RunCli(args);
    EXPECT_EQ(bad.code, 2) << extra.front();
    EXPECT_NE(bad.err.find("drop " + extra.front()), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(root + "/bad"));
  }
  const test::CliRun sim = RunCli({"simulate", "--scenario", "jia2024", "--images", "--image-scale", "0.25",
                                   "--image-noise-dn", "4", "--seed", "3", "--out", root + "/sim"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  std::size_t images = 0;
  for (const std::string& f : test::ListFiles(root + "/sim")) {
    EXPECT_EQ(f.find("pose_cPo"), std::string::npos) << f;
    images += f.rfind("image-", 0) == 0 ? 1 : 0;
  }
  ASSERT_GE(images, 45u);
  EXPECT_TRUE(fs::exists(root + "/sim/spread/image-b1.png"));
  const test::CliRun det = RunCli({"detect", "--dataset", root + "/sim", "--out", root + "/obs"});
  ASSERT_EQ(det.code, 0) << det.err;
  EXPECT_NE(det.out.find(std::to_string(images) + " of " + std::to_string(images) + " images give a target pose"),
            std::string::npos) << det.out;
  const nlohmann::json d = test::ReadJson(root + "/obs/detections.json");
  EXPECT_NE(d.at("orientation").get<std::string>().find("resolved from the robot motion"), std::string::npos);
  const test::CliRun cal = RunCli({"calibrate", "--dataset", root + "/obs", "--method", "grid", "--out", root + "/res"});
  ASSERT_EQ(cal.code, 0) << cal.err;
  const nlohmann::json j = Result(root + "/res", "grid");
  ASSERT_TRUE(j.at("usable").get<bool>()) << j.dump();
  // Bound: the pose-level scenario at 0.1 px (docs/METHOD_JIA2024.md, 200 runs) has its 95th
  // percentile at 0.135 deg and 0.82 mm, mostly the robot's absolute-accuracy error; the images
  // give about 0.017 px (docs/IMAGES_AND_DEPTH.md), so one run stays under those unless the
  // image path (orientation, PnP, segment recognition) is broken (a turned view costs degrees).
  const nlohmann::json& e = j.at("error_vs_truth");
  EXPECT_LT(e.at("rotation_deg").get<double>(), 0.14) << e;
  EXPECT_LT(e.at("translation_m").get<double>(), 0.82e-3) << e;
}

TEST(DetectCli, CalibrateHarrisRunsTheFixedPointMethodsFromImagesAndDepth) {
  // calibrate straight from the rendered images and depth frames of seed 000's scenario (no
  // detect step): --harris (seed 000's corner path) against the default cornerSubPix corners.
  const std::string root = test::ScratchDir("calibrate_harris");
  ASSERT_EQ(RunCli({"simulate", "--scenario", "yang2025", "--images", "--image-scale", "0.5", "--samples", "8",
                    "--test-samples", "0", "--image-noise-dn", "2", "--seed", "5", "--out", root + "/sim"}).code, 0);
  const std::vector<std::string> methods = {"method-a", "method-b", "closed-loop"};
  const test::CliRun h = RunCli({"calibrate", "--dataset", root + "/sim", "--harris", "--method",
                                 "method-a,method-b,closed-loop", "--out", root + "/harris"});
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_NE(h.out.find("8 with a target pose (images, Harris corners), 8 with fixed points (depth images"), std::string::npos) << h.out;
  const test::CliRun c = RunCli({"calibrate", "--dataset", root + "/sim", "--from-images", "--method",
                                 "method-a", "--out", root + "/subpix"});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("8 with fixed points (depth images"), std::string::npos) << c.out;
  for (const std::string& m : methods) {
    const nlohmann::json j = Result(root + "/harris", m);
    ASSERT_TRUE(j.at("usable").get<bool>()) << m << ": " << j.dump();
    // The same bounds as the detect -> calibrate path above (depth noise 2.5 mm at 0.5 m, 5 frames).
    EXPECT_LT(j.at("error_vs_truth").at("translation_m").get<double>(), 1e-3) << m;
    EXPECT_LT(j.at("error_vs_truth").at("rotation_deg").get<double>(), 0.2) << m;
  }
  // Method A takes its rotation and the target poses from the corners: on these renders
  // cornerSubPix keeps a bias of 0.03-0.07 px per image, the Harris path 0.001-0.017 px
  // (docs/IMAGES_AND_DEPTH.md section 2), with 2 DN of noise adding about 0.005 px; so the Harris
  // path's error of X must be well below cornerSubPix's (measured 0.010 mm against 0.128 mm).
  const double harris_mm = 1e3 * Result(root + "/harris", "method-a").at("error_vs_truth").at("translation_m").get<double>();
  const double subpix_mm = 1e3 * Result(root + "/subpix", "method-a").at("error_vs_truth").at("translation_m").get<double>();
  EXPECT_LT(harris_mm, 0.5 * subpix_mm) << "Harris " << harris_mm << " mm, cornerSubPix " << subpix_mm << " mm";
}

TEST(DetectCli, SimulateImagesRefusesPoseLevelNoiseAndKeepsThePoses) {
  const std::string root = test::ScratchDir("detect_simulate_flags");
  const test::CliRun bad = RunCli({"simulate", "--images", "--noise-px", "0.3", "--samples", "4", "--out", root + "/a"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("drop --noise-px"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(root + "/a"));
  // The robot poses with --images are those of the same command without it.
  ASSERT_EQ(RunCli({"simulate", "--images", "--samples", "4", "--seed", "8", "--out", root + "/img"}).code, 0);
  ASSERT_EQ(RunCli({"simulate", "--samples", "4", "--seed", "8", "--out", root + "/pose"}).code, 0);
  for (int i = 1; i <= 4; ++i) {
    const std::string f = "/pose_fPe_" + std::to_string(i) + ".yaml";
    EXPECT_EQ(test::ReadText(root + "/img" + f), test::ReadText(root + "/pose" + f)) << f;
  }
  EXPECT_EQ(test::ReadText(root + "/img/truth.yaml").substr(0, 40), test::ReadText(root + "/pose/truth.yaml").substr(0, 40));
}

class DetectBadInput : public test::RejectedRunTest {
 protected:
  // 4 stations of the plain scene, one depth frame each (640x480), rendered once for the suite;
  // each test damages its own copy in its own folder.
  static void SetUpTestSuite() {
    rendered_ = test::ScratchDir("detect_bad_rendered") + "/data";
    const test::CliRun sim = RunCli({"simulate", "--images", "--samples", "4", "--depth-frames", "1", "--out", rendered_});
    ASSERT_EQ(sim.code, 0) << sim.err;
  }
  void SetUp() override {
    ASSERT_TRUE(fs::exists(rendered_ + "/image-4.png")) << "the suite's rendering failed";
    MakeFolders("detect_bad");
    fs::copy(rendered_, data_, fs::copy_options::recursive);
  }
  static inline std::string rendered_;
};

TEST_F(DetectBadInput, TruncatedImageNamesTheFile) {
  const std::string path = data_ + "/image-3.png";
  const std::string bytes = test::ReadText(path);
  test::WriteText(path, bytes.substr(0, bytes.size() / 3));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"image-3.png", "corrupt or truncated"});
}

TEST_F(DetectBadInput, DepthImageOfTheWrongSizeNamesTheFile) {
  ASSERT_TRUE(cv::imwrite(data_ + "/depth-2_1.png", cv::Mat(240, 320, CV_16UC1, cv::Scalar(500))));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"depth-2_1.png", "320x240", "aligned"});
}

TEST_F(DetectBadInput, EightBitDepthImageNamesTheFile) {
  ASSERT_TRUE(cv::imwrite(data_ + "/depth-2_1.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(50))));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"depth-2_1.png", "16-bit"});
}

TEST_F(DetectBadInput, MissingDepthScaleNamesTheFileAndTheKey) {
  std::string manifest = test::ReadText(data_ + "/dataset.yaml");
  manifest = manifest.substr(0, manifest.find("depth:"));
  test::WriteText(data_ + "/dataset.yaml", manifest);
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"depth-1_1.png", "depth scale", "scale_m_per_unit"});
}

TEST_F(DetectBadInput, ZeroDepthAtTheCornerIsDroppedOrRejectedWithStrict) {
  ASSERT_TRUE(cv::imwrite(data_ + "/depth-1_1.png", cv::Mat(480, 640, CV_16UC1, cv::Scalar(0))));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_, "--points", "single", "--strict"},
                 {"depth-1_1.png", "sample 1", "zero depth"});
  // Without --strict the sample keeps its target pose and loses its fixed point, with the reason.
  const std::string out2 = root_ + "/out2";
  const test::CliRun r = RunCli({"detect", "--dataset", data_, "--out", out2, "--points", "single"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("zero depth"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out2 + "/pose_cPo_1.yaml"));
  EXPECT_FALSE(fs::exists(out2 + "/points_1.txt"));
  EXPECT_TRUE(fs::exists(out2 + "/points_2.txt"));
}

// The same recording kept the RealSense way (color/rgb_<i>.png, depth/d_<i>_<k>.png), found
// through dataset.yaml files: patterns; then the depth problems on that path.
void MoveToPatternLayout(const std::string& data) {
  fs::create_directories(data + "/color");
  fs::create_directories(data + "/depth");
  for (int i = 1; i <= 4; ++i) {
    const std::string id = std::to_string(i);
    fs::rename(data + "/image-" + id + ".png", data + "/color/rgb_" + id + ".png");
    fs::rename(data + "/depth-" + id + "_1.png", data + "/depth/d_" + id + "_1.png");
  }
  test::WriteText(data + "/dataset.yaml", test::ReadText(data + "/dataset.yaml") +
                                              "files:\n  image: color/rgb_{id}.png\n  depth: depth/d_{id}_{frame}.png\n");
}

TEST_F(DetectBadInput, ManifestPatternsLoadImagesAndDepthAndKeepTheDepthChecks) {
  MoveToPatternLayout(data_);
  const std::string ok = root_ + "/ok";
  const test::CliRun r = RunCli({"detect", "--dataset", data_, "--out", ok, "--points", "single"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("4 of 4 images give a target pose, 4 give fixed points from depth"), std::string::npos) << r.out;
  for (int i = 1; i <= 4; ++i) EXPECT_TRUE(fs::exists(ok + "/points_" + std::to_string(i) + ".txt")) << i;
  // Every rejected run below leaves out_ untouched (RejectedRunTest).
  // Wrong size, zero depth at the corner (--strict), missing depth scale: each names the file.
  const std::string d2 = data_ + "/depth/d_2_1.png";
  const cv::Mat good = cv::imread(d2, cv::IMREAD_UNCHANGED);
  ASSERT_TRUE(cv::imwrite(d2, cv::Mat(240, 320, CV_16UC1, cv::Scalar(500))));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"depth/d_2_1.png", "320x240", "aligned"});
  ASSERT_TRUE(cv::imwrite(d2, cv::Mat(good.rows, good.cols, CV_16UC1, cv::Scalar(0))));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_, "--points", "single", "--strict"},
                 {"depth/d_2_1.png", "sample 2", "zero depth"});
  ASSERT_TRUE(cv::imwrite(d2, good));
  std::string manifest = test::ReadText(data_ + "/dataset.yaml");
  const std::size_t a = manifest.find("depth:\n  scale_m_per_unit");
  ASSERT_NE(a, std::string::npos) << manifest;
  manifest.erase(a, manifest.find('\n', manifest.find("scale_m_per_unit")) + 1 - a);
  test::WriteText(data_ + "/dataset.yaml", manifest);
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"depth/d_1_1.png", "depth scale", "scale_m_per_unit"});
  // calibrate reads the same files (fixed points from depth), with the same message.
  ExpectRejected({"calibrate", "--dataset", data_, "--method", "method-b", "--out", out_},
                 {"depth/d_1_1.png", "depth scale", "scale_m_per_unit"});
}

TEST_F(DetectBadInput, NoBoardInViewIsDroppedOrRejectedWithStrict) {
  ASSERT_TRUE(cv::imwrite(data_ + "/image-4.png", cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 100, 110))));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_, "--strict", "--detector", "classic"},
                 {"image-4.png", "no 9x6 chessboard"});
  const std::string out2 = root_ + "/out2";
  const test::CliRun r = RunCli({"detect", "--dataset", data_, "--out", out2, "--detector", "classic"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 of 4 images give a target pose"), std::string::npos) << r.out;
  const nlohmann::json d = test::ReadJson(out2 + "/detections.json");
  ASSERT_EQ(d.at("samples").size(), 4u);
  EXPECT_FALSE(d.at("samples")[3].at("usable").get<bool>());
  EXPECT_NE(d.at("samples")[3].at("reason").get<std::string>().find("no 9x6 chessboard"), std::string::npos);
  EXPECT_FALSE(fs::exists(out2 + "/pose_cPo_4.yaml"));
}

TEST_F(DetectBadInput, TooFewBoardsLeftIsAnError) {
  for (const char* f : {"/image-1.png", "/image-2.png"})
    ASSERT_TRUE(cv::imwrite(data_ + f, cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 100, 110))));
  ExpectRejected({"detect", "--dataset", data_, "--out", out_, "--detector", "classic"},
                 {"at least 3 images", "image-1.png", "image-2.png"});
}

// Every image of the real datasets is accounted for: detected, or dropped with a reason.
void ExpectAllAccountedFor(const std::string& out, std::size_t images) {
  const nlohmann::json d = test::ReadJson(out + "/detections.json");
  std::size_t with_image = 0;
  for (const auto& s : d.at("samples")) {
    if (s.at("image").get<std::string>().empty()) continue;
    ++with_image;
    if (!s.at("usable").get<bool>()) {
      EXPECT_FALSE(s.at("reason").get<std::string>().empty()) << s;
    } else {
      EXPECT_TRUE(fs::exists(out + "/pose_cPo_" + s.at("id").get<std::string>() + ".yaml")) << s;
      EXPECT_LT(s.at("reprojection_rms_px").get<double>(), 3.0) << s;
    }
  }
  EXPECT_EQ(with_image, images);
  EXPECT_EQ(d.at("images").get<std::size_t>(), images);
}

TEST(DetectRealDatasets, VispPandaAndFranka) {
  HANDEYE_REQUIRE_SHARED_DATASET(panda, "visp-panda-d435-2022");
  HANDEYE_REQUIRE_SHARED_DATASET(franka, "visp-franka-d435-2025");
  const std::string root = test::ScratchDir("detect_real_visp");
  const test::CliRun p = RunCli({"detect", "--dataset", panda, "--board", "9x6", "--square", "0.0262", "--out", root + "/panda"});
  ASSERT_EQ(p.code, 0) << p.err;
  ExpectAllAccountedFor(root + "/panda", 8);
  const test::CliRun f = RunCli({"detect", "--dataset", franka, "--out", root + "/franka"});
  ASSERT_EQ(f.code, 0) << f.err;
  ExpectAllAccountedFor(root + "/franka", 8);
  // The detect output calibrates like the original folder (tests/cli/real_datasets_test.cpp).
  const test::CliRun c = RunCli({"calibrate", "--dataset", root + "/panda", "--method", "opencv-park", "--out", root + "/res"});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(Result(root + "/res", "opencv-park").at("usable").get<bool>());
}

TEST(DetectRealDatasets, RwheKuka1WithItsReferenceIntrinsics) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "rwhe-kuka1");
  const std::string root = test::ScratchDir("detect_real_rwhe");
  // The dataset has no intrinsics; its PROVENANCE.md gives calibrateCamera's result (calibrating
  // here again would double the run time: tests/detection/rwhe_intrinsics_test.cpp does that).
  test::WriteText(root + "/intrinsics.yaml",
                  "%YAML:1.0\n---\nimage_width: 1928\nimage_height: 1208\ncamera_matrix: !!opencv-matrix\n"
                  "   rows: 3\n   cols: 3\n   dt: d\n   data: [ 2057.7, 0., 959.6, 0., 2058.0, 610.3, 0., 0., 1. ]\n"
                  "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                  "   data: [ -0.1185, 0.1766, 0.00024, 0.00005, -0.0878 ]\n");
  const test::CliRun r = RunCli({"detect", "--dataset", data, "--board", "28x17", "--intrinsics", root + "/intrinsics.yaml",
                                 "--detector", "classic", "--out", root + "/out"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t images = 0;
  for (const auto& e : fs::directory_iterator(data))
    if (e.path().extension() == ".png") ++images;
  ExpectAllAccountedFor(root + "/out", images);
  EXPECT_TRUE(fs::exists(root + "/out/intrinsics.yaml"));  // k1..k3, p1, p2 do not fit camera.xml
}

}  // namespace
}  // namespace handeye
