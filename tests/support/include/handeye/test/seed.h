#pragma once

#include <cstdint>

namespace handeye::test {
// Seed for the running test, from its name. Seed generators once per test, never inside helpers.
std::uint64_t TestSeed();
}  // namespace handeye::test
