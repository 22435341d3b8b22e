// Detection on chessboard images rendered here at a known pose: corner accuracy, canonical corner
// order (no 180-degree flips) and the PnP pose.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "handeye/detection/chessboard.h"
#include "handeye/detection/intrinsics.h"
#include "handeye/detection/target_pose.h"
#include "handeye/test/cameras.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"

#include <opencv2/imgcodecs.hpp>

namespace handeye::detection {
namespace {

constexpr double kDark = 30, kLight = 220, kBackground = 120;

CameraIntrinsics TestCamera() { return test::PinholeCamera(640, 480, 600.0, 600.0, 319.5, 239.5); }

// Analytic rendering of a printed board (pinhole camera, no distortion), 8x8 supersampled per
// pixel. Squares: index i = floor(x / s) + 1 in [0, cols], j likewise in [0, rows]; square (i, j)
// is dark when i + j is even, so the square between corners 0, 1, cols, cols + 1 (i = j = 1) is
// dark, the convention of chessboard.h. A white margin of one square surrounds the board, then a
// grey background.
cv::Mat RenderBoard(const BoardSpec& board, const CameraIntrinsics& camera,
                    const Pose& cam_from_target) {
  // Pixel -> target plane: inverse of the homography K [r1 r2 t].
  Eigen::Matrix3d h;
  h.col(0) = cam_from_target.linear().col(0);
  h.col(1) = cam_from_target.linear().col(1);
  h.col(2) = cam_from_target.translation();
  const Eigen::Matrix3d plane_from_pixel = (camera.K() * h).inverse();
  const double s = board.square_m;
  constexpr int kSub = 8;
  cv::Mat image(camera.height_px, camera.width_px, CV_8U);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      double sum = 0;
      for (int a = 0; a < kSub; ++a) {
        for (int b = 0; b < kSub; ++b) {
          const Eigen::Vector3d q =
              plane_from_pixel * Eigen::Vector3d(u + (b + 0.5) / kSub - 0.5,
                                                 v + (a + 0.5) / kSub - 0.5, 1.0);
          const double x = q.x() / q.z(), y = q.y() / q.z();
          const int i = static_cast<int>(std::floor(x / s)) + 1;
          const int j = static_cast<int>(std::floor(y / s)) + 1;
          double value = kBackground;
          if (i >= 0 && i <= board.cols && j >= 0 && j <= board.rows) {
            value = (i + j) % 2 == 0 ? kDark : kLight;
          } else if (i >= -1 && i <= board.cols + 1 && j >= -1 && j <= board.rows + 1) {
            value = kLight;
          }
          sum += value;
        }
      }
      image.at<unsigned char>(v, u) = cv::saturate_cast<unsigned char>(sum / (kSub * kSub));
    }
  }
  return image;
}

// Looking at the board centre from `distance_m`, tilted by `tilt_deg` about the target x axis and
// spun by `spin_deg` about the optical axis.
Pose ViewPose(const BoardSpec& board, double distance_m, double tilt_deg, double spin_deg) {
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0, 0, spin_deg * M_PI / 180.0)) *
                            ExpSO3(Eigen::Vector3d(tilt_deg * M_PI / 180.0, 0, 0)) *
                            ExpSO3(Eigen::Vector3d(0, 0.2 * tilt_deg * M_PI / 180.0, 0));
  return MakePose(r, Eigen::Vector3d(0.004, -0.003, distance_m) - r * board.Centre());
}

// First-order worst-case bound on the pose error caused by corner errors of at most `corner_px`
// each (Euclidean): |d theta| <= ||J+_rot|| * sqrt(N) * corner_px, and the same for t, with J the
// Jacobian of the 2N projections with respect to (rotation vector, translation), by central
// differences.
void PoseErrorBound(const BoardSpec& board, const CameraIntrinsics& camera, const Pose& pose,
                    double corner_px, double* rot_rad, double* trans_m) {
  const std::vector<Eigen::Vector3d> pts = board.CornersInTarget();
  const int n = static_cast<int>(pts.size());
  Eigen::MatrixXd j(2 * n, 6);
  for (int k = 0; k < 6; ++k) {
    const double step = 1e-6;
    Pose plus = pose, minus = pose;
    if (k < 3) {
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      w(k) = step;
      plus.linear() = ExpSO3(w) * pose.linear();
      minus.linear() = ExpSO3(-w) * pose.linear();
    } else {
      plus.translation()(k - 3) += step;
      minus.translation()(k - 3) -= step;
    }
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d d =
          (camera.Project(plus * pts[static_cast<std::size_t>(i)]) -
           camera.Project(minus * pts[static_cast<std::size_t>(i)])) / (2 * step);
      j(2 * i, k) = d.x();
      j(2 * i + 1, k) = d.y();
    }
  }
  const Eigen::MatrixXd pinv = j.completeOrthogonalDecomposition().pseudoInverse();
  const double du = std::sqrt(static_cast<double>(n)) * corner_px;
  *rot_rad = Eigen::JacobiSVD<Eigen::MatrixXd>(pinv.topRows(3)).singularValues()(0) * du;
  *trans_m = Eigen::JacobiSVD<Eigen::MatrixXd>(pinv.bottomRows(3)).singularValues()(0) * du;
}

// Corner tolerance on the rendered (8-bit, 8x8 supersampled) images. Measured max error per view
// on these views: classic + cornerSubPix 0.06-0.14 px, SB 0.06-0.23 px; the bounds keep ~1.4x.
constexpr double kClassicCornerTolPx = 0.2;
constexpr double kSbCornerTolPx = 0.3;
constexpr double kCornerTolPx = kClassicCornerTolPx;

struct View {
  double distance_m, tilt_deg, spin_deg;
};

class SyntheticView : public ::testing::TestWithParam<std::tuple<Detector, View>> {};

TEST_P(SyntheticView, CornersOrderAndPose) {
  const auto [detector, view] = GetParam();
  const BoardSpec board{9, 6, 0.025};
  const CameraIntrinsics camera = TestCamera();
  const Pose truth = ViewPose(board, view.distance_m, view.tilt_deg, view.spin_deg);
  const cv::Mat image = RenderBoard(board, camera, truth);
  DetectorOptions options;
  options.detector = detector;
  const CornerDetection det = DetectChessboard(image, board, options);
  ASSERT_TRUE(det.found) << det.reason;
  EXPECT_TRUE(det.reason.empty());
  EXPECT_EQ(det.detector, detector == Detector::kSectorBased ? "sb" : "classic");
  ASSERT_EQ(det.corners_px.size(), 54u);
  const std::vector<Eigen::Vector3d> pts = board.CornersInTarget();
  double max_err = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
    max_err = std::max(max_err, (det.corners_px[k] - camera.Project(truth * pts[k])).norm());
  const double tol_px = detector == Detector::kSectorBased ? kSbCornerTolPx : kClassicCornerTolPx;
  EXPECT_LT(max_err, tol_px) << "corner 0 at " << det.corners_px[0].transpose()
                                   << ", expected " << camera.Project(truth * pts[0]).transpose();

  const TargetPoseEstimate est = EstimateTargetPose(det.corners_px, board, camera);
  ASSERT_TRUE(est.ok) << est.reason;
  double rot_tol = 0, trans_tol = 0;
  PoseErrorBound(board, camera, truth, tol_px, &rot_tol, &trans_tol);
  EXPECT_TRUE(test::IsNearPose(est.cam_from_target, truth, rot_tol, trans_tol));
  EXPECT_LT(est.reprojection_rms_px, tol_px);
}

INSTANTIATE_TEST_SUITE_P(
    Views, SyntheticView,
    ::testing::Combine(::testing::Values(Detector::kClassic, Detector::kSectorBased),
                       // Spins cover all four quadrants, so a 180-degree (or mirrored) corner
                       // order from either detector would show up as a pi rotation error.
                       ::testing::Values(View{0.45, 0, 0}, View{0.45, 25, 90}, View{0.5, 35, 180},
                                         View{0.5, -30, 270}, View{0.6, 20, 135},
                                         View{0.4, -15, -45})),
    [](const ::testing::TestParamInfo<SyntheticView::ParamType>& info) {
      const View& v = std::get<1>(info.param);
      auto num = [](double x) {
        return (x < 0 ? "m" : "") + std::to_string(static_cast<int>(std::lround(std::abs(x))));
      };
      return std::string(ToString(std::get<0>(info.param))) + "_d" + num(100 * v.distance_m) +
             "cm_tilt" + num(v.tilt_deg) + "_spin" + num(v.spin_deg);
    });

TEST(SyntheticDetection, AcceptsColour16BitAndFloatImages) {
  const BoardSpec board{9, 6, 0.025};
  const CameraIntrinsics camera = TestCamera();
  const cv::Mat gray = RenderBoard(board, camera, ViewPose(board, 0.5, 20, 30));
  const CornerDetection ref = DetectChessboard(gray, board);
  ASSERT_TRUE(ref.found) << ref.reason;
  cv::Mat bgr, bgra, gray16, gray32;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(gray, bgra, cv::COLOR_GRAY2BGRA);
  gray.convertTo(gray16, CV_16U, 257.0);  // 0..255 -> 0..65535
  gray.convertTo(gray32, CV_32F, 1.0 / 255.0);
  for (const cv::Mat& image : {bgr, bgra, gray16, gray32}) {
    SCOPED_TRACE("type " + cv::typeToString(image.type()));
    const CornerDetection det = DetectChessboard(image, board);
    ASSERT_TRUE(det.found) << det.reason;
    ASSERT_EQ(det.corners_px.size(), ref.corners_px.size());
    for (std::size_t k = 0; k < det.corners_px.size(); ++k)
      ASSERT_LT((det.corners_px[k] - ref.corners_px[k]).norm(), 0.02) << "corner " << k;
  }
}

TEST(SyntheticDetection, LargeImageIsDownscaledForTheClassicSearch) {
  // 2560x1600 px: the classic search runs on a 1280 px copy, cornerSubPix at full resolution
  // must still give the rendered corners.
  const BoardSpec board{9, 6, 0.025};
  CameraIntrinsics camera = TestCamera();
  camera.width_px = 2560;
  camera.height_px = 1600;
  camera.fx_px = camera.fy_px = 2400;
  camera.cx_px = 1279.5;
  camera.cy_px = 799.5;
  const Pose truth = ViewPose(board, 0.5, 20, 10);
  const cv::Mat image = RenderBoard(board, camera, truth);
  DetectorOptions options;
  options.detector = Detector::kClassic;
  options.classic_max_dimension_px = 1280;
  const CornerDetection det = DetectChessboard(image, board, options);
  ASSERT_TRUE(det.found) << det.reason;
  const std::vector<Eigen::Vector3d> pts = board.CornersInTarget();
  for (std::size_t k = 0; k < pts.size(); ++k)
    ASSERT_LT((det.corners_px[k] - camera.Project(truth * pts[k])).norm(), kCornerTolPx)
        << "corner " << k;
}

TEST(SyntheticDetection, CalibrateIntrinsicsRecoversTheCamera) {
  const BoardSpec board{9, 6, 0.025};
  const CameraIntrinsics camera = TestCamera();
  const std::string dir = test::ScratchDir("detection_synthetic_intrinsics");
  const View views[] = {{0.45, 30, 0}, {0.5, -30, 20}, {0.5, 25, 100}, {0.55, -20, 200},
                        {0.4, 35, -60}, {0.6, 10, 45}};
  std::vector<ImageInput> inputs;
  for (std::size_t i = 0; i < std::size(views); ++i) {
    const View& v = views[i];
    const std::string path = dir + "/view" + std::to_string(i) + ".png";
    ASSERT_TRUE(cv::imwrite(path, RenderBoard(board, camera, ViewPose(board, v.distance_m,
                                                                      v.tilt_deg, v.spin_deg))));
    inputs.push_back({"view" + std::to_string(i), path});
  }
  inputs.push_back({"missing", dir + "/missing.png"});
  IntrinsicsOptions options;
  options.fix_k3 = true;
  options.zero_tangential = true;
  const IntrinsicsResult result = CalibrateIntrinsics(inputs, board, options);
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_EQ(result.used_ids.size(), std::size(views));
  ASSERT_EQ(result.dropped.size(), 1u);
  EXPECT_EQ(result.dropped[0].first, "missing");
  EXPECT_EQ(result.per_image_rms_px.size(), std::size(views));
  EXPECT_EQ(result.camera.width_px, 640);
  EXPECT_EQ(result.camera.height_px, 480);
  // Corner errors of ~0.02 px over 6 views pin the focal length to well under 0.1 %.
  EXPECT_NEAR(result.camera.fx_px, camera.fx_px, 0.6);
  EXPECT_NEAR(result.camera.fy_px, camera.fy_px, 0.6);
  EXPECT_NEAR(result.camera.cx_px, camera.cx_px, 1.0);
  EXPECT_NEAR(result.camera.cy_px, camera.cy_px, 1.0);
  EXPECT_LT(std::abs(result.camera.distortion[0]), 0.01);
  EXPECT_LT(result.rms_px, kCornerTolPx);
}

}  // namespace
}  // namespace handeye::detection
