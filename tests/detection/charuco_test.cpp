// ChArUco boards: the ids and positions of target_spec.h are OpenCV's own (CharucoBoard), a board
// drawn by OpenCV is detected with the ids its drawing implies, and partial views give exactly
// the corners they show.
#include <gtest/gtest.h>

#include <opencv2/aruco/charuco.hpp>
#include <algorithm>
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
