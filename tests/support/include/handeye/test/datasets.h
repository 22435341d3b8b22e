// Where test data lives. Real recorded datasets are read from ../shared/datasets (never copied).
// A test that needs one calls RequireSharedDataset: when the folder is missing it FAILS if the
// environment has CI=true, and skips otherwise.
#pragma once

#include <filesystem>

#include <string>

namespace handeye::test {

std::string SharedDatasetDir(const std::string& name);   // ../shared/datasets/<name>
// Whether the running test has asked for a shared dataset: test_main.cpp checks it against the
// test's tier (real-data tests must, the others must not; docs/TESTING.md).
bool SharedDatasetRequested();
void ClearSharedDatasetRequested();
std::string BundledDatasetDir(const std::string& name);  // datasets/<name> of this repository
std::string SourceDir();
bool RunningInCi();
// A fresh empty temporary folder, removed at process exit is not guaranteed: callers use
// ScratchDir in the test's own name.
std::string ScratchDir(const std::string& name);

}  // namespace handeye::test

// Use at the top of a TEST body: returns from the test (skip or fail) when the dataset is absent.
#define HANDEYE_REQUIRE_SHARED_DATASET(dir_var, name)                                       \
  const std::string dir_var = ::handeye::test::SharedDatasetDir(name);                      \
  if (!std::filesystem::is_directory(dir_var)) {                                           \
    if (::handeye::test::RunningInCi()) {                                                  \
      FAIL() << "shared dataset " << dir_var << " is missing and CI=true";                 \
    }                                                                                      \
    GTEST_SKIP() << "shared dataset " << dir_var << " is missing (set CI=true to fail)";  \
  }
