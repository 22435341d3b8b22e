// Four-point TCP calibration (seed 000 section 5.2): exact on noise-free poses, residuals of the
// order of the touch error, degenerate when the rotations share one axis, invalid input named.
#include "handeye/solvers/tcp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handeye/sim/random.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// The paper's tool offset (t_E^T, mm) and a point on the table.
const Eigen::Vector3d kTipInFlange(-0.018064, -0.017196, 0.068436);
const Eigen::Vector3d kPointInBase(0.45, -0.05, 0.02);

// Flange poses touching kPointInBase with the tip, tilted by up to max_tilt_deg about random axes
// (fixed_axis: all about that one axis).
std::vector<Pose> TouchPoses(int n, double max_tilt_deg, std::mt19937_64& rng,
                             const Eigen::Vector3d* fixed_axis = nullptr) {
  std::vector<Pose> poses;
  const Eigen::Matrix3d down = ExpSO3(Eigen::Vector3d(3.14159265358979323846, 0, 0));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d axis = fixed_axis ? *fixed_axis : sim::RandomUnitVector(rng);
    const double angle = sim::UniformReal(rng, -max_tilt_deg, max_tilt_deg) * kDegToRad;
    const Eigen::Matrix3d r = down * ExpSO3(axis * angle);
    poses.push_back(MakePose(r, kPointInBase - r * kTipInFlange));
  }
  return poses;
}

TEST(Tcp, RecoversNoiseFreeToMachinePrecision) {
  std::mt19937_64 rng(test::TestSeed());
  for (int n : {4, 10}) {
    const TcpResult r = SolveTcp(TouchPoses(n, 30.0, rng));
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_LT((r.p_in_flange - kTipInFlange).norm(), 1e-12);
    EXPECT_LT((r.p_in_base - kPointInBase).norm(), 1e-12);
    ASSERT_EQ(r.residuals_m.size(), static_cast<std::size_t>(n));
    for (double e : r.residuals_m) EXPECT_LT(e, 1e-12);
    EXPECT_LT(r.spread_m, 1e-12);
    EXPECT_GT(r.rotation_spread_deg, 5.0);
  }
}

TEST(Tcp, ResidualIsOfTheOrderOfTheTouchError) {
  // A touch error of sigma = 0.1 mm per axis on the flange position. The residual RMS of a
  // 6-parameter fit to 3n = 30 equations is sigma * sqrt(1 - 6/30) * sqrt(3) = 0.155 mm in
  // expectation.
  std::mt19937_64 rng(test::TestSeed());
  const double sigma_m = 1e-4;
  double rms_sum = 0.0;
  const int trials = 50;
  for (int t = 0; t < trials; ++t) {
    std::vector<Pose> poses = TouchPoses(10, 30.0, rng);
    for (Pose& p : poses) p.translation() += sigma_m * sim::StandardNormal3(rng);
    const TcpResult r = SolveTcp(poses);
    ASSERT_TRUE(r.usable()) << r.message;
    rms_sum += r.rms_m;
    EXPECT_GE(r.spread_m, r.rms_m);
    EXPECT_LT((r.p_in_flange - kTipInFlange).norm(), 20 * sigma_m);
  }
  EXPECT_NEAR(rms_sum / trials, sigma_m * std::sqrt(3.0 * 0.8), 0.2 * sigma_m);
}

TEST(Tcp, RotationsAboutOneAxisAreDegenerate) {
  std::mt19937_64 rng(test::TestSeed());
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 0.3, 1.0).normalized();
  const TcpResult r = SolveTcp(TouchPoses(8, 40.0, rng, &axis));
  EXPECT_EQ(r.status, SolveStatus::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("do not span"), std::string::npos) << r.message;
  EXPECT_LT(r.rotation_spread_deg, 1e-5);
  EXPECT_FALSE(r.usable());
}

TEST(Tcp, BadInputIsInvalidNamingThePose) {
  std::mt19937_64 rng(test::TestSeed());
  std::vector<Pose> poses = TouchPoses(6, 30.0, rng);
  EXPECT_EQ(SolveTcp({poses[0], poses[1], poses[2]}).status, SolveStatus::kInvalidInput);
  std::vector<Pose> bad = poses;
  bad[3].translation().x() = std::nan("");
  TcpResult r = SolveTcp(bad);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("pose 3"), std::string::npos) << r.message;
  bad = poses;
  bad[2].linear()(0, 1) += 1e-3;
  r = SolveTcp(bad);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("pose 2"), std::string::npos) << r.message;
  TcpOptions o;
  o.min_poses = 2;
  EXPECT_EQ(SolveTcp(poses, o).status, SolveStatus::kInvalidInput);
}

}  // namespace
}  // namespace handeye
