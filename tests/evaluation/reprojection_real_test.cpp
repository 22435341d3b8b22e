// The reprojection method on the real recordings in ../shared/datasets: its k-fold
// prediction error (lib/evaluation/crossval.h: calibrate on 4/5 of the images, predict every board
// corner of the held-out images in the world frame, distance to the mean of the training
// predictions) against that of the best pose-based baseline (OpenCV's five, ViSP, our tsai and
// park) on the same folds. The criterion is "no worse": met on the Panda and Franka recordings,
// not on the RWHE one (margins below). The AX = ZB methods (robot-world, opencv-shah, opencv-li:
// MethodInfo::estimates_target_mount) are printed beside and not among those baselines: they fit
// the absolute poses, the quantity this metric predicts, and robot-world predicts better than
// reprojection on the Panda and RWHE recordings (docs/METHOD_REPROJECTION.md, "Real data"). Every method sees the same detections: the corners of the
// images (reprojection) and the PnP poses of the same corners (every other method and the metric).
// The printed table is quoted in docs/METHOD_REPROJECTION.md with this command:
//   build/tests/evaluation/test_evaluation_reprojection_real
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>
#include <map>

#include "handeye/solvers/reprojection_options.h"
#include "handeye/evaluation/crossval.h"
#include "handeye/evaluation/observations.h"
#include "handeye/io/dataset.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/budget.h"
#include "handeye/test/datasets.h"
#include "handeye/test/recordings.h"

namespace handeye {
namespace {

struct Case {
  const char* name;
  io::LoadOptions load;
  bool calibrate_intrinsics;
};

// `margin`: the factor over the best baseline's RMS that reprojection's RMS may reach (1 = no
// worse; see the tests below for where the criterion holds and where it does not).
void CheckDataset(const std::string& dir, const Case& c, double margin) {
  const io::Dataset dataset = io::LoadDataset(dir, c.load);
  evaluation::ObservationOptions obs_options;
  obs_options.from_images = true;
  obs_options.calibrate_intrinsics = c.calibrate_intrinsics;
  const evaluation::Observations obs = evaluation::BuildObservations(dataset, obs_options);
  const evaluation::CornerObservations corners = evaluation::CornersFromImages(obs, dataset.target);
  const evaluation::FixedPointObservations fp =
      evaluation::FixedPointsFromTargetPoses(obs, dataset.target);
  ASSERT_GE(corners.data.samples.size(), 5u);
  std::map<std::string, const CornerSample*> by_id;
  for (const CornerSample& s : corners.data.samples) by_id[s.id] = &s;

  SolverOptions options;
  options.setup = dataset.setup;
  std::map<std::string, evaluation::CrossValidationResult> cv;
  for (const MethodInfo& m : Methods()) {
    evaluation::PointSolver solve;
    if (m.input == MethodInput::kTargetPoses) {
      solve = [&m](const std::vector<FixedPointSample>& train, const SolverOptions& o) {
        std::vector<PoseSample> poses;
        for (const FixedPointSample& s : train)
          poses.push_back({s.id, s.base_from_flange, *s.cam_from_target});
        return m.solve(poses, o);
      };
    } else if (m.input == MethodInput::kCorners) {
      solve = [&m, &corners, &by_id](const std::vector<FixedPointSample>& train,
                                     const SolverOptions& o) {
        CornerDataset subset{corners.data.camera, corners.data.points_in_target, {}};
        for (const FixedPointSample& s : train) subset.samples.push_back(*by_id.at(s.id));
        return m.solve_corners(subset, o);
      };
    } else {
      continue;
    }
    cv[m.name] = evaluation::CrossValidate(fp.samples, solve, options);
    if (m.input == MethodInput::kCorners && !test::kSanitized) {
      // Variants, reported for the docs: the robot poses taken as exact (pixel noise only),
      // refined intrinsics, and a Huber loss. Nothing is asserted on them, so the instrumented
      // build (test/budget.h), where each costs minutes, leaves them out.
      SolverOptions variant = options;
      variant.reprojection->robot_noise = false;
      cv["reprojection-exact-robot"] = evaluation::CrossValidate(fp.samples, solve, variant);
      variant = options;
      variant.reprojection->refine_intrinsics = true;
      cv["reprojection+intrinsics"] = evaluation::CrossValidate(fp.samples, solve, variant);
      variant = options;
      variant.reprojection->loss = RobustLoss::kHuber;
      cv["reprojection+huber"] = evaluation::CrossValidate(fp.samples, solve, variant);
    }
  }
  std::cout << c.name << " (" << fp.samples.size() << " images, 5-fold):\n";
  for (const auto& [name, r] : cv) {
    std::cout << "  " << std::left << std::setw(18) << name << std::right << std::fixed
              << std::setprecision(3);
    if (r.ok)
      std::cout << " mean " << 1e3 * r.mean_m << " mm, rms " << 1e3 * r.rms_m << " mm, max "
                << 1e3 * r.max_m << " mm\n";
    else
      std::cout << " " << r.message << "\n";
  }
  const evaluation::CrossValidationResult& ml = cv.at("reprojection");
  ASSERT_TRUE(ml.ok) << ml.message;
  EXPECT_EQ(ml.failed_folds, 0);
  double best = std::numeric_limits<double>::infinity();
  std::string best_name;
  for (const auto& [name, r] : cv) {
    if (name.rfind("reprojection", 0) == 0 || !r.ok || r.failed_folds > 0) continue;
    const MethodInfo* method = FindMethod(name);
    if (method != nullptr && method->estimates_target_mount) continue;  // AX = ZB: printed only
    if (r.rms_m < best) {
      best = r.rms_m;
      best_name = name;
    }
  }
  ASSERT_FALSE(best_name.empty());
  ::testing::Test::RecordProperty(std::string(c.name) + "_reprojection_rms_mm", std::to_string(1e3 * ml.rms_m));
  ::testing::Test::RecordProperty(std::string(c.name) + "_best_baseline", best_name);
  EXPECT_LE(ml.rms_m, margin * best) << "best baseline: " << best_name;
  // Paired per held-out image (crossval.h, ComparePerSample): the difference of the images' mean
  // squared errors and its standard error over the images. Not significantly worse than the best
  // baseline: the mean difference below 2 standard errors (a one-sided test at about 2.3 %).
  const evaluation::PairedComparison paired = evaluation::ComparePerSample(ml, cv.at(best_name));
  ASSERT_TRUE(paired.ok) << paired.message;
  std::cout << "  paired against " << best_name << ": MSE difference " << std::setprecision(3)
            << 1e6 * paired.mean_difference_m2 << " +- " << 1e6 * paired.standard_error_m2
            << " mm^2 (1 s.e.) over " << paired.samples << " images, reprojection better on "
            << paired.a_better << "\n";
  EXPECT_LE(paired.mean_difference_m2, 2.0 * paired.standard_error_m2);
}

TEST(ReprojectionRealData, VispPanda2022PredictsAsWellAsTheBestBaseline) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-panda-d435-2022");
  const io::LoadOptions load = test::PandaD435_2022Load();
  // Met: 1.68 mm RMS against 2.57 mm for the best baseline (opencv-daniilidis) in the recorded
  // run (1.20 mm with the robot poses taken as exact).
  CheckDataset(dir, {"visp-panda-d435-2022", load, false}, 1.0);
}

// Met, by a hair: 5.871 mm RMS against 5.873 mm (opencv-horaud) in the recorded run (6.52 mm,
// +11 %, with the robot poses taken as exact). With the robot's pose noise in the model the fit
// no longer follows the robot error of the images with the largest board. The margin is tiny but
// the assertion is not flaky: detection, folds and solvers are deterministic (no random numbers,
// the same result on every run with the same OpenCV build), and the one tolerance the result
// depends on, where the noise refits stop (settle_fraction), moves it by less than 1e-4 mm
// (settle_fraction 0, i.e. refits until the variances converge: 5.8714 mm as well,
// docs/METHOD_REPROJECTION.md, handeye_reprojection_study). A different OpenCV (other corner
// subpixel results) could move both sides by more than the margin; the paired comparison below
// is the statistical form of "no worse" that does not hang on it.
TEST(ReprojectionRealData, VispFranka2025PredictsAsWellAsTheBestBaseline) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "visp-franka-d435-2025");
  CheckDataset(dir, {"visp-franka-d435-2025", {}, false}, 1.0);
}

// Not met in RMS: 1.931 mm against 1.868 mm (opencv-park / park), +3.4 % (2.004 mm, +7 %, with
// the robot poses taken as exact); docs/METHOD_REPROJECTION.md, "Real data": no robot noise
// model (per-axis, full covariance, world frame, known levels over a grid) reaches Park there.
// The paired per-image difference is 0.24 +- 0.29 mm^2 (reprojection better on 13 of the 27
// images): the 27 images do not resolve the difference. The test holds the recorded RMS margin
// (allowed +5 %) so that a regression shows, and asserts "not significantly worse" (below).
TEST(ReprojectionRealData, RwheKuka1WithinFivePercentOfTheBestBaseline) {
  HANDEYE_REQUIRE_SHARED_DATASET(dir, "rwhe-kuka1");
  io::LoadOptions load;
  load.board_cols = 28;
  load.board_rows = 17;
  CheckDataset(dir, {"rwhe-kuka1", load, true}, 1.05);
}

}  // namespace
}  // namespace handeye
