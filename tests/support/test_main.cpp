#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "handeye/test/seed.h"

namespace handeye::test {

// Derived from the running test's full name: a test's random draws never depend on which tests ran
// before it, and the same test draws the same numbers on every run (CM gtest_main.cc).
std::uint64_t TestSeed() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name =
      info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("no-test");
  return std::hash<std::string>{}(name);
}

}  // namespace handeye::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
