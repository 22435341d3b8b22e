// ChArUco boards: the ids and positions of target_spec.h are OpenCV's own (CharucoBoard), a board
// drawn by OpenCV is detected with the ids its drawing implies, and partial views give exactly
// the corners they show.
#include <gtest/gtest.h>

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <random>

#include "handeye/detection/charuco.h"
#include "handeye/detection/target_pose.h"
#include "handeye/sim/render.h"
#include "handeye/test/cameras.h"
#include "handeye/test/matchers.h"

namespace handeye::detection {
namespace {

TargetSpec Charuco(const std::string& text) {
  TargetSpec t;
  std::string why;
  EXPECT_TRUE(ParseTargetSpec(text, &t, &why)) << why;
  return t;
}

cv::Ptr<cv::aruco::CharucoBoard> OpenCvBoard(const TargetSpec& t) {
  return cv::aruco::CharucoBoard::create(t.cols, t.rows, static_cast<float>(t.pitch_m), static_cast<float>(t.size_m),
                                         cv::aruco::getPredefinedDictionary(t.OpenCvDictionaryId()));
}

TEST(Charuco, IdsAndPositionsAreOpenCvs) {
  for (const char* text : {"charuco:DICT_5X5_100:5x4:0.04:0.03", "charuco:DICT_6X6_250:8x11:0.03:0.022",
                           "charuco:DICT_4X4_50:9x6:0.025:0.018"}) {
    SCOPED_TRACE(text);
    const TargetSpec t = Charuco(text);
    const cv::Ptr<cv::aruco::CharucoBoard> board = OpenCvBoard(t);
    ASSERT_EQ(board->chessboardCorners.size(), static_cast<std::size_t>(t.PointCount()));
    for (int id = 0; id < t.PointCount(); ++id) {
      const cv::Point3f p = board->chessboardCorners[static_cast<std::size_t>(id)];
      EXPECT_LT((t.Point(id) - Eigen::Vector3d(p.x, p.y, p.z)).norm(), 1e-7) << "corner " << id;
    }
  }
}

TEST(Charuco, BoardDrawnByOpenCvIsDetectedWithItsIds) {
  // CharucoBoard::draw prints the board face-on, x to the right and y down in the image, 100 px
  // per square and 50 px of margin: corner id k must be found at its own (x, y) scaled to pixels.
  const TargetSpec t = Charuco("charuco:DICT_5X5_100:7x5:0.04:0.03");
  cv::Mat image;
  const int px_per_square = 100, margin = 50;
  OpenCvBoard(t)->draw(cv::Size(t.cols * px_per_square + 2 * margin, t.rows * px_per_square + 2 * margin), image, margin, 1);
  const CornerDetection det = DetectCharuco(image, t);
  ASSERT_TRUE(det.found) << det.reason;
  ASSERT_EQ(det.point_ids.size(), static_cast<std::size_t>(t.PointCount()));
  const double scale = px_per_square / t.pitch_m;
  for (std::size_t k = 0; k < det.point_ids.size(); ++k) {
    EXPECT_EQ(det.point_ids[k], static_cast<int>(k));
    const Eigen::Vector3d p = t.Point(det.point_ids[k]);
    // Pixel centres: the drawn image's pixel (u, v) covers [u, u + 1), so a printed corner at
    // x px sits at x - 0.5 in OpenCV's pixel convention.
    const Eigen::Vector2d expected(margin + scale * p.x() - 0.5, margin + scale * p.y() - 0.5);
    EXPECT_LT((det.corners_px[k] - expected).norm(), 0.6) << "corner " << det.point_ids[k];
  }
}

TEST(Charuco, PartialViewGivesTheCornersItShows) {
  // The board 0.45 m away, shifted so that its right third leaves the image: the corners found
  // are those whose projection is inside (with a square of margin for their markers), each at
  // its own projection; PnP on that subset gives the pose.
  const TargetSpec t = Charuco("charuco:DICT_5X5_100:9x6:0.03:0.022");
  const CameraIntrinsics camera = test::PinholeCamera(640, 480, 600.0, 600.0, 319.5, 239.5);
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0.25, -0.15, 0.3));
  const Pose pose = MakePose(r, Eigen::Vector3d(0.12, 0.01, 0.45) - r * t.Centre());
  sim::ImageRenderOptions o;
  o.colour = false;
  std::mt19937_64 rng(7);
  const cv::Mat image = sim::RenderTargetImage(camera, t, pose, o, rng);
  const CornerDetection det = DetectCharuco(image, t);
  ASSERT_TRUE(det.found) << det.reason;
  // A corner is interpolated from the markers of the two white squares beside it: every corner
  // whose two markers are wholly in the image (2 px inside) must be found.
  auto in_image = [&](double x, double y) {
    const Eigen::Vector2d uv = camera.Project(pose * Eigen::Vector3d(x, y, 0));
    return uv.x() > 2 && uv.y() > 2 && uv.x() < camera.width_px - 3 && uv.y() < camera.height_px - 3;
  };
  auto marker_in_image = [&](int i, int j) {
    const double off = 0.5 * (t.pitch_m - t.size_m), x0 = i * t.pitch_m + off, y0 = j * t.pitch_m + off;
    return in_image(x0, y0) && in_image(x0 + t.size_m, y0) && in_image(x0, y0 + t.size_m) && in_image(x0 + t.size_m, y0 + t.size_m);
  };
  std::vector<int> expected;
  for (int id = 0; id < t.PointCount(); ++id) {
    const int c = id % (t.cols - 1), r = id / (t.cols - 1);
    // The squares around corner (c, r) are (c..c+1, r..r+1); the white ones have i + j odd.
    int markers = 0;
    for (int j = r; j <= r + 1; ++j)
      for (int i = c; i <= c + 1; ++i)
        if ((i + j) % 2 == 1 && marker_in_image(i, j)) ++markers;
    if (markers == 2) expected.push_back(id);
  }
  EXPECT_LT(det.point_ids.size(), static_cast<std::size_t>(t.PointCount()));
  EXPECT_GT(expected.size(), 10u);
  for (int id : expected)
    EXPECT_TRUE(std::count(det.point_ids.begin(), det.point_ids.end(), id) == 1) << "corner " << id << " not found";
  EXPECT_TRUE(std::is_sorted(det.point_ids.begin(), det.point_ids.end()));
  for (std::size_t k = 0; k < det.point_ids.size(); ++k) {
    const Eigen::Vector2d uv = camera.Project(pose * t.Point(det.point_ids[k]));
    EXPECT_LT((det.corners_px[k] - uv).norm(), 0.2) << "corner " << det.point_ids[k];
    EXPECT_TRUE(uv.x() >= 0 && uv.x() < camera.width_px) << "corner " << det.point_ids[k] << " is outside the image";
  }
  const TargetPoseEstimate est = EstimateTargetPose(det.corners_px, det.point_ids, t, camera);
  ASSERT_TRUE(est.ok) << est.reason;
  EXPECT_TRUE(test::IsNearPose(est.cam_from_target, pose, 0.1, 0.001));
}

// Views of a 12x9 board of 30 mm squares and 22 mm markers from 0.4 to 0.62 m, tilted up to 35
// deg (markers of 18-32 px, white margins of 3-6 px): the corner grid rendered sharp.
std::vector<Pose> TiltedViews(const TargetSpec& t) {
  std::vector<Pose> poses;
  const double d2r = M_PI / 180.0;
  int k = 0;
  for (const double distance : {0.4, 0.48, 0.55, 0.62}) {
    for (const double tilt : {-35.0, 20.0}) {
      const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0, 0, 40.0 * k++ * d2r)) * ExpSO3(Eigen::Vector3d(tilt * d2r, 0.3 * tilt * d2r, 0));
      poses.push_back(MakePose(r, Eigen::Vector3d(0.003, -0.002, distance) - r * t.Centre()));
    }
  }
  return poses;
}

TEST(Charuco, CornersSitAtTheirJunctionsOnSharpRenders) {
  // Noise-free renders with no blur: each corner against its true projection. cornerSubPix in
  // the white margin's window (2-5 px), started at the truth, stays where its bilinear samples of
  // the sharp junction balance, which depends on where the corner falls in its pixel; the saddle
  // of the smoothed image does not (charuco.h). Measured: 0.0095 px RMS (most of it the 8-bit
  // rounding, which sensor noise dithers away) and 0.048 px at most for the detector, 0.055 px
  // RMS and 0.29 px at most for cornerSubPix alone.
  const TargetSpec t = Charuco("charuco:DICT_5X5_250:12x9:0.03:0.022");
  const CameraIntrinsics camera = test::PinholeCamera(640, 480, 600.0, 600.0, 319.5, 239.5);
  sim::ImageRenderOptions o;
  o.colour = false;
  std::mt19937_64 rng(9);
  double ss = 0, ss_subpix = 0, worst = 0, worst_subpix = 0;
  int n = 0;
  for (const Pose& pose : TiltedViews(t)) {
    const cv::Mat image = sim::RenderTargetImage(camera, t, pose, o, rng);
    const CornerDetection det = DetectCharuco(image, t);
    ASSERT_TRUE(det.found) << det.reason;
    ASSERT_GT(det.point_ids.size(), 40u);
    // The window DetectCharuco uses: 0.8 of the white margin in pixels, here from the truth.
    const Eigen::Vector2d a = camera.Project(pose * t.Point(0)), b = camera.Project(pose * t.Point(1));
    const int w = std::clamp(static_cast<int>(std::lround(0.8 * (a - b).norm() * (t.pitch_m - t.size_m) / (2 * t.pitch_m))), 2, 15);
    std::vector<cv::Point2f> subpix;
    for (int id : det.point_ids) {
      const Eigen::Vector2d uv = camera.Project(pose * t.Point(id));
      subpix.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    cv::cornerSubPix(image, subpix, cv::Size(w, w), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-3));
    for (std::size_t k = 0; k < det.point_ids.size(); ++k) {
      const Eigen::Vector2d uv = camera.Project(pose * t.Point(det.point_ids[k]));
      const double e = (det.corners_px[k] - uv).norm();
      const double e_subpix = (Eigen::Vector2d(subpix[k].x, subpix[k].y) - uv).norm();
      ss += e * e;
      ss_subpix += e_subpix * e_subpix;
      worst = std::max(worst, e);
      worst_subpix = std::max(worst_subpix, e_subpix);
      ++n;
    }
  }
  const double rms = std::sqrt(ss / n), rms_subpix = std::sqrt(ss_subpix / n);
  ::testing::Test::RecordProperty("rms_error_px", std::to_string(rms));
  ::testing::Test::RecordProperty("max_error_px", std::to_string(worst));
  ::testing::Test::RecordProperty("cornersubpix_rms_error_px", std::to_string(rms_subpix));
  ::testing::Test::RecordProperty("cornersubpix_max_error_px", std::to_string(worst_subpix));
  EXPECT_LT(rms, 0.015);
  EXPECT_LT(worst, 0.07);
  EXPECT_LT(3 * rms, rms_subpix) << "the saddle refinement no longer improves on cornerSubPix";
}

TEST(Charuco, NoCornerStraysUnderSensorNoise) {
  // 20 images of one tilted view under 8 DN of noise. OpenCV's interpolated corners at times sit
  // 2-4 px along an edge, where the small window cannot bring them back (2 corners of these 20
  // images, 2.5 px off); DetectCharuco refines those again from where their neighbours put them.
  // Every corner within 0.25 px of its true projection (measured: 0.15 px at most; the corner
  // noise here is 0.03-0.05 px).
  const TargetSpec t = Charuco("charuco:DICT_5X5_250:12x9:0.03:0.022");
  const CameraIntrinsics camera = test::PinholeCamera(640, 480, 600.0, 600.0, 319.5, 239.5);
  const Pose pose = TiltedViews(t)[5];
  sim::ImageRenderOptions o;
  o.colour = false;
  o.noise_sigma_dn = 8.0;
  std::mt19937_64 rng(10);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const CornerDetection det = DetectCharuco(sim::RenderTargetImage(camera, t, pose, o, rng), t);
    ASSERT_TRUE(det.found) << det.reason;
    for (std::size_t k = 0; k < det.point_ids.size(); ++k)
      worst = std::max(worst, (det.corners_px[k] - camera.Project(pose * t.Point(det.point_ids[k]))).norm());
  }
  ::testing::Test::RecordProperty("max_error_px", std::to_string(worst));
  EXPECT_LT(worst, 0.25);
}

TEST(Charuco, TooFewCornersOrOneRowIsRejectedWithTheCount) {
  const TargetSpec t = Charuco("charuco:DICT_5X5_100:9x6:0.03:0.022");
  const CameraIntrinsics camera = test::PinholeCamera(640, 480, 600.0, 600.0, 319.5, 239.5);
  // Almost all of the board outside the image.
  const Pose pose = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.13, 0.02, 0.45) - t.Centre() + Eigen::Vector3d(0.2, 0, 0));
  sim::ImageRenderOptions o;
  o.colour = false;
  std::mt19937_64 rng(8);
  DetectorOptions d;
  d.min_charuco_corners = 40;
  const CornerDetection det = DetectCharuco(sim::RenderTargetImage(camera, t, pose, o, rng), t, d);
  EXPECT_FALSE(det.found);
  EXPECT_NE(det.reason.find("ChArUco corners of the charuco:DICT_5X5_100:9x6:0.03:0.022 board found"), std::string::npos)
      << det.reason;
  EXPECT_NE(det.reason.find("need 40"), std::string::npos) << det.reason;
  // PnP refuses corners that lie on one row.
  std::vector<Eigen::Vector2d> px;
  std::vector<int> ids;
  for (int c = 0; c < 8; ++c) {
    ids.push_back(c);
    px.push_back(camera.Project(Pose(MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.5))) * t.Point(c)));
  }
  const TargetPoseEstimate est = EstimateTargetPose(px, ids, t, camera);
  EXPECT_FALSE(est.ok);
  EXPECT_NE(est.reason.find("lie (nearly) on one line"), std::string::npos) << est.reason;
}

}  // namespace
}  // namespace handeye::detection
