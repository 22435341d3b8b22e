// Reliability of the CLI (docs/reliability.md): a result.json that was edited or corrupted is
// rejected by `evaluate` instead of being used; a dataset in the wrong unit is rejected naming the
// file; and a calibrate run that dies mid-write (killed by the kernel when a file exceeds
// RLIMIT_FSIZE, or by SIGKILL) leaves the earlier results in the output folder byte-identical.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "cli_helpers.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

// Every file under `dir` with its content.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = test::ReadText(e.path().string());
  return files;
}

class Reliability : public test::RejectedRunTest {
 protected:
  void SetUp() override {
    MakeFolders("rel_");
    ASSERT_EQ(RunCli({"simulate", "--out", data_, "--samples", "8", "--seed", "11"}).code, 0);
  }
  // A calibrate run of the real binary in a child process; `limit_bytes` > 0 caps the size of any
  // file it writes (the kernel kills it with SIGXFSZ when a write crosses it).
  pid_t Spawn(const std::string& out, rlim_t limit_bytes) {
    const pid_t pid = fork();
    if (pid == 0) {
      if (limit_bytes > 0) {
        rlimit r{limit_bytes, limit_bytes};
        setrlimit(RLIMIT_FSIZE, &r);
      }
      execl(HANDEYE_CLI_BINARY, "handeye", "calibrate", "--dataset", data_.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    return pid;
  }
};

TEST_F(Reliability, EvaluateRejectsAResultWhoseRotationWasEdited) {
  const std::string result = root_ + "/result";
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result, "--method", "opencv-park"}).code, 0);
  const std::string file = result + "/opencv-park/result.json";
  nlohmann::json j = test::ReadJson(file);
  // The simulated mount turns 90 deg about z, so entry (0, 0) is near zero: add to it.
  j["flange_from_cam"]["matrix"][0][0] = j["flange_from_cam"]["matrix"][0][0].get<double>() + 0.01;
  test::WriteText(file, j.dump(2));
  const test::CliRun r = RunCli({"evaluate", "--dataset", data_, "--result", result});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file + ": 'flange_from_cam'.matrix: rotation is not orthonormal"), std::string::npos) << r.err;
}

TEST_F(Reliability, EvaluateRejectsATruncatedResult) {
  const std::string result = root_ + "/result";
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result, "--method", "opencv-park"}).code, 0);
  const std::string file = result + "/opencv-park/result.json";
  const std::string text = test::ReadText(file);
  test::WriteText(file, text.substr(0, text.size() / 2));
  const test::CliRun r = RunCli({"evaluate", "--dataset", data_, "--result", result});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file + ": not a result.json: "), std::string::npos) << r.err;
}

TEST_F(Reliability, CalibrateRejectsRobotPosesInMillimetres) {
  // The simulated robot poses rewritten in mm, dataset.yaml still saying nothing (= metres).
  for (const auto& e : fs::directory_iterator(data_)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("pose_fPe_", 0) != 0) continue;
    std::string text = test::ReadText(e.path().string());
    // Lines 4-6 are "  - [t]": multiply the three translations by 1000.
    std::string out;
    std::size_t pos = 0;
    for (int line = 0; pos < text.size(); ++line) {
      const std::size_t end = text.find('\n', pos);
      std::string l = text.substr(pos, end - pos);
      if (line >= 3 && line <= 5) {
        const double v = std::stod(l.substr(l.find('[') + 1));
        l = "  - [" + std::to_string(1000.0 * v) + "]";
      }
      out += l + "\n";
      pos = end + 1;
    }
    test::WriteText(e.path().string(), out);
  }
  ExpectRejected({"calibrate", "--dataset", data_, "--out", out_},
                 {data_ + "/pose_fPe_", "robot flange positions: median |t| = ", "looks like millimetres",
                  "translation_unit: mm"});
}

TEST_F(Reliability, RunKilledWhileWritingLeavesEarlierResultsIntact) {
  const std::string result = root_ + "/result";
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result}).code, 0);
  const auto before = Snapshot(result);
  ASSERT_GE(before.size(), 10u);
  // 1 KiB: the eMc.yaml files (~150 bytes) fit, every result.json (several KiB) does not, so the
  // run dies in the middle of writing its first result.json, after other files of the run.
  const pid_t pid = Spawn(result, 1024);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run was expected to be killed, exit status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGXFSZ);
  EXPECT_EQ(Snapshot(result), before);
  // The next run is not disturbed by what the killed one left, and replaces the results; a file
  // added to them since makes it ask for --force first.
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result}).code, 0);
  test::WriteText(result + "/opencv-park/marker.txt", "from before");
  const test::CliRun refused = RunCli({"calibrate", "--dataset", data_, "--out", result});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("opencv-park/marker.txt (not written by handeye)"), std::string::npos) << refused.err;
  EXPECT_EQ(test::ReadText(result + "/opencv-park/marker.txt"), "from before");
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result, "--force"}).code, 0);
  EXPECT_FALSE(fs::exists(result + "/opencv-park/marker.txt"));
  EXPECT_TRUE(fs::exists(result + "/opencv-park/result.json"));
}

TEST_F(Reliability, RunKilledBySigkillMidRunLeavesEarlierResultsIntact) {
  const std::string result = root_ + "/result";
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--out", result}).code, 0);
  const auto before = Snapshot(result);
  const pid_t pid = Spawn(result, 0);
  // Kill it as soon as its staged folder exists (it exists from the start of the output stage
  // until the final rename).
  const fs::path staged = fs::path(root_) / (".result.staged." + std::to_string(pid));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool seen = false;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(staged)) {
      seen = true;
      break;
    }
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (seen) {
    kill(pid, SIGKILL);
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(Snapshot(result), before);
  } else {
    // The run finished before the poll saw its staged folder: then it must have succeeded and
    // replaced the folder whole (never a mix). Either way no partial output.
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_EQ(Snapshot(result).size(), before.size());
  }
}

}  // namespace
}  // namespace handeye
