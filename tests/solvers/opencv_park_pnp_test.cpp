// Is OpenCV's Park in the Monte Carlo comparison (reprojection_monte_carlo_test.cpp) fed the poses
// an OpenCV user would get? That test gives it the first-order PnP pose of the noisy pixels
// (sim/pnp_noise.h: one Gauss-Newton step of the pixel noise from the true pose). A user calls
// cv::solvePnP with its default flag, SOLVEPNP_ITERATIVE (DLT/homography start, then
// Levenberg-Marquardt on the reprojection error), on the same pixels. Here, on the seed 000 set-up
// (sim::SynthesizeYang2025, 20 views, 0.3 px, 200 trials, as there): the two poses of every image
// and OpenCV's Park on each set. docs/METHOD_REPROJECTION.md quotes the printed numbers with:
//   build/tests/solvers/test_solvers_opencv_park_pnp
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <random>

#include "handeye/sim/corners.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/baselines.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// cv::solvePnP with every default (SOLVEPNP_ITERATIVE, no initial guess).
Pose OpenCvDefaultPnp(const CornerDataset& data, const CornerSample& s) {
  const cv::Matx33d k(data.camera.fx_px, 0, data.camera.cx_px, 0, data.camera.fy_px, data.camera.cy_px, 0, 0, 1);
  std::vector<double> dist(data.camera.distortion.begin(), data.camera.distortion.end());
  std::vector<cv::Point3d> obj;
  for (const Eigen::Vector3d& q : data.points_in_target) obj.emplace_back(q.x(), q.y(), q.z());
  std::vector<cv::Point2d> img;
  for (const Eigen::Vector2d& u : s.corners_px) img.emplace_back(u.x(), u.y());
  cv::Vec3d rvec, tvec;
  EXPECT_TRUE(cv::solvePnP(obj, img, k, dist, rvec, tvec));
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d re;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) re(i, j) = r(i, j);
  return MakePose(re, Eigen::Vector3d(tvec[0], tvec[1], tvec[2]));
}

struct Rms {
  double rot_sq = 0.0, trans_sq = 0.0;
  int n = 0;
  void Add(const Pose& estimate, const Pose& truth) {
    const double r = RotationDistanceRad(estimate, truth) * kRadToDeg, t = TranslationDistanceM(estimate, truth);
    rot_sq += r * r;
    trans_sq += t * t;
    ++n;
  }
  double RotDeg() const { return std::sqrt(rot_sq / n); }
  double TransM() const { return std::sqrt(trans_sq / n); }
};

// The fast smoke case of the Monte Carlo below: one scene (20 images). The gap between the two
// poses of an image is second order in the pixel noise (0.4-0.5 % of the PnP error in the Monte
// Carlo), so over one scene's 20 images its RMS is far below a tenth of the PnP error's.
TEST(OpenCvParkPnp, OneSceneFirstOrderPosesAreOpenCvsToSecondOrder) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options scene_options;
  scene_options.outlier_count = 0;
  scene_options.test_samples = 0;
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(scene_options, rng);
  const CornerDataset data = sim::Yang2025Corners(scene);
  Rms pnp, gap;
  std::vector<PoseSample> opencv;
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    const CornerSample& s = data.samples[i];
    const Pose p = OpenCvDefaultPnp(data, s);
    pnp.Add(s.cam_from_target, *scene.train_true[i].cam_from_target);
    gap.Add(p, s.cam_from_target);
    opencv.push_back({s.id, s.base_from_flange, p});
  }
  EXPECT_LT(gap.RotDeg(), 0.1 * pnp.RotDeg());
  EXPECT_LT(gap.TransM(), 0.1 * pnp.TransM());
  EXPECT_TRUE(SolveOpenCv(opencv, OpenCvMethod::kPark).usable());
}

TEST(OpenCvParkPnp, FirstOrderPosesAreThePosesOfOpenCvsDefaultSolvePnP) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options scene_options;
  scene_options.outlier_count = 0;
  scene_options.test_samples = 0;
  Rms pnp_first_order, pnp_opencv, park_first_order, park_opencv, gap;
  for (int trial = 0; trial < 200; ++trial) {
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025(scene_options, rng);
    const CornerDataset data = sim::Yang2025Corners(scene);
    std::vector<PoseSample> first_order, opencv;
    for (std::size_t i = 0; i < data.samples.size(); ++i) {
      const CornerSample& s = data.samples[i];
      const Pose p = OpenCvDefaultPnp(data, s);
      const Pose& truth = *scene.train_true[i].cam_from_target;
      pnp_first_order.Add(s.cam_from_target, truth);
      pnp_opencv.Add(p, truth);
      gap.Add(p, s.cam_from_target);
      first_order.push_back({s.id, s.base_from_flange, s.cam_from_target});
      opencv.push_back({s.id, s.base_from_flange, p});
    }
    const HandEyeResult a = SolveOpenCv(first_order, OpenCvMethod::kPark);
    const HandEyeResult b = SolveOpenCv(opencv, OpenCvMethod::kPark);
    ASSERT_TRUE(a.usable() && b.usable()) << a.message << b.message;
    park_first_order.Add(a.flange_from_cam, scene.flange_from_cam);
    park_opencv.Add(b.flange_from_cam, scene.flange_from_cam);
  }
  std::cout << std::fixed << std::setprecision(5)
            << "                                   rot RMS deg   trans RMS mm\n"
            << "PnP error, first-order pose        " << pnp_first_order.RotDeg() << "       " << 1e3 * pnp_first_order.TransM() << "\n"
            << "PnP error, cv::solvePnP default    " << pnp_opencv.RotDeg() << "       " << 1e3 * pnp_opencv.TransM() << "\n"
            << "solvePnP - first-order (RMS)       " << gap.RotDeg() << "       " << 1e3 * gap.TransM() << "\n"
            << "opencv-park on first-order poses   " << park_first_order.RotDeg() << "       " << 1e3 * park_first_order.TransM() << "\n"
            << "opencv-park on solvePnP poses      " << park_opencv.RotDeg() << "       " << 1e3 * park_opencv.TransM() << "\n";
  // The two poses of an image differ by the second-order terms of the pixel noise (0.3 px on a
  // board a few hundred px wide: ~1e-3 relative), far below the PnP error itself: the RMS gap
  // under 10 % of the PnP error (measured: 0.5 % in rotation, 0.4 % in translation).
  EXPECT_LT(gap.RotDeg(), 0.1 * pnp_first_order.RotDeg());
  EXPECT_LT(gap.TransM(), 0.1 * pnp_first_order.TransM());
  // So Park's error on the two sets is the same to that order: the RMS over the same 200 trials
  // within 2 % (paired: the trials' noise is common; measured: within 0.1 %).
  EXPECT_NEAR(park_opencv.RotDeg() / park_first_order.RotDeg(), 1.0, 0.02);
  EXPECT_NEAR(park_opencv.TransM() / park_first_order.TransM(), 1.0, 0.02);
}

}  // namespace
}  // namespace handeye
