// Bad input: no board, wrong board size, missing and truncated files, and batch behaviour.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "handeye/detection/chessboard.h"
#include "handeye/detection/image.h"
#include "handeye/detection/intrinsics.h"
#include "handeye/detection/targets.h"
#include "handeye/test/cameras.h"
#include "handeye/test/datasets.h"

#include <opencv2/imgcodecs.hpp>

namespace handeye::detection {
namespace {

CameraIntrinsics PandaCamera() { return test::VispPandaCamera(); }
const BoardSpec kPandaBoard{9, 6, 0.0262};

TEST(BadInput, BlankImageIsNotFound) {
  for (Detector d : {Detector::kAuto, Detector::kClassic, Detector::kSectorBased}) {
    SCOPED_TRACE(ToString(d));
    DetectorOptions options;
    options.detector = d;
    const CornerDetection det =
        DetectChessboard(cv::Mat(480, 640, CV_8U, cv::Scalar(200)), kPandaBoard, options);
    EXPECT_FALSE(det.found);
    EXPECT_TRUE(det.corners_px.empty());
    EXPECT_TRUE(det.detector.empty());
    EXPECT_NE(det.reason.find("no 9x6 chessboard found"), std::string::npos) << det.reason;
  }
}

TEST(BadInput, EmptyImageAndInvalidBoard) {
  CornerDetection det = DetectChessboard(cv::Mat(), kPandaBoard);
  EXPECT_FALSE(det.found);
  EXPECT_EQ(det.reason, "empty image");
  det = DetectChessboard(cv::Mat(480, 640, CV_8U, cv::Scalar(0)), BoardSpec{1, 6, 0.02});
  EXPECT_FALSE(det.found);
  EXPECT_NE(det.reason.find("invalid board"), std::string::npos) << det.reason;
}

// On the 9x6 board, smaller pattern sizes are not found, or found and then rejected. Measured on
// the 8 panda images: 8x6 is never found; 9x5 is found by the classic detector on image-2 as a
// true sub-board, which the detector rejects because the checkerboard continues beyond it; 7x5
// is "found" by SB on image-3 and image-7 as a false grid, which PnP rejects (17-21 px RMS).
TEST(BadInput, WrongBoardSizeIsNotFoundOrRejected) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  int sub_boards = 0, false_grids = 0;
  for (const BoardSpec& wrong : {BoardSpec{8, 6, 0.0262}, BoardSpec{9, 5, 0.0262},
                                 BoardSpec{7, 5, 0.0262}}) {
    std::vector<ImageInput> inputs;
    for (int i = 1; i <= 8; ++i)
      inputs.push_back({std::to_string(i), dir + "/image-" + std::to_string(i) + ".png"});
    const std::vector<ImageResult> results = DetectTargets(inputs, wrong, PandaCamera());
    ASSERT_EQ(results.size(), inputs.size());
    for (const ImageResult& r : results) {
      SCOPED_TRACE("image-" + r.id + " as " + std::to_string(wrong.cols) + "x" +
                   std::to_string(wrong.rows));
      EXPECT_FALSE(r.usable()) << "wrong board size accepted";
      if (!r.corners.found) {
        EXPECT_FALSE(r.corners.reason.empty());
        if (r.corners.reason.find("continues beyond") != std::string::npos) ++sub_boards;
      } else {
        EXPECT_NE(r.pose.reason.find("reprojection RMS"), std::string::npos) << r.pose.reason;
        ++false_grids;
      }
    }
  }
  // Both safeguards must have had something to do, or this test proves nothing about them.
  EXPECT_GE(sub_boards, 1);
  EXPECT_GE(false_grids, 1);
}

TEST(BadInput, MissingFileThrowsNamingTheFile) {
  const std::string path = test::ScratchDir("detection_missing") + "/nope.png";
  try {
    LoadImage(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(BadInput, TruncatedAndEmptyPngThrow) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const std::string scratch = test::ScratchDir("detection_truncated");
  std::ifstream in(dir + "/image-1.png", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  const std::string truncated = scratch + "/truncated.png";
  std::ofstream(truncated, std::ios::binary).write(bytes.data(), 1000);
  const std::string empty = scratch + "/empty.png";
  std::ofstream(empty, std::ios::binary).flush();
  const std::string text = scratch + "/text.png";
  std::ofstream(text) << "not an image\n";
  for (const std::string& path : {truncated, empty, text}) {
    SCOPED_TRACE(path);
    try {
      LoadImage(path);
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(BadInput, BatchKeepsIdsAndDropsOnlyTheBadImages) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const std::string scratch = test::ScratchDir("detection_batch");
  const std::string blank = scratch + "/blank.png";
  ASSERT_TRUE(cv::imwrite(blank, cv::Mat(480, 640, CV_8U, cv::Scalar(128))));
  const std::vector<ImageInput> inputs = {{"7", dir + "/image-7.png"},
                                          {"missing", scratch + "/missing.png"},
                                          {"blank", blank},
                                          {"1", dir + "/image-1.png"}};
  const std::vector<ImageResult> results = DetectTargets(inputs, kPandaBoard, PandaCamera());
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].id, "7");
  EXPECT_TRUE(results[0].usable()) << results[0].corners.reason << results[0].pose.reason;
  EXPECT_EQ(results[1].id, "missing");
  EXPECT_FALSE(results[1].corners.found);
  EXPECT_FALSE(results[1].pose.ok);
  EXPECT_NE(results[1].corners.reason.find("cannot read image"), std::string::npos);
  EXPECT_NE(results[1].corners.reason.find("missing.png"), std::string::npos);
  EXPECT_EQ(results[2].id, "blank");
  EXPECT_FALSE(results[2].corners.found);
  EXPECT_NE(results[2].corners.reason.find("no 9x6 chessboard"), std::string::npos);
  EXPECT_EQ(results[3].id, "1");
  EXPECT_TRUE(results[3].usable());
  EXPECT_EQ(results[3].path, dir + "/image-1.png");
}

TEST(BadInput, IntrinsicsOfAnotherImageSizeAreRejected) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  CameraIntrinsics camera = PandaCamera();
  camera.width_px = 1280;
  camera.height_px = 720;
  const std::vector<ImageResult> results =
      DetectTargets({{"1", dir + "/image-1.png"}}, kPandaBoard, camera);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].corners.found);
  EXPECT_FALSE(results[0].pose.ok);
  EXPECT_NE(results[0].pose.reason.find("1280x720"), std::string::npos) << results[0].pose.reason;
}

TEST(BadInput, IntrinsicsNeedThreeViews) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const IntrinsicsResult result = CalibrateIntrinsics(
      {{"1", dir + "/image-1.png"}, {"2", dir + "/image-2.png"}, {"x", dir + "/none.png"}},
      kPandaBoard);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("at least 3"), std::string::npos) << result.message;
  EXPECT_EQ(result.used_ids, (std::vector<std::string>{"1", "2"}));
  ASSERT_EQ(result.dropped.size(), 1u);
  EXPECT_EQ(result.dropped[0].first, "x");
}

}  // namespace
}  // namespace handeye::detection
