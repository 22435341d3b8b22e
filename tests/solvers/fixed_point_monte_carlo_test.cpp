// Monte Carlo on the seed 000 scenario (sim::SynthesizeYang2025 defaults: 20 samples from five
// directions, depth noise 0.5 % of the range at 0.5 m growing with the range squared, 0.3 px, two
// outliers of 5-15 mm), 200 seeded trials: every fixed-point method and OpenCV's Park-Martin on the
// board's target poses, against the Cramer-Rao bound of the inliers. The table is printed and
// recorded (RecordProperty); docs/METHOD_YANG2025.md quotes it with this command:
//   build/tests/solvers/test_solvers_fixed_point_monte_carlo
// Then every corner at once, with whole-sample outliers and with the outlier on one corner of 88.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "handeye/evaluation/crb.h"
#include "handeye/sim/yang2025.h"
#include "handeye/solvers/baselines.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/budget.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr int kTrials = 200;

struct Errors {
  std::vector<double> rot_deg, trans_m;
  int caught = 0, outliers = 0, good_removed = 0, failures = 0;
  double Rms(const std::vector<double>& v) const {
    double s = 0.0;
    for (double x : v) s += x * x;
    return std::sqrt(s / static_cast<double>(v.size()));
  }
  double Quantile(std::vector<double> v, double q) const {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  }
};

// The fast smoke case of the Monte Carlo below: one scene of the default scenario (two outliers),
// every method once. closed-loop sits at the bound of the inliers (1.02x / 1.04x over 200 trials),
// so its error is within 4 times the bound's RMS unless it is broken (a Gaussian error exceeds 4
// times its RMS with probability below 6.3e-5); and it removes at least one of the two outliers.
TEST(FixedPointMonteCarlo, OneSceneClosedLoopIsNearTheBoundAndEveryMethodAnswers) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025({}, rng);
  const std::set<std::string> outliers(scene.outlier_ids.begin(), scene.outlier_ids.end());
  ASSERT_EQ(outliers.size(), 2u);
  std::vector<FixedPointSample> inliers_true;
  for (const FixedPointSample& s : scene.train_true)
    if (!outliers.count(s.id)) inliers_true.push_back(s);
  const evaluation::FixedPointCrb crb = evaluation::FixedPointCramerRao(inliers_true, scene.flange_from_cam, {});
  ASSERT_TRUE(crb.ok) << crb.message;
  for (const std::string name : {"closed-loop", "yang2025", "method-b", "method-a"}) {
    SCOPED_TRACE("method=" + name);
    const HandEyeResult r = FindMethod(name)->solve_points(scene.train, {});
    ASSERT_TRUE(r.usable()) << r.message;
    if (name != "closed-loop") continue;
    EXPECT_LT(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg, 4.0 * crb.rotation_rms_deg);
    EXPECT_LT(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam), 4.0 * crb.translation_rms_m);
    int caught = 0;
    for (const RejectedSample& rej : r.rejected) caught += static_cast<int>(outliers.count(rej.id));
    EXPECT_GE(caught, 1);
  }
  std::vector<PoseSample> poses;
  for (const FixedPointSample& s : scene.train) poses.push_back({s.id, s.base_from_flange, *s.cam_from_target});
  EXPECT_TRUE(SolveOpenCv(poses, OpenCvMethod::kPark, {}).usable());
}

TEST(FixedPointMonteCarlo, ClosedLoopReachesTheBoundAndCatchesTheOutliers) {
  std::mt19937_64 rng(test::TestSeed());
  const std::vector<std::string> methods = {"closed-loop", "yang2025", "method-b", "method-a",
                                            "opencv-park"};
  std::map<std::string, Errors> errors;
  std::vector<double> crb_rot_sq, crb_trans_sq;
  for (int trial = 0; trial < kTrials; ++trial) {
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025({}, rng);
    const std::set<std::string> outliers(scene.outlier_ids.begin(), scene.outlier_ids.end());
    std::vector<FixedPointSample> inliers_true;
    for (const FixedPointSample& s : scene.train_true)
      if (!outliers.count(s.id)) inliers_true.push_back(s);
    const evaluation::FixedPointCrb crb =
        evaluation::FixedPointCramerRao(inliers_true, scene.flange_from_cam, {});
    ASSERT_TRUE(crb.ok) << crb.message;
    crb_rot_sq.push_back(crb.rotation_rms_deg * crb.rotation_rms_deg);
    crb_trans_sq.push_back(crb.translation_rms_m * crb.translation_rms_m);
    for (const std::string& name : methods) {
      SCOPED_TRACE("method=" + name + " trial=" + std::to_string(trial));
      HandEyeResult r;
      if (name == "opencv-park") {
        std::vector<PoseSample> poses;
        for (const FixedPointSample& s : scene.train)
          poses.push_back({s.id, s.base_from_flange, *s.cam_from_target});
        r = SolveOpenCv(poses, OpenCvMethod::kPark, {});
      } else {
        r = FindMethod(name)->solve_points(scene.train, {});
      }
      Errors& e = errors[name];
      if (!r.usable()) {
        ++e.failures;
        continue;
      }
      e.rot_deg.push_back(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) *
                          kRadToDeg);
      e.trans_m.push_back(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam));
      e.outliers += static_cast<int>(outliers.size());
      for (const RejectedSample& rej : r.rejected) {
        if (outliers.count(rej.id))
          ++e.caught;
        else
          ++e.good_removed;
      }
    }
  }
  double bound_rot = 0.0, bound_trans = 0.0;
  for (double v : crb_rot_sq) bound_rot += v;
  for (double v : crb_trans_sq) bound_trans += v;
  bound_rot = std::sqrt(bound_rot / kTrials);
  bound_trans = std::sqrt(bound_trans / kTrials);

  std::ostringstream table;
  table << std::fixed << std::setprecision(3);
  table << "| method | RMS rot (deg) | median rot (deg) | RMS trans (mm) | median trans (mm) | "
           "95% trans (mm) | outliers caught | good removed / trial | failures |\n"
        << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  table << "| CRB (inliers) | " << bound_rot << " | | " << bound_trans * 1e3 << " | | | | | |\n";
  for (const std::string& name : methods) {
    const Errors& e = errors[name];
    if (e.rot_deg.empty()) {
      table << "| " << name << " | | | | | | | | " << e.failures << " |\n";
      continue;
    }
    table << "| " << name << " | " << e.Rms(e.rot_deg) << " | " << e.Quantile(e.rot_deg, 0.5)
          << " | " << e.Rms(e.trans_m) * 1e3 << " | " << e.Quantile(e.trans_m, 0.5) * 1e3 << " | "
          << e.Quantile(e.trans_m, 0.95) * 1e3 << " | "
          << (e.outliers ? 100.0 * e.caught / e.outliers : 0.0) << " % | "
          << static_cast<double>(e.good_removed) / static_cast<double>(e.rot_deg.size()) << " | "
          << e.failures << " |\n";
  }
  std::cout << "\n" << kTrials << " trials, seed " << test::TestSeed() << "\n" << table.str();
  RecordProperty("table", table.str());

  const Errors& cl = errors["closed-loop"];
  ASSERT_EQ(cl.failures, 0);
  EXPECT_LE(cl.Rms(cl.rot_deg), 1.25 * bound_rot);
  EXPECT_LE(cl.Rms(cl.trans_m), 1.25 * bound_trans);
  EXPECT_GE(static_cast<double>(cl.caught), 0.95 * cl.outliers);
  EXPECT_LE(static_cast<double>(cl.good_removed), 0.05 * kTrials);
  // The paper's rule as printed catches far fewer (independent simulation: 9-57 %).
  const Errors& paper = errors["yang2025"];
  EXPECT_LT(paper.caught, cl.caught);
}

// The multi-point extension (DESIGN.md section 2, last item of seed 000): every inner corner is a
// fixed point. 20 trials of the same scenario with all 88 corners (about 0.5 s per closed-loop
// solve, most of it in the leave-one-out screening).
TEST(FixedPointMonteCarlo, EveryCornerAtOnceReachesItsBound) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options o;
  o.point_ids = sim::AllCornerIds(o.board);
  const int trials = 20;
  Errors cl, park;
  int points_removed_alone = 0;
  double crb_rot_sq = 0.0, crb_trans_sq = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial=" + std::to_string(trial));
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
    const std::set<std::string> outliers(scene.outlier_ids.begin(), scene.outlier_ids.end());
    std::vector<FixedPointSample> inliers_true;
    for (const FixedPointSample& s : scene.train_true)
      if (!outliers.count(s.id)) inliers_true.push_back(s);
    const evaluation::FixedPointCrb crb =
        evaluation::FixedPointCramerRao(inliers_true, scene.flange_from_cam, {});
    ASSERT_TRUE(crb.ok) << crb.message;
    crb_rot_sq += crb.rotation_rms_deg * crb.rotation_rms_deg;
    crb_trans_sq += crb.translation_rms_m * crb.translation_rms_m;
    const HandEyeResult r = FindMethod("closed-loop")->solve_points(scene.train, {});
    ASSERT_TRUE(r.usable()) << r.message;
    cl.rot_deg.push_back(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg);
    cl.trans_m.push_back(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam));
    cl.outliers += static_cast<int>(outliers.size());
    for (const RejectedSample& rej : r.rejected)
      (outliers.count(rej.id) ? cl.caught : cl.good_removed)++;
    points_removed_alone += static_cast<int>(r.rejected_points.size());
    std::vector<PoseSample> poses;
    for (const FixedPointSample& s : scene.train)
      poses.push_back({s.id, s.base_from_flange, *s.cam_from_target});
    const HandEyeResult p = SolveOpenCv(poses, OpenCvMethod::kPark, {});
    ASSERT_TRUE(p.usable()) << p.message;
    park.rot_deg.push_back(RotationDistanceRad(p.flange_from_cam, scene.flange_from_cam) *
                           kRadToDeg);
    park.trans_m.push_back(TranslationDistanceM(p.flange_from_cam, scene.flange_from_cam));
  }
  const double bound_rot = std::sqrt(crb_rot_sq / trials),
               bound_trans = std::sqrt(crb_trans_sq / trials);
  std::ostringstream table;
  table << std::fixed << std::setprecision(4);
  table << "| every corner, " << trials
        << " trials | RMS rot (deg) | RMS trans (mm) | outliers caught | "
           "good removed / trial |\n| --- | --- | --- | --- | --- |\n"
        << "| CRB (inliers) | " << bound_rot << " | " << bound_trans * 1e3 << " | | |\n"
        << "| closed-loop | " << cl.Rms(cl.rot_deg) << " | " << cl.Rms(cl.trans_m) * 1e3 << " | "
        << 100.0 * cl.caught / cl.outliers << " % | "
        << static_cast<double>(cl.good_removed) / trials << " |\n"
        << "| observations removed alone / trial | " << static_cast<double>(points_removed_alone) / trials
        << " | | | |\n"
        << "| opencv-park | " << park.Rms(park.rot_deg) << " | " << park.Rms(park.trans_m) * 1e3
        << " | | |\n";
  std::cout << "\n" << table.str();
  RecordProperty("table", table.str());
  // 20 trials: the RMS scatters by about +-30 % at 2 sigma.
  EXPECT_LE(cl.Rms(cl.rot_deg), 1.4 * bound_rot);
  EXPECT_LE(cl.Rms(cl.trans_m), 1.4 * bound_trans);
  EXPECT_EQ(cl.caught, cl.outliers);
  EXPECT_LE(cl.good_removed, 1);
  // A sample whose every point is moved is the sample test's: its points are not removed one by
  // one first (at most a few observations removed alone over all the trials).
  EXPECT_LE(points_removed_alone, trials / 10) << points_removed_alone;
  // Depth on 88 corners carries more than the board's pixels alone.
  EXPECT_LT(cl.Rms(cl.rot_deg), park.Rms(park.rot_deg));
}

// The scene's train samples and outlier observations, as the counting needs them.
struct FixedPointScene {
  const std::vector<FixedPointSample>& train;
  std::set<std::pair<std::string, int>> bad;
};

// Observations counted per trial: the bad ones (the corner that got the gross error) and the good
// ones a calibration left out, alone or with their sample.
struct ObservationCount {
  int bad = 0, bad_removed = 0, good_removed = 0;
  void Add(const FixedPointScene& scene, const HandEyeResult& r);
};

void ObservationCount::Add(const FixedPointScene& scene, const HandEyeResult& r) {
  bad += static_cast<int>(scene.bad.size());
  std::set<std::string> rejected;
  for (const RejectedSample& rej : r.rejected) rejected.insert(rej.id);
  for (const FixedPointSample& s : scene.train) {
    if (!rejected.count(s.id)) continue;
    for (const PointObservation& p : s.points)
      (scene.bad.count({s.id, p.point_id}) ? bad_removed : good_removed)++;
  }
  for (const ScreenedPoint& p : r.rejected_points)
    (scene.bad.count({p.sample_id, p.point_id}) ? bad_removed : good_removed)++;
}

// The outliers of seed 000's scenario on one corner each (sim::OutlierScope::kOnePoint): 2 of the
// 20 samples have one of their 88 corners off by 5-15 mm, the other 87 and every other sample
// good. Closed-loop's point-level test removes the bad corner alone and keeps its sample's other
// points, so it reaches the bound of the clean observations (every observation but the bad
// corners). The sample test alone (screen_points false, printed for comparison) dilutes one
// corner in the 264 dof of its sample: it removes some of those samples whole and leaves the
// others' bad corner in the fit.
TEST(FixedPointMonteCarlo, OneBadCornerOfEightyEightIsRemovedAlone) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options o;
  o.point_ids = sim::AllCornerIds(o.board);
  o.outlier_scope = sim::OutlierScope::kOnePoint;
  const int trials = test::Trials(200, 4);
  const bool compare = !test::kSanitized;  // the comparison row only in the normal build
  SolverOptions samples_only;
  samples_only.fixed_point->screen_points = false;
  Errors cl, sample_test, oracle;
  ObservationCount cl_obs, sample_obs, oracle_obs;
  double crb_rot_sq = 0.0, crb_trans_sq = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial=" + std::to_string(trial));
    const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
    FixedPointScene counted{scene.train, {scene.outlier_points.begin(), scene.outlier_points.end()}};
    ASSERT_EQ(counted.bad.size(), 2u);
    // The bound of the clean observations: every sample, without its bad corner.
    auto without_bad = [&](std::vector<FixedPointSample> samples) {
      for (FixedPointSample& s : samples)
        s.points.erase(std::remove_if(s.points.begin(), s.points.end(),
                                      [&](const PointObservation& p) {
                                        return counted.bad.count({s.id, p.point_id}) > 0;
                                      }),
                       s.points.end());
      return samples;
    };
    const std::vector<FixedPointSample> clean_true = without_bad(scene.train_true);
    const evaluation::FixedPointCrb crb =
        evaluation::FixedPointCramerRao(clean_true, scene.flange_from_cam, {});
    ASSERT_TRUE(crb.ok) << crb.message;
    crb_rot_sq += crb.rotation_rms_deg * crb.rotation_rms_deg;
    crb_trans_sq += crb.translation_rms_m * crb.translation_rms_m;
    const HandEyeResult r = FindMethod("closed-loop")->solve_points(scene.train, {});
    ASSERT_TRUE(r.usable()) << r.message;
    cl.rot_deg.push_back(RotationDistanceRad(r.flange_from_cam, scene.flange_from_cam) * kRadToDeg);
    cl.trans_m.push_back(TranslationDistanceM(r.flange_from_cam, scene.flange_from_cam));
    cl_obs.Add(counted, r);
    for (const ScreenedPoint& p : r.rejected_points) {
      EXPECT_GT(p.statistic, p.threshold);
      EXPECT_FALSE(p.reason.empty());
    }
    if (!compare) continue;
    const HandEyeResult b = FindMethod("closed-loop")->solve_points(scene.train, samples_only);
    ASSERT_TRUE(b.usable()) << b.message;
    EXPECT_TRUE(b.rejected_points.empty());
    sample_test.rot_deg.push_back(RotationDistanceRad(b.flange_from_cam, scene.flange_from_cam) *
                                  kRadToDeg);
    sample_test.trans_m.push_back(TranslationDistanceM(b.flange_from_cam, scene.flange_from_cam));
    sample_obs.Add(counted, b);
    // The same estimator given the clean observations (the bad corners left out beforehand).
    const HandEyeResult c = FindMethod("closed-loop")->solve_points(without_bad(scene.train), {});
    ASSERT_TRUE(c.usable()) << c.message;
    oracle.rot_deg.push_back(RotationDistanceRad(c.flange_from_cam, scene.flange_from_cam) *
                             kRadToDeg);
    oracle.trans_m.push_back(TranslationDistanceM(c.flange_from_cam, scene.flange_from_cam));
    oracle_obs.Add(counted, c);
  }
  const double bound_rot = std::sqrt(crb_rot_sq / trials),
               bound_trans = std::sqrt(crb_trans_sq / trials);
  std::ostringstream table;
  table << std::fixed << std::setprecision(4);
  auto row = [&](const char* name, const Errors& e, const ObservationCount& c) {
    table << "| " << name << " | " << e.Rms(e.rot_deg) << " (" << e.Rms(e.rot_deg) / bound_rot
          << "x) | " << e.Rms(e.trans_m) * 1e3 << " (" << e.Rms(e.trans_m) / bound_trans
          << "x) | " << 100.0 * c.bad_removed / c.bad << " % (" << c.bad_removed << " of "
          << c.bad << ") | "
          << static_cast<double>(c.good_removed) / trials << " |\n";
  };
  table << "| one bad corner of 88, " << trials
        << " trials | RMS rot (deg) | RMS trans (mm) | bad observations removed | good "
           "observations removed / trial |\n| --- | --- | --- | --- | --- |\n"
        << "| CRB (clean observations) | " << bound_rot << " | " << bound_trans * 1e3
        << " | | |\n";
  row("closed-loop", cl, cl_obs);
  if (compare) {
    row("closed-loop, sample test alone (screen_points false)", sample_test, sample_obs);
    row("closed-loop on the clean observations (bad corners left out beforehand)", oracle,
        oracle_obs);
  }
  std::cout << "\n" << table.str();
  RecordProperty("table", table.str());
  // 1.1x the bound, plus (under the sanitizers' fewer trials only) the growth of 3 standard
  // errors of the RMS.
  const double slack = test::ExtraSlack(trials, 200, 3);
  EXPECT_LE(cl.Rms(cl.rot_deg), (1.1 + slack) * bound_rot);
  EXPECT_LE(cl.Rms(cl.trans_m), (1.1 + slack) * bound_trans);
  // The counts' bounds, likewise widened by 3 standard errors' growth under the sanitizers
  // (binomial for the bad observations, Poisson for the good ones removed).
  auto growth = [&](double var_per_unit, int n, int full_n) {
    return 3.0 * (std::sqrt(var_per_unit / n) - std::sqrt(var_per_unit / full_n));
  };
  EXPECT_GE(static_cast<double>(cl_obs.bad_removed) / cl_obs.bad,
            0.95 - growth(0.95 * 0.05, cl_obs.bad, 400));
  EXPECT_LE(static_cast<double>(cl_obs.good_removed) / trials, 0.05 + growth(0.05, trials, 200));
}

}  // namespace
}  // namespace handeye
