// Output safety against unusual --out values and an unfriendly file system (tools/cli/src/output.h,
// docs/BAD_INPUT.md "Output folders"): empty, over-long and non-UTF-8 names, symlink loops and
// dangling symlinks, devices and FIFOs, read-only folders and a full disk. Every case: exit 2, a
// message naming --out, nothing written, earlier results byte-identical.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_helpers.h"
#include "handeye/cli/cli.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

class HostileOutput : public test::RejectedRunTest {
 protected:
  void SetUp() override {
    MakeFolders("hostile_out_");
    ASSERT_EQ(RunCli({"simulate", "--out", data_, "--samples", "6", "--seed", "9"}).code, 0);
  }
  std::vector<std::string> Calibrate(const std::string& out) {
    return {"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", out};
  }
  // Runs the command in a child process (as `uid` when non-negative, with files capped at
  // `fsize` bytes when non-zero); returns its exit code, its stderr in *err.
  int RunInChild(const std::vector<std::string>& args, int uid, rlim_t fsize, std::string* err) {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) return -1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(pipe_fds[0]);
      if (fsize > 0) {
        signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG, as on a full disk
        rlimit r{fsize, fsize};
        setrlimit(RLIMIT_FSIZE, &r);
      }
      if (uid >= 0 && (setgid(static_cast<gid_t>(uid)) != 0 || setuid(static_cast<uid_t>(uid)) != 0)) _exit(126);
      const test::CliRun r = RunCli(args);
      // Through a pipe: a file would be cut off by the child's own size limit.
      for (std::size_t done = 0; done < r.err.size();) {
        const ssize_t n = write(pipe_fds[1], r.err.data() + done, r.err.size() - done);
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
      }
      _exit(r.code);
    }
    close(pipe_fds[1]);
    err->clear();
    char buffer[4096];
    for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof(buffer))) > 0;) err->append(buffer, static_cast<std::size_t>(n));
    close(pipe_fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
};

TEST_F(HostileOutput, EmptyOutIsAUsageError) { ExpectRejected(Calibrate(""), {"--out is empty"}); }

TEST_F(HostileOutput, OverlongNamesAreUsageErrors) {
  ExpectRejected(Calibrate(root_ + "/" + std::string(300, 'x')), {"is 300 bytes, more than the 255 a file name can be"});
  std::string deep = root_;
  while (deep.size() < 5000) deep += "/" + std::string(100, 'd');
  ExpectRejected(Calibrate(deep), {"more than a path can be"});
}

TEST_F(HostileOutput, InvalidUtf8InAnyArgumentIsAUsageError) {
  ExpectRejected({"calibrate", "--dataset", data_ + "\xff\xfe", "--out", out_}, {"is not valid UTF-8"});
  ExpectRejected(Calibrate(root_ + "/r\xc3"), {"argument 7", "is not valid UTF-8"});
  ExpectRejected(Calibrate(root_ + "/r\xc0\xaf"), {"is not valid UTF-8"});  // overlong '/'
}

TEST_F(HostileOutput, SymlinkLoopsAndDanglingSymlinks) {
  fs::create_symlink("loop", root_ + "/loop");
  ExpectRejected(Calibrate(root_ + "/loop"), {"--out " + root_ + "/loop"});
  ExpectRejected(Calibrate(root_ + "/loop/inside"), {"--out " + root_ + "/loop/inside"});
  fs::create_symlink("nowhere", root_ + "/dangling");
  ExpectRejected(Calibrate(root_ + "/dangling"), {"is a symbolic link to", "which does not exist"});
  // A link inside the dataset that points back above it, as a bind mount would.
  fs::create_directory_symlink("..", data_ + "/up");
  ExpectRejected(Calibrate(data_ + "/up"), {"contains the folder " + data_});
}

TEST_F(HostileOutput, OutThroughASymlinkReplacesTheTargetAndKeepsTheLink) {
  const std::string real = root_ + "/real";
  ASSERT_EQ(RunCli(Calibrate(real)).code, 0);
  fs::create_directory_symlink("real", root_ + "/alias");
  const test::CliRun r = RunCli({"calibrate", "--dataset", data_, "--method", "visp", "--out", root_ + "/alias"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(root_ + "/alias"));
  EXPECT_TRUE(fs::exists(real + "/visp/result.json"));
  EXPECT_FALSE(fs::exists(real + "/opencv-park"));
}

TEST_F(HostileOutput, DevicesAndFifosAreNeverWrittenTo) {
  const std::vector<std::string> tcp = {"tcp", "--poses", data_, "--out"};
  for (const std::string& dev : {std::string("/dev/null"), std::string("/dev/full")}) {
    std::vector<std::string> args = tcp;
    args.push_back(dev);
    args.push_back("--force");
    ExpectRejected(args, {"is not a regular file"});
  }
  ASSERT_EQ(mkfifo((root_ + "/pipe").c_str(), 0644), 0);
  ExpectRejected({"tcp", "--poses", data_, "--out", root_ + "/pipe", "--force"}, {"is not a regular file"});
  ExpectRejected(Calibrate(root_ + "/pipe"), {"exists and is not a folder"});
}

TEST_F(HostileOutput, AReadOnlyFolderIsAnInputErrorWithNothingWritten) {
  const std::string locked = root_ + "/locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  // As root the permission bits do not apply: the run then drops to an unprivileged user.
  const int uid = geteuid() == 0 ? 65534 : -1;
  if (uid >= 0) {
    fs::permissions(root_, fs::perms::all);
    fs::permissions(data_, fs::perms::all, fs::perm_options::add);
  }
  std::string err;
  const int code = RunInChild(Calibrate(locked + "/results"), uid, 0, &err);
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("Permission denied"), std::string::npos) << err;
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST_F(HostileOutput, AFullDiskFailsTheRunAndKeepsTheEarlierResults) {
  const std::string result = root_ + "/result";
  ASSERT_EQ(RunCli(Calibrate(result)).code, 0);
  const auto before = test::Snapshot(result);
  // Every write beyond 300 bytes fails with EFBIG, as ENOSPC would on a full disk.
  std::string err;
  const int code = RunInChild({"calibrate", "--dataset", data_, "--out", result}, -1, 300, &err);
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("File too large"), std::string::npos) << err;
  EXPECT_EQ(test::Snapshot(result), before);
  for (const auto& e : fs::directory_iterator(root_))
    EXPECT_EQ(e.path().filename().string().find(".staged"), std::string::npos) << e.path();
}

TEST_F(HostileOutput, OutEqualToAnInputFileOrAHardLinkOfOne) {
  ExpectRejected(Calibrate(data_ + "/pose_fPe_2.yaml"), {"pose_fPe_2.yaml lies inside the folder " + data_ + " (--dataset)"});
  // A hard link has no name in common with its input: only the device and inode tell.
  const std::string results = root_ + "/results";
  ASSERT_EQ(RunCli(Calibrate(results)).code, 0);
  fs::create_hard_link(data_ + "/camera.xml", root_ + "/cam.xml");
  ExpectRejected({"evaluate", "--dataset", data_, "--result", results, "--ground-truth-free", "--out", root_ + "/cam.xml", "--force"},
                 {"--out " + root_ + "/cam.xml has 1 other hard link(s): handeye never replaces such a file"});
  EXPECT_EQ(test::ReadText(root_ + "/cam.xml"), test::ReadText(data_ + "/camera.xml"));
}

}  // namespace
}  // namespace handeye
