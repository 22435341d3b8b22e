#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "handeye/sim/random.h"
#include "handeye/test/seed.h"

namespace handeye::sim {
namespace {

constexpr int kN = 200000;

TEST(Random, UniformStaysInRangeWithUniformMoments) {
  std::mt19937_64 rng(test::TestSeed());
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = UniformReal(rng, -2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
    sum += u;
    sum_sq += (u - 0.5) * (u - 0.5);
  }
  // U(-2, 3): mean 0.5, variance 25/12. 5-sigma band on the mean (sigma = sqrt(25/12 / N)).
  EXPECT_NEAR(sum / kN, 0.5, 5.0 * std::sqrt(25.0 / 12.0 / kN));
  EXPECT_NEAR(sum_sq / kN, 25.0 / 12.0, 0.02);
}

TEST(Random, StandardNormalMoments) {
  std::mt19937_64 rng(test::TestSeed());
  double sum = 0, sum_sq = 0, sum_4 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = StandardNormal(rng);
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
  }
  // Mean: 5/sqrt(N). Variance: chi-square rule, std of s^2 is sqrt(2/N). Kurtosis 3 (std of the
  // fourth-moment estimate is sqrt(96/N)).
  EXPECT_LT(std::abs(sum / kN), 5.0 / std::sqrt(kN));
  EXPECT_LT(std::abs(sum_sq / kN - 1.0), 5.0 * std::sqrt(2.0 / kN));
  EXPECT_LT(std::abs(sum_4 / kN - 3.0), 5.0 * std::sqrt(96.0 / kN));
}

TEST(Random, UniformIndexHitsEveryValueEvenly) {
  std::mt19937_64 rng(test::TestSeed());
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const std::size_t k = UniformIndex(rng, 7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  // Binomial(70000, 1/7): mean 10000, std about 92.6.
  for (int c : counts) EXPECT_NEAR(c, 10000, 5 * 92.6);
  EXPECT_EQ(UniformIndex(rng, 1), 0u);
}

TEST(Random, UnitVectorsAreUnitAndSameSeedRepeats) {
  std::mt19937_64 a(test::TestSeed()), b(test::TestSeed());
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d u = RandomUnitVector(a);
    ASSERT_NEAR(u.norm(), 1.0, 1e-15);
    ASSERT_EQ(u, RandomUnitVector(b));
  }
}

}  // namespace
}  // namespace handeye::sim
