// Closed-loop's screening of single observations (docs/METHOD_YANG2025.md section 3), on one
// seeded scene of seed 000's set-up with every corner measured (20 samples x 88 corners): one
// wrong observation is removed alone and recorded while its sample stays; the fit is then the fit
// without it; a wrong pose (every point of the sample moved) is the sample test's; observations
// removed under a noise model the residuals reject come back under the fitted one; with one point
// per sample nothing is screened point by point. The Monte Carlo of the same screening is
// FixedPointMonteCarlo.OneBadCornerOfEightyEightIsRemovedAlone.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "handeye/sim/yang2025.h"
#include "handeye/solvers/fixed_point.h"
#include "handeye/solvers/statistics.h"
#include "handeye/test/matchers.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

sim::Yang2025Scene EveryCornerScene(std::mt19937_64& rng) {
  sim::Yang2025Options o;
  o.test_samples = 0;
  o.outlier_count = 0;
  o.point_ids = sim::AllCornerIds(o.board);
  return sim::SynthesizeYang2025(o, rng);
}

// An error of `size_m` across the ray of the point (the corner's pixel is wrong): the lateral
// noise there is sigma_l = 0.3 px x z / 650 px, about 0.2 mm at 0.4 m, so 5 mm is some 25 sigma,
// far above the threshold of 5.6 sigma (chi-square(3) at 1e-3 / 1760).
void MoveAcrossTheRay(PointObservation* p, double size_m) {
  const Eigen::Vector3d across = p->p_in_cam.cross(Eigen::Vector3d::UnitX()).normalized();
  p->p_in_cam += size_m * across;
}

std::size_t Observations(const std::vector<FixedPointSample>& samples) {
  std::size_t n = 0;
  for (const FixedPointSample& s : samples) n += s.points.size();
  return n;
}

TEST(ClosedLoopPoints, OneWrongObservationIsRemovedAloneAndItsSampleKept) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = EveryCornerScene(rng);
  std::vector<FixedPointSample> samples = scene.train;
  FixedPointSample& bad_sample = samples[6];
  MoveAcrossTheRay(&bad_sample.points[40], 0.005);
  const int bad_point = bad_sample.points[40].point_id;
  const HandEyeResult r = SolveClosedLoop(samples);
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_TRUE(r.rejected.empty());
  ASSERT_EQ(r.rejected_points.size(), 1u);
  const ScreenedPoint& p = r.rejected_points[0];
  EXPECT_EQ(p.sample_id, bad_sample.id);
  EXPECT_EQ(p.point_id, bad_point);
  // The threshold of every observation: chi-square(3) at the false-alarm rate over all of them.
  const double threshold = ChiSquareQuantile(3, FixedPointOptions{}.outlier_false_alarm /
                                                    static_cast<double>(Observations(samples)));
  EXPECT_NEAR(p.threshold, threshold, 1e-9 * threshold);
  EXPECT_GT(p.statistic, p.threshold);
  EXPECT_GT(p.robust_z, FixedPointOptions{}.point_robust_z);
  EXPECT_NE(p.reason.find("point deletion chi2"), std::string::npos) << p.reason;
  // The screening record: every observation tested, this one removed at one iteration.
  ASSERT_FALSE(r.fixed_point->screening.empty());
  EXPECT_EQ(r.fixed_point->screening[0].points_tested, static_cast<int>(Observations(samples)));
  EXPECT_NEAR(r.fixed_point->screening[0].point_threshold, threshold, 1e-9 * threshold);
  int removals = 0;
  for (const ScreeningIteration& it : r.fixed_point->screening)
    for (const ScreenedPoint& q : it.removed_points)
      removals += q.sample_id == bad_sample.id && q.point_id == bad_point ? 1 : 0;
  EXPECT_EQ(removals, 1);
  // The fit, the noise model and the uncertainty use the observations kept: the answer is the
  // one given the data without that observation (same optimum, to the LM's tolerance).
  std::vector<FixedPointSample> without = samples;
  without[6].points.erase(without[6].points.begin() + 40);
  const HandEyeResult w = SolveClosedLoop(without);
  ASSERT_TRUE(w.usable()) << w.message;
  EXPECT_TRUE(w.rejected_points.empty());
  EXPECT_TRUE(test::IsNearPose(r.flange_from_cam, w.flange_from_cam, 1e-9, 1e-9));
  EXPECT_NEAR(r.uncertainty.translation_sigma_m, w.uncertainty.translation_sigma_m,
              1e-6 * w.uncertainty.translation_sigma_m);
  // Without the wrong observation, the clean scene loses nothing.
  const HandEyeResult clean = SolveClosedLoop(scene.train);
  ASSERT_TRUE(clean.usable()) << clean.message;
  EXPECT_TRUE(clean.rejected.empty());
  EXPECT_TRUE(clean.rejected_points.empty());
}

// A wrong robot pose, or a depth frame offset, moves every point of the sample the same way: no
// point stands out from its own sample, so the sample test removes the sample, not its points.
TEST(ClosedLoopPoints, AWrongPoseIsRemovedAsASampleNotPointByPoint) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = EveryCornerScene(rng);
  std::vector<FixedPointSample> samples = scene.train;
  for (PointObservation& p : samples[11].points) p.p_in_cam += Eigen::Vector3d(0.004, -0.003, 0.0);
  const HandEyeResult r = SolveClosedLoop(samples);
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0].id, samples[11].id);
  EXPECT_TRUE(r.rejected_points.empty());
  for (const ScreeningIteration& it : r.fixed_point->screening)
    for (const ScreenedPoint& q : it.removed_points) EXPECT_NE(q.sample_id, samples[11].id);
}

// Observations removed under configured levels that the residuals reject (pixel noise configured
// ten times too small, so every good observation's statistic is inflated a hundredfold and the
// largest of each sample stand out) are re-admitted under the levels fitted to the residuals,
// while the wrong observation stays out.
TEST(ClosedLoopPoints, ObservationsRemovedUnderARejectedNoiseModelAreReadmitted) {
  std::mt19937_64 rng(test::TestSeed());
  const sim::Yang2025Scene scene = EveryCornerScene(rng);
  std::vector<FixedPointSample> samples = scene.train;
  MoveAcrossTheRay(&samples[6].points[40], 0.005);
  SolverOptions options;
  options.fixed_point->pixel_sigma_px = 0.03;
  const HandEyeResult r = SolveClosedLoop(samples, options);
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_TRUE(r.fixed_point->noise_levels.estimated) << r.fixed_point->noise_levels.message;
  std::set<std::pair<std::string, int>> removed, readmitted;
  for (const ScreeningIteration& it : r.fixed_point->screening) {
    for (const ScreenedPoint& q : it.removed_points) removed.insert({q.sample_id, q.point_id});
    for (const ScreenedPoint& q : it.readmitted_points) {
      readmitted.insert({q.sample_id, q.point_id});
      EXPECT_LE(q.statistic, q.threshold * 1e6);  // a finite statistic, recorded
      EXPECT_TRUE(q.reason.empty());
    }
  }
  RecordProperty("observations_removed", static_cast<int>(removed.size()));
  RecordProperty("observations_readmitted", static_cast<int>(readmitted.size()));
  EXPECT_GT(removed.size(), 1u);
  EXPECT_FALSE(readmitted.empty());
  for (const auto& obs : readmitted) EXPECT_TRUE(removed.count(obs)) << obs.first << "/" << obs.second;
  // What stays out at the end is the wrong observation alone.
  ASSERT_EQ(r.rejected_points.size(), 1u);
  EXPECT_EQ(r.rejected_points[0].sample_id, samples[6].id);
  EXPECT_EQ(r.rejected_points[0].point_id, samples[6].points[40].point_id);
}

// One point per sample (the paper's P): the point test does not run, and the screening decides
// exactly as the sample test alone.
TEST(ClosedLoopPoints, OnePointPerSampleIsScreenedBySampleOnly) {
  std::mt19937_64 rng(test::TestSeed());
  sim::Yang2025Options o;
  o.test_samples = 0;
  const sim::Yang2025Scene scene = sim::SynthesizeYang2025(o, rng);
  const HandEyeResult r = SolveClosedLoop(scene.train);
  SolverOptions samples_only;
  samples_only.fixed_point->screen_points = false;
  const HandEyeResult s = SolveClosedLoop(scene.train, samples_only);
  ASSERT_TRUE(r.usable() && s.usable()) << r.message << " / " << s.message;
  EXPECT_TRUE(r.rejected_points.empty());
  for (const ScreeningIteration& it : r.fixed_point->screening) {
    EXPECT_EQ(it.points_tested, 0);
    EXPECT_TRUE(it.removed_points.empty() && it.readmitted_points.empty());
  }
  EXPECT_EQ(r.fixed_point->screening.size(), s.fixed_point->screening.size());
  ASSERT_EQ(r.rejected.size(), s.rejected.size());
  for (std::size_t k = 0; k < r.rejected.size(); ++k) EXPECT_EQ(r.rejected[k].id, s.rejected[k].id);
  // The same code path: the same numbers, bit for bit.
  EXPECT_EQ((r.flange_from_cam.matrix() - s.flange_from_cam.matrix()).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace handeye
