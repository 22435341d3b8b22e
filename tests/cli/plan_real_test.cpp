// `handeye plan --next 3` on every real recording of ../shared/datasets (the facts the files do not
// say in an overlay dataset.yaml, as cli/convention_check_real): it runs, and each proposed pose
// lies inside the recorded workspace and keeps the target in view. Both are checked here from the
// recording itself, not from the planner's own tests: the flange position inside the convex hull of
// every recorded flange position (non-negative least squares over the simplex), the orientation
// inside the recorded per-axis range about the mean, and, at the estimate plan.json records, every
// target point in front of the camera and inside the image (10 px border) when the intrinsics are
// known, else within the field of view the recorded points show, at a distance the recording shows.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <filesystem>

#include "cli_helpers.h"
#include "handeye/io/camera_files.h"
#include "handeye/io/dataset.h"
#include "handeye/test/datasets.h"
#include "handeye/test/recordings.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

using test::Recording;
using test::Recordings;

std::string Overlay(const std::string& src, const Recording& r) {
  const std::string dir = test::ScratchDir(std::string("plan_overlay_") + r.name);
  for (const auto& e : fs::directory_iterator(src)) fs::create_symlink(e.path(), fs::path(dir) / e.path().filename());
  if (*r.manifest) test::WriteText(dir + "/dataset.yaml", r.manifest);
  if (std::string(r.name) == "rwhe-kuka1") test::WriteText(dir + "/intrinsics.yaml", test::RwheKuka1Intrinsics());
  return dir;
}

Pose MatrixPose(const nlohmann::json& m) {
  Pose p = Pose::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) p.matrix()(r, c) = m.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
  return p;
}

// min |sum w_k x_k - p| over the simplex: Lawson-Hanson non-negative least squares with the sum as a
// heavily weighted extra row.
double DistanceToHull(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  Eigen::MatrixXd a(4, n);
  for (int k = 0; k < n; ++k) a.col(k) << points[static_cast<std::size_t>(k)], 1e4;
  Eigen::Vector4d b;
  b << p, 1e4;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  std::vector<bool> free(static_cast<std::size_t>(n), false);
  for (int outer = 0; outer < 10 * n; ++outer) {
    const Eigen::VectorXd g = a.transpose() * (b - a * w);
    int best = -1;
    for (int k = 0; k < n; ++k)
      if (!free[static_cast<std::size_t>(k)] && g(k) > 1e-12 && (best < 0 || g(k) > g(best))) best = k;
    if (best < 0) break;
    free[static_cast<std::size_t>(best)] = true;
    for (int inner = 0; inner < 10 * n; ++inner) {
      std::vector<int> f;
      for (int k = 0; k < n; ++k)
        if (free[static_cast<std::size_t>(k)]) f.push_back(k);
      Eigen::MatrixXd af(4, static_cast<Eigen::Index>(f.size()));
      for (std::size_t c = 0; c < f.size(); ++c) af.col(static_cast<Eigen::Index>(c)) = a.col(f[c]);
      const Eigen::VectorXd z = af.completeOrthogonalDecomposition().solve(b);
      if ((z.array() > 0).all()) {
        w.setZero();
        for (std::size_t c = 0; c < f.size(); ++c) w(f[c]) = z(static_cast<Eigen::Index>(c));
        break;
      }
      double alpha = 1.0;
      for (std::size_t c = 0; c < f.size(); ++c)
        if (z(static_cast<Eigen::Index>(c)) <= 0) alpha = std::min(alpha, w(f[c]) / (w(f[c]) - z(static_cast<Eigen::Index>(c))));
      for (std::size_t c = 0; c < f.size(); ++c) {
        w(f[c]) += alpha * (z(static_cast<Eigen::Index>(c)) - w(f[c]));
        if (w(f[c]) <= 1e-15) {
          w(f[c]) = 0.0;
          free[static_cast<std::size_t>(f[c])] = false;
        }
      }
    }
  }
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) x += w(k) / w.sum() * points[static_cast<std::size_t>(k)];
  return (x - p).norm();
}

TEST(PlanReal, NextThreePosesAreInTheRecordedWorkspaceWithTheTargetInView) {
  for (const Recording& r : Recordings()) {
    SCOPED_TRACE(r.name);
    HANDEYE_REQUIRE_SHARED_DATASET(src, r.name);
    const std::string dir = Overlay(src, r);
    const std::string out = test::ScratchDir(std::string("plan_real_") + r.name) + "/next";
    const test::CliRun run = RunCli({"plan", "--next", "3", "--dataset", dir, "--out", out});
    ASSERT_EQ(run.code, 0) << run.out << run.err;
    std::cout << r.name << ":\n" << run.out;
    const nlohmann::json plan = test::ReadJson(out + "/plan.json");
    ASSERT_EQ(plan.at("poses").size(), 3u);
    const io::Dataset ds = io::LoadDataset(dir);
    const bool in_hand = ds.setup == Setup::kEyeInHand;
    // The workspace from the recording.
    std::vector<Eigen::Vector3d> positions;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (const io::DatasetSample& s : ds.samples) {
      positions.push_back(s.base_from_flange.translation());
      sum += s.base_from_flange.linear();
    }
    const Eigen::Matrix3d mean = ProjectToSO3(sum);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(10), hi = Eigen::Vector3d::Constant(-10);
    for (const io::DatasetSample& s : ds.samples) {
      const Eigen::Vector3d w = LogSO3(mean.transpose() * s.base_from_flange.linear());
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
    // The view: the estimate and the target's points the plan was evaluated at.
    const Pose x = MatrixPose(plan.at("estimate").at("hand_from_cam"));
    std::vector<Eigen::Vector3d> points;
    for (const auto& p : plan.at("target_points_in_world")) points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
    ASSERT_GE(points.size(), 4u);
    std::optional<CameraIntrinsics> camera;
    if (*r.camera) camera = io::ReadCameraFile(dir + "/" + r.camera);
    // Without intrinsics: the field of view the recorded views show (the points at the estimate,
    // seen from every recorded station that observed points).
    double max_tan_x = 0, max_tan_y = 0;
    for (const io::DatasetSample& s : ds.samples) {
      if (s.points.empty()) continue;
      const Pose cam_from_world = x.inverse() * (in_hand ? s.base_from_flange.inverse() : s.base_from_flange);
      for (const Eigen::Vector3d& q : points) {
        const Eigen::Vector3d c = cam_from_world * q;
        max_tan_x = std::max(max_tan_x, std::abs(c.x() / c.z()));
        max_tan_y = std::max(max_tan_y, std::abs(c.y() / c.z()));
      }
    }
    for (const auto& pose : plan.at("poses")) {
      const Pose t = MatrixPose(pose.at("base_from_flange"));
      SCOPED_TRACE(pose.at("id").get<std::string>());
      EXPECT_LT(DistanceToHull(t.translation(), positions), 1e-6);
      const Eigen::Vector3d w = LogSO3(mean.transpose() * t.linear());
      EXPECT_TRUE(((w.array() >= lo.array() - 1e-9) && (w.array() <= hi.array() + 1e-9)).all()) << w.transpose();
      const Pose cam_from_world = x.inverse() * (in_hand ? t.inverse() : t);
      for (const Eigen::Vector3d& q : points) {
        const Eigen::Vector3d c = cam_from_world * q;
        ASSERT_GT(c.z(), 0.0);
        if (camera) {
          const Eigen::Vector2d u = camera->Project(c);
          EXPECT_GE(std::min({u.x(), u.y(), camera->width_px - 1.0 - u.x(), camera->height_px - 1.0 - u.y()}), 10.0 - 1e-9);
        } else {
          EXPECT_LE(std::abs(c.x() / c.z()), max_tan_x + 1e-9);
          EXPECT_LE(std::abs(c.y() / c.z()), max_tan_y + 1e-9);
        }
      }
    }
  }
}

}  // namespace
}  // namespace handeye
