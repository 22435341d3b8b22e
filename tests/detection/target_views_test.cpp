// Every target type rendered at known poses (lib/sim render.h RenderTargetImage, exact area
// coverage, noise-free 8-bit), detected by DetectTargetPoints: the ids match the target's layout
// (target_spec.h), every point lies near its true projection, and PnP gives the pose. Views spin
// through all four quadrants and tilt both ways, so a wrong or mirrored order would show as a
// point far from its projection.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/detection/target_points.h"
#include "handeye/detection/target_pose.h"
#include "handeye/sim/render.h"
#include "handeye/test/cameras.h"
#include "handeye/test/matchers.h"

namespace handeye::detection {
namespace {

CameraIntrinsics TestCamera() { return test::PinholeCamera(640, 480, 600.0, 600.0, 319.5, 239.5); }

struct View {
  double distance_m, tilt_deg, spin_deg;
};

// Looking at the target centre from `distance_m`, tilted about the target x axis (and a fifth of
// it about y) and spun about the optical axis.
Pose ViewPose(const TargetSpec& target, const View& v) {
  const double d2r = M_PI / 180.0;
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0, 0, v.spin_deg * d2r)) * ExpSO3(Eigen::Vector3d(v.tilt_deg * d2r, 0, 0)) *
                            ExpSO3(Eigen::Vector3d(0, 0.2 * v.tilt_deg * d2r, 0));
  return MakePose(r, Eigen::Vector3d(0.004, -0.003, v.distance_m) - r * target.Centre());
}

struct Case {
  const char* text;
  double tolerance_px;  // largest error of a point against its true projection, noise-free
};

// Largest point errors measured over these views (noise-free renders, the max_error_px property):
// symmetric circle grids 0.092 px, asymmetric 0.065 px (findCirclesGrid's blob centres, averaged
// over its binary thresholds; light-on-dark alike); ChArUco 0.048 px (the saddle of the smoothed
// junction after cornerSubPix, charuco.h); AprilTags 0.0064 px (one 100 mm tag), 0.011 px
// (tag25h9 grid) and 0.014 px (tag36h11 grid, 40 mm tags: 6.7 px code cells at 0.45 m), the
// corners as intersections of the fitted tag edges (apriltag.h). The tolerances keep about
// 1.3-1.8x; the chessboard's (synthetic_test.cpp) are 0.2 px for classic + cornerSubPix and 0.3 px
// for SB.
class TargetView : public ::testing::TestWithParam<std::tuple<Case, View>> {};

TEST_P(TargetView, IdsPointsAndPose) {
  const auto [c, view] = GetParam();
  TargetSpec target;
  std::string why;
  ASSERT_TRUE(ParseTargetSpec(c.text, &target, &why)) << why;
  const CameraIntrinsics camera = TestCamera();
  const Pose truth = ViewPose(target, view);
  sim::ImageRenderOptions o;
  o.colour = false;
  std::mt19937_64 rng(1);
  const cv::Mat image = sim::RenderTargetImage(camera, target, truth, o, rng);
  const CornerDetection det = DetectTargetPoints(image, target);
  ASSERT_TRUE(det.found) << det.reason;
  ASSERT_EQ(det.point_ids.size(), det.corners_px.size());
  if (target.FullGridOnly()) {
    ASSERT_EQ(det.corners_px.size(), static_cast<std::size_t>(target.PointCount()));
  }
  // A target that a half turn maps onto itself may come back turned: the image cannot tell.
  const Pose turned = truth * target.HalfTurn();
  double err[2] = {0, 0};
  for (std::size_t k = 0; k < det.corners_px.size(); ++k) {
    const Eigen::Vector3d p = target.Point(det.point_ids[k]);
    err[0] = std::max(err[0], (det.corners_px[k] - camera.Project(truth * p)).norm());
    err[1] = std::max(err[1], (det.corners_px[k] - camera.Project(turned * p)).norm());
  }
  const bool is_turned = target.HalfTurnSymmetric() && err[1] < err[0];
  const double max_err = is_turned ? err[1] : err[0];
  ::testing::Test::RecordProperty("max_error_px", std::to_string(max_err));
  EXPECT_LT(max_err, c.tolerance_px) << "as detected " << err[0] << " px, turned " << err[1] << " px";
  const TargetPoseEstimate est = EstimateTargetPose(det.corners_px, det.point_ids, target, camera);
  ASSERT_TRUE(est.ok) << est.reason;
  EXPECT_LT(est.reprojection_rms_px, c.tolerance_px);
  // A pose within a few times the point error's effect: 0.05 px over 44 points at 0.5 m.
  EXPECT_TRUE(test::IsNearPose(est.cam_from_target, is_turned ? turned : truth, 0.1, 0.0005));
}

const Case kCases[] = {
    {"circles:7x5:0.03", 0.12},
    {"circles:7x5:0.03:light-on-dark", 0.12},
    {"circles-asym:4x11:0.015", 0.12},
    {"circles-asym:4x11:0.015:light-on-dark", 0.12},
    {"circles-asym:5x8:0.018", 0.12},  // even rows: OpenCV returns its rows out of order
    {"charuco:DICT_5X5_100:7x5:0.03:0.022", 0.07},
    {"charuco:DICT_4X4_50:9x6:0.025:0.018", 0.07},
    {"apriltag:tag36h11:0.1", 0.01},
    {"apriltag:tag36h11:4x3:0.04:0.012", 0.02},
    {"apriltag:tag25h9:3x3:0.045:0.015", 0.02},
};

INSTANTIATE_TEST_SUITE_P(
    Views, TargetView,
    ::testing::Combine(::testing::ValuesIn(kCases),
                       ::testing::Values(View{0.45, 0, 0}, View{0.45, 25, 90}, View{0.5, 35, 180}, View{0.5, -30, 270},
                                         View{0.6, 20, 135}, View{0.4, -15, -45})),
    [](const ::testing::TestParamInfo<TargetView::ParamType>& info) {
      std::string name = std::get<0>(info.param).text;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      const View& v = std::get<1>(info.param);
      auto num = [](double x) { return (x < 0 ? "m" : "") + std::to_string(static_cast<int>(std::lround(std::abs(x)))); };
      return name + "_tilt" + num(v.tilt_deg) + "_spin" + num(v.spin_deg);
    });

}  // namespace
}  // namespace handeye::detection
