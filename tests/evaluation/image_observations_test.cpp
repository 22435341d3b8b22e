// evaluation/image_observations.h: the 180-degree ambiguity of symmetric boards, resolved from the
// robot motion.
#include <gtest/gtest.h>

#include <random>

#include "handeye/evaluation/image_observations.h"
#include "handeye/sim/render.h"
#include "handeye/sim/scene.h"
#include "handeye/test/matchers.h"

namespace handeye::evaluation {
namespace {

TEST(SymmetricBoard, TurnedViewsAreBroughtIntoOneTargetFrame) {
  // An 8x6 board (cols + rows even) maps onto itself under a 180-degree turn, so the detector's
  // canonical order can only fix the handedness: with any roll, some views come back turned.
  // After ResolveSymmetricBoard every pose must be the true one (or the true one turned, the same
  // for all views: the first usable view fixes the frame).
  sim::SceneOptions o;
  o.samples = 8;
  o.board = BoardSpec{8, 6, 0.025};
  std::mt19937_64 rng(31);
  const sim::Scene scene = sim::SynthesizeScene(o, rng);
  io::Dataset dataset;
  std::vector<SampleDetection> samples;
  int turned_by_detector = 0;
  const Eigen::Vector3d far_corner((o.board.cols - 1) * o.board.square_m, (o.board.rows - 1) * o.board.square_m, 0);
  for (const sim::SimSample& s : scene.samples) {
    io::DatasetSample ds;
    ds.id = s.id;
    ds.base_from_flange = s.base_from_flange;
    dataset.samples.push_back(ds);
    const cv::Mat image = sim::RenderBoardImage(o.camera, o.board, s.cam_from_target_true, sim::ImageRenderOptions{}, rng);
    SampleDetection d;
    d.id = s.id;
    d.corners = detection::DetectChessboardHarris(image, o.board);
    ASSERT_TRUE(d.corners.found) << d.corners.reason;
    d.pose = detection::EstimateTargetPose(d.corners.corners_px, o.board, o.camera);
    ASSERT_TRUE(d.pose.ok) << d.pose.reason;
    const Eigen::Vector2d p0 = o.camera.Project(s.cam_from_target_true * Eigen::Vector3d::Zero());
    if ((d.corners.corners_px[0] - p0).norm() > 1.0) ++turned_by_detector;
    samples.push_back(d);
  }
  ASSERT_GT(turned_by_detector, 0) << "no view came back turned: the test would prove nothing";
  ASSERT_LT(turned_by_detector, 8);
  const std::string note = ResolveSymmetricBoard(dataset, TargetSpec::Chessboard(o.board), o.camera, detection::PoseOptions{}, &samples);
  EXPECT_NE(note.find("symmetric"), std::string::npos) << note;
  // The frame of the first view decides; compare every view with the truth in that frame.
  const bool first_turned = (samples[0].corners.corners_px[0] -
                             o.camera.Project(scene.samples[0].cam_from_target_true * Eigen::Vector3d::Zero())).norm() > 1.0;
  Pose turn = Pose::Identity();
  turn.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  turn.translation() = far_corner;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    SCOPED_TRACE("view " + samples[i].id);
    ASSERT_TRUE(samples[i].usable()) << samples[i].reason;
    const Pose expected = first_turned ? Pose(scene.samples[i].cam_from_target_true * turn) : scene.samples[i].cam_from_target_true;
    // Noise-free render: corner errors below 0.05 px give pose errors far below 1 mrad / 1 mm.
    EXPECT_TRUE(test::IsNearPose(samples[i].pose.cam_from_target, expected, 1e-3, 1e-3));
  }
}

}  // namespace
}  // namespace handeye::evaluation
