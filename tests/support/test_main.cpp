#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "handeye/test/datasets.h"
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

namespace {

// The tier check (docs/TESTING.md). ctest runs every case with HANDEYE_TEST_TIER set to the label
// that handeye_add_test gave it (cmake/HandeyeHelpers.cmake); a case that asks for a recording in
// ../shared/datasets must be labelled real-data, and a real-data case must ask for one. Without
// the variable (the binary run by hand, or one process per binary under the sanitizers) there is
// nothing to check.
class TierCheck : public ::testing::EmptyTestEventListener {
 public:
  explicit TierCheck(std::string tier) : tier_(std::move(tier)) {}

  void OnTestStart(const ::testing::TestInfo&) override { ClearSharedDatasetRequested(); }

  void OnTestEnd(const ::testing::TestInfo& info) override {
    const std::string name = std::string(info.test_suite_name()) + "." + info.name();
    const bool reads = SharedDatasetRequested();
    if (reads && tier_ != "real-data") {
      errors_.push_back(name + " reads ../shared/datasets but is labelled " + tier_ +
                        ": add it to REAL_DATA (or TIER real-data) in its handeye_add_test");
    } else if (!reads && tier_ == "real-data" && !info.result()->Failed()) {
      errors_.push_back(name + " is labelled real-data but reads nothing from ../shared/datasets:"
                        " remove it from REAL_DATA in its handeye_add_test");
    }
  }

  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::string tier_;
  std::vector<std::string> errors_;
};

}  // namespace
}  // namespace handeye::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  handeye::test::TierCheck* check = nullptr;
  if (const char* tier = std::getenv("HANDEYE_TEST_TIER")) {
    check = new handeye::test::TierCheck(tier);  // owned by gtest's listener list
    ::testing::UnitTest::GetInstance()->listeners().Append(check);
  }
  const int rc = RUN_ALL_TESTS();
  if (check != nullptr && !check->errors().empty()) {
    for (const std::string& e : check->errors()) std::cerr << "tier check: " << e << "\n";
    return 1;
  }
  return rc;
}
