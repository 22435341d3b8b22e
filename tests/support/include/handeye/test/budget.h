// The workload of statistical tests in the sanitizer build (scripts/sanitize.sh).
//
// AddressSanitizer + UndefinedBehaviorSanitizer slow the Eigen-heavy solvers 15-90x (every load
// and store of a fixed-size matrix on the stack is checked), so a Monte Carlo test that takes 20 s
// in Release takes half an hour instrumented, more than CI has. The sanitizers look for memory
// and undefined-behaviour errors, which every trial exercises alike; the statistics are the
// Release build's job, which runs the full trial counts in the same CI. So under the sanitizers
// a Monte Carlo test runs fewer trials of the same code, and every statistical bound it asserts
// is the one derived for the trial count it ran (RmsRelativeSe below), never the full-count bound
// applied to fewer trials, and never nothing.
#pragma once

#include <cmath>

namespace handeye::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

// The number of trials of a Monte Carlo test: `full` in a normal build, `sanitized` in the
// instrumented one.
inline int Trials(int full, int sanitized) { return kSanitized ? sanitized : full; }

// Relative standard error of the RMS of n independent draws of a dof-dimensional isotropic
// Gaussian error: the sum of squares is sigma^2 chi-square(n dof), so RMS^2 has relative standard
// error sqrt(2 / (n dof)) and the RMS half of it, 1 / sqrt(2 n dof).
inline double RmsRelativeSe(int n, int dof) { return 1.0 / std::sqrt(2.0 * n * dof); }

// What a tolerance on an RMS ratio, set for `full_n` trials, must grow by when only `n` trials
// run: `z` times the growth of the relative standard error (zero when n == full_n, so the normal
// build keeps its bound exactly).
inline double ExtraSlack(int n, int full_n, int dof, double z = 3.0) {
  return z * (RmsRelativeSe(n, dof) - RmsRelativeSe(full_n, dof));
}

}  // namespace handeye::test
