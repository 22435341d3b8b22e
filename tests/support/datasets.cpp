#include "handeye/test/datasets.h"

#include <cstdlib>
#include <filesystem>

namespace handeye::test {
namespace {
bool shared_dataset_requested = false;
}  // namespace

std::string SharedDatasetDir(const std::string& name) {
  shared_dataset_requested = true;
  return std::string(HANDEYE_SHARED_DATASETS) + "/" + name;
}

bool SharedDatasetRequested() { return shared_dataset_requested; }
void ClearSharedDatasetRequested() { shared_dataset_requested = false; }

std::string BundledDatasetDir(const std::string& name) {
  return std::string(HANDEYE_BUNDLED_DATASETS) + "/" + name;
}

std::string SourceDir() { return HANDEYE_SOURCE_DIR; }

bool RunningInCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

std::string ScratchDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("handeye_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

}  // namespace handeye::test
