#include "handeye/io/file_util.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "handeye/test/datasets.h"
#include "io_test_util.h"

namespace handeye::io {
namespace {

namespace fs = std::filesystem;
using handeye::test::ScratchDir;
using test::CatchIoError;
using test::MessageNames;
using test::ReadText;
using test::WriteText;

int CountEntries(const std::string& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(WriteFileAtomic, ReplacesContentAndLeavesNoTemporary) {
  const std::string dir = ScratchDir("atomic_replace");
  WriteText(dir + "/result.yaml", "old\n");
  WriteFileAtomic(dir + "/result.yaml", "new content\n");
  EXPECT_EQ(ReadText(dir + "/result.yaml"), "new content\n");
  EXPECT_EQ(CountEntries(dir), 1);
}

// Below a DeferredSync folder files are written as always (whole, no temporary left) and Sync()
// flushes them; a folder whose name merely starts like the deferred one is written as always too.
TEST(DeferredSync, FilesBelowTheFolderAreWrittenWholeAndFlushed) {
  const std::string dir = ScratchDir("deferred_sync");
  fs::create_directories(dir + "/staged/sub");
  fs::create_directories(dir + "/staged-other");
  {
    DeferredSync deferred(dir + "/staged/");
    WriteFileAtomic(dir + "/staged/a.yaml", "a\n");
    WriteFileAtomic(dir + "/staged/sub/b.yaml", "b\n");
    WriteFileAtomic(dir + "/staged-other/c.yaml", "c\n");
    deferred.Sync();
  }
  EXPECT_EQ(ReadText(dir + "/staged/a.yaml"), "a\n");
  EXPECT_EQ(ReadText(dir + "/staged/sub/b.yaml"), "b\n");
  EXPECT_EQ(ReadText(dir + "/staged-other/c.yaml"), "c\n");
  EXPECT_EQ(CountEntries(dir + "/staged"), 2);
  EXPECT_EQ(CountEntries(dir + "/staged/sub"), 1);
}

TEST(DeferredSync, SyncOfAMissingFolderNamesIt) {
  const std::string dir = ScratchDir("deferred_sync_missing");
  const DeferredSync deferred(dir + "/gone");
  const IoError e = CatchIoError([&] { deferred.Sync(); });
  EXPECT_TRUE(MessageNames(e, "gone", "", "No such file or directory"));
}

TEST(WriteFileAtomic, MissingFolderIsAnErrorAndCreatesNothing) {
  const std::string dir = ScratchDir("atomic_missing_folder");
  const std::string path = dir + "/no_such_folder/result.yaml";
  const IoError e = CatchIoError([&] { WriteFileAtomic(path, "x"); });
  EXPECT_TRUE(MessageNames(e, "no_such_folder/result.yaml", "", "No such file or directory"));
  EXPECT_FALSE(fs::exists(dir + "/no_such_folder"));
  EXPECT_EQ(CountEntries(dir), 0);
}

// The rename step fails (the target is a non-empty folder): what was at `path` is intact and the
// temporary file is gone.
TEST(WriteFileAtomic, FailedRenameLeavesTheOldEntryIntact) {
  const std::string dir = ScratchDir("atomic_rename_fails");
  const std::string path = dir + "/result.yaml";
  fs::create_directory(path);
  WriteText(path + "/keep.txt", "old\n");
  const IoError e = CatchIoError([&] { WriteFileAtomic(path, "new\n"); });
  EXPECT_TRUE(MessageNames(e, "result.yaml", "", "rename from"));
  EXPECT_EQ(ReadText(path + "/keep.txt"), "old\n");
  EXPECT_EQ(CountEntries(dir), 1);  // no result.yaml.tmp.<pid> left behind
}

TEST(ReadFileToString, UnreadableFileIsNamed) {
  const std::string dir = ScratchDir("read_unreadable");
  WriteText(dir + "/camera.xml", "<root/>");
  ::chmod((dir + "/camera.xml").c_str(), 0);
  // Root ignores file permissions (CI runs as root): read as the unprivileged user 'nobody'
  // (uid 65534) for the duration of the call, then take root back.
  const bool root = ::geteuid() == 0;
  if (root) {
    ASSERT_EQ(::seteuid(65534), 0);
  }
  const IoError e = CatchIoError([&] { ReadFileToString(dir + "/camera.xml"); });
  if (root) {
    ASSERT_EQ(::seteuid(0), 0);
  }
  EXPECT_TRUE(MessageNames(e, "camera.xml", "", "permission denied"));
}

TEST(FormatDouble, IsShortestRoundTrip) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-0.413401), "-0.413401");
  EXPECT_EQ(FormatDouble(1e-300), "1e-300");
  const double x = std::nextafter(1.0, 2.0);
  EXPECT_EQ(std::stod(FormatDouble(x)), x);
}

}  // namespace
}  // namespace handeye::io
