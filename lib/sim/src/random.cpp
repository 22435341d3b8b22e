#include "handeye/sim/random.h"

#include <cmath>
#include <limits>

namespace handeye::sim {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}  // namespace

double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double UniformReal(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform01(rng);
}

double StandardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]: log is finite
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

Eigen::Vector3d StandardNormal3(std::mt19937_64& rng) {
  const double x = StandardNormal(rng);
  const double y = StandardNormal(rng);
  const double z = StandardNormal(rng);
  return {x, y, z};
}

std::size_t UniformIndex(std::mt19937_64& rng, std::size_t n) {
  using U = std::mt19937_64::result_type;
  const U range = static_cast<U>(n);
  // Largest multiple of n representable: reject draws above it so that every index is equally likely.
  const U limit = std::numeric_limits<U>::max() - std::numeric_limits<U>::max() % range;
  U draw = rng();
  while (draw >= limit) draw = rng();
  return static_cast<std::size_t>(draw % range);
}

Eigen::Vector3d RandomUnitVector(std::mt19937_64& rng) {
  for (;;) {
    const Eigen::Vector3d v = StandardNormal3(rng);
    const double norm = v.norm();
    if (norm > 1e-6) return v / norm;
  }
}

}  // namespace handeye::sim
