// Helpers for the io tests: write small files into scratch folders, check IoError messages.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "handeye/geometry/pose.h"
#include "handeye/io/error.h"

namespace handeye::io::test {

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  ASSERT_TRUE(out) << "cannot write " << path;
  out << text;
}

// A pose with a random axis, an angle up to 3.1 rad (near pi, where conversions are most fragile)
// and a translation in the unit cube.
inline Pose RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // One draw per statement: function arguments are evaluated in an unspecified order, so
  // Vector3d(u(rng), u(rng), u(rng)) would give a different pose per compiler.
  Eigen::Vector3d axis, t;
  for (int k = 0; k < 3; ++k) axis[k] = u(rng);
  axis.normalize();
  const double angle = 3.1 * std::abs(u(rng));
  for (int k = 0; k < 3; ++k) t[k] = u(rng);
  return MakePose(ExpSO3(angle * axis), t);
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs `f`, expects an IoError, and returns it (an IoError with empty fields when none was thrown).
inline IoError CatchIoError(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an IoError";
  return IoError("", "", "");
}

// The message names `file_part` and, when given, "(sample <id>)", and contains `reason_part`.
inline ::testing::AssertionResult MessageNames(const IoError& e, const std::string& file_part,
                                               const std::string& sample_id,
                                               const std::string& reason_part) {
  const std::string what = e.what();
  const bool file_ok = what.find(file_part) != std::string::npos &&
                       e.file().find(file_part) != std::string::npos;
  const bool id_ok = sample_id.empty() || (what.find("(sample " + sample_id + ")") != std::string::npos &&
                                           e.sample_id() == sample_id);
  const bool reason_ok = what.find(reason_part) != std::string::npos;
  if (file_ok && id_ok && reason_ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "message \"" << what << "\" (file \"" << e.file()
                                       << "\", sample \"" << e.sample_id() << "\") should name '"
                                       << file_part << "', sample '" << sample_id << "' and say '"
                                       << reason_part << "'";
}

}  // namespace handeye::io::test
