// Portable random draws for the simulator. std::uniform_real_distribution and
// std::normal_distribution are implementation-defined (libstdc++ and libc++ give different numbers
// for the same seed), so a scene made from a seed would differ between platforms. These helpers are
// defined here, on top of the raw std::mt19937_64 output (which the standard fixes bit for bit),
// so the same seed gives the same scene everywhere (up to last-ulp differences of std::log/std::cos).
// Every helper takes the generator by reference and never re-seeds it.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <random>

namespace handeye::sim {

// Uniform in [0, 1), 53 random bits.
double Uniform01(std::mt19937_64& rng);
// Uniform in [lo, hi). Returns lo when hi == lo.
double UniformReal(std::mt19937_64& rng, double lo, double hi);
// Standard normal N(0, 1), Box-Muller (two uniforms per call, no cached state).
double StandardNormal(std::mt19937_64& rng);
// Three independent standard normals.
Eigen::Vector3d StandardNormal3(std::mt19937_64& rng);
// Uniform integer in [0, n), without modulo bias. Precondition: n > 0.
std::size_t UniformIndex(std::mt19937_64& rng, std::size_t n);
// Uniform direction on the unit sphere (normalised Gaussian vector).
Eigen::Vector3d RandomUnitVector(std::mt19937_64& rng);

}  // namespace handeye::sim
