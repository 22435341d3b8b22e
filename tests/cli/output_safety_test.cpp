// Output safety (tools/cli/src/output.h, docs/CLI.md "Output safety"): no command writes over,
// into or above its inputs, or replaces a folder that is not a handeye output without --force.
// The property test runs every command that has --out (cli::CommandsWithOut, so a new command is
// covered the day it exists) with --out set to the dataset, each folder above it, symlinks and
// other spellings of them, its files, and an unrelated non-empty folder: every file of the scratch
// tree is byte-identical afterwards and the exit code is 2.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <iostream>
#include <map>

#include "cli_helpers.h"
#include "handeye/cli/cli.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

// How to run each command that has --out, with its inputs in the scratch tree.
struct CommandCase {
  std::function<std::vector<std::string>(const std::string& out)> args;
  bool file_output = false;  // --out is one file
  bool has_inputs = true;
  bool folder_input = true;  // the dataset folder is an input (plan --method grid reads one file of it)
};

// A recorded dataset (no handeye marker: a user's data), a handeye result folder, an unrelated
// folder and file, and a symlink to the dataset, in one scratch tree.
class OutputSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = test::ScratchDir("os_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    parent_ = root_ + "/parent";
    data_ = parent_ + "/data";
    ASSERT_EQ(RunCli({"simulate", "--out", data_, "--samples", "6", "--seed", "4"}).code, 0);
    fs::remove(data_ + "/.handeye-output");  // a recording, not something handeye made
    results_ = root_ + "/results";
    ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", results_}).code, 0);
    other_ = root_ + "/other";
    fs::create_directories(other_);
    test::WriteText(other_ + "/notes.txt", "someone's notes");
    test::WriteText(parent_ + "/sibling.txt", "beside the dataset");
    fs::create_directory_symlink("parent/data", root_ + "/link");
    fs::create_hard_link(data_ + "/pose_fPe_1.yaml", root_ + "/hard.yaml");
    fs::create_hard_link(data_ + "/camera.xml", root_ + "/hard.xml");
    before_ = test::Snapshot(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs the command and checks the contract: exit 2, a message about --out, nothing touched.
  void ExpectRefused(const std::vector<std::string>& args, const std::string& needle = "--out") {
    const test::CliRun r = RunCli(args);
    std::string line;
    for (const std::string& a : args) line += " " + a;
    EXPECT_EQ(r.code, 2) << line << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << line << "\nmissing '" << needle << "' in: " << r.err;
    EXPECT_EQ(test::Snapshot(root_), before_) << line << ": the scratch tree changed";
    ++runs_;
  }

  // Every --out of the contract for one command case: the dataset under other names, the folders
  // above it, an unrelated folder, and (by its kind of output) its input files.
  void ExpectEveryOutRefused(const std::string& name, const CommandCase& c, const std::vector<std::string>& dataset_spellings,
                             const std::vector<std::string>& ancestors) {
    std::vector<std::string> outs = dataset_spellings;
    outs.insert(outs.end(), ancestors.begin(), ancestors.end());
    outs.push_back(other_);
    if (c.file_output) {
      // Its input files, under their own names, through a hard link, and files inside the dataset.
      for (const std::string& f : {data_ + "/pose_fPe_1.yaml", data_ + "/camera.xml", data_ + "/dataset.yaml",
                                   root_ + "/hard.yaml", root_ + "/hard.xml", root_ + "/link/camera.xml",
                                   data_ + "/new.xml", data_ + "/new.yaml", data_ + "/evaluation.json"})
        outs.push_back(f);
      if (name == "evaluate") outs.push_back(results_ + "/opencv-park/result.json");  // its input
    } else if (c.has_inputs) {
      outs.push_back(data_ + "/pose_fPe_1.yaml");  // an input file where the folder is to go
      if (c.folder_input) outs.push_back(data_ + "/sub");  // a folder inside the dataset
    }
    for (const std::string& out : outs) {
      ExpectRefused(c.args(out));
      // --force replaces someone else's folder, never an input or a folder above one.
      if (out != other_ && (c.has_inputs || out == ancestors.back())) {
        std::vector<std::string> forced = c.args(out);
        forced.push_back("--force");
        ExpectRefused(forced);
      }
    }
  }

  std::string root_, parent_, data_, results_, other_;
  std::map<std::string, std::string> before_;
  int runs_ = 0;  // refused runs checked
};

std::map<std::string, CommandCase> Cases(const std::string& data, const std::string& results) {
  std::map<std::string, CommandCase> c;
  c["calibrate"] = {[=](const std::string& o) {
    return std::vector<std::string>{"calibrate", "--dataset", data, "--method", "opencv-park", "--out", o};
  }};
  c["compare"] = {[=](const std::string& o) {
    return std::vector<std::string>{"compare", "--dataset", data, "--methods", "opencv-park", "--no-progress", "--out", o};
  }};
  c["check"] = {[=](const std::string& o) { return std::vector<std::string>{"check", "--dataset", data, "--out", o}; }};
  c["detect"] = {[=](const std::string& o) { return std::vector<std::string>{"detect", "--dataset", data, "--out", o}; }};
  c["evaluate"] = {[=](const std::string& o) {
    return std::vector<std::string>{"evaluate", "--dataset", data, "--result", results, "--ground-truth-free", "--out", o};
  }, true};
  c["intrinsics"] = {[=](const std::string& o) {
    return std::vector<std::string>{"intrinsics", "--dataset", data, "--board", "9x6", "--square", "0.025", "--out", o};
  }, true};
  c["tcp"] = {[=](const std::string& o) { return std::vector<std::string>{"tcp", "--poses", data, "--out", o}; }, true};
  c["plan"] = {[=](const std::string& o) {
    return std::vector<std::string>{"plan", "--method", "grid", "--start", data + "/pose_fPe_1.yaml", "--out", o};
  }, false, true, false};
  // plan's other mode: the next poses of a recording, which reads the whole dataset.
  c["plan --next"] = {[=](const std::string& o) {
    return std::vector<std::string>{"plan", "--next", "2", "--dataset", data, "--out", o};
  }};
  // export reads the results folder, not the dataset: the dataset is someone's folder to it
  // (ExportIntoItsResultsIsRefused checks its own input).
  c["export"] = {[=](const std::string& o) { return std::vector<std::string>{"export", "--result", results, "--out", o}; },
                 false, false};
  c["repeatability"] = {[](const std::string& o) { return std::vector<std::string>{"repeatability", "--runs", "2", "--out", o}; },
                        false, false};
  c["simulate"] = {[](const std::string& o) { return std::vector<std::string>{"simulate", "--samples", "4", "--out", o}; },
                   false, false};
  return c;
}

TEST_F(OutputSafety, EveryCommandWithOutLeavesItsInputsAndOtherFoldersUntouched) {
  const auto cases = Cases(data_, results_);
  const std::vector<std::string> commands = cli::CommandsWithOut();
  ASSERT_GE(commands.size(), 10u);
  // The dataset under other names, and every folder above it up to the root.
  std::vector<std::string> dataset_spellings = {data_, data_ + "/", data_ + "/.", parent_ + "/../parent/data",
                                                root_ + "/link", root_ + "/link/"};
  std::vector<std::string> ancestors;
  for (fs::path p = fs::path(data_).parent_path();; p = p.parent_path()) {
    ancestors.push_back(p.string());
    if (p == p.root_path()) break;
  }
  ASSERT_GE(ancestors.size(), 3u);  // parent, root, ..., /
  for (const std::string& name : commands) {
    SCOPED_TRACE(name);
    ASSERT_NE(cases.find(name), cases.end()) << "handeye " << name << " takes --out: add it to Cases() with its inputs";
    // Each mode of the command: the case named after it, and those named "<command> <mode>".
    for (const auto& [mode, c] : cases) {
      if (mode != name && mode.rfind(name + " ", 0) != 0) continue;
      SCOPED_TRACE(mode);
      ExpectEveryOutRefused(name, c, dataset_spellings, ancestors);
    }
  }
  std::cout << "output safety: " << commands.size() << " commands, " << runs_ << " refused runs checked\n";
  RecordProperty("refused_runs", runs_);
}

TEST_F(OutputSafety, ExportIntoItsResultsIsRefused) {
  for (const std::string& out : {results_, results_ + "/opencv-park", root_}) {
    ExpectRefused({"export", "--result", results_, "--out", out});
    ExpectRefused({"export", "--result", results_, "--out", out, "--force"});
  }
}

TEST_F(OutputSafety, EveryCommandWithOutHasForce) {
  // --out and --force come together from OutputFlags: a command registering its own --out would
  // have no --force.
  for (const std::string& name : cli::CommandsWithOut()) {
    const test::CliRun r = RunCli({name, "--help"});
    EXPECT_NE(r.out.find("--force"), std::string::npos) << name << ": " << r.out;
  }
}

// Each case of docs/BAD_INPUT.md "Where the output goes", one by one, with its message.
TEST_F(OutputSafety, CalibrateIntoItsDatasetIsRefusedAndTheDatasetKept) {
  ExpectRefused({"calibrate", "--dataset", data_, "--out", data_}, "is the folder " + data_ + " (--dataset)");
  ExpectRefused({"calibrate", "--dataset", data_, "--out", parent_}, "contains the folder " + data_ + " (--dataset)");
  ExpectRefused({"detect", "--dataset", data_, "--out", parent_}, "contains the folder");
  ExpectRefused({"compare", "--dataset", data_, "--no-progress", "--out", data_}, "is the folder");
}

TEST_F(OutputSafety, DatasetGivenThroughASymlinkIsStillTheDataset) {
  ExpectRefused({"calibrate", "--dataset", root_ + "/link", "--out", data_}, "(--dataset)");
  ExpectRefused({"calibrate", "--dataset", root_ + "/link", "--out", parent_}, "contains");
}

TEST_F(OutputSafety, OutDotFromTheFolderHoldingTheDataset) {
  const fs::path cwd = fs::current_path();
  fs::current_path(parent_);
  const test::CliRun r = RunCli({"calibrate", "--dataset", "data", "--out", "."});
  fs::current_path(cwd);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + fs::path(parent_).string() + " contains the folder data (--dataset)"), std::string::npos)
      << r.err;
  EXPECT_EQ(test::Snapshot(root_), before_);
}

TEST_F(OutputSafety, AnUnrelatedNonEmptyFolderNeedsForce) {
  ExpectRefused({"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", other_},
                "it is not empty and not a handeye output (no .handeye-output file). Pass --force");
  const test::CliRun forced = RunCli({"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", other_, "--force"});
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_FALSE(fs::exists(other_ + "/notes.txt"));
  EXPECT_TRUE(fs::exists(other_ + "/opencv-park/result.json"));
}

TEST_F(OutputSafety, AnEarlierOutputIsReplacedWholeAndAnEmptyFolderFilled) {
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--method", "visp", "--out", results_}).code, 0);
  EXPECT_EQ(test::ListFiles(results_), (std::vector<std::string>{"check.json", "summary.txt", "visp/eMc.yaml", "visp/result.json"}));
  const std::string empty = root_ + "/empty";
  fs::create_directories(empty);
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--method", "visp", "--out", empty}).code, 0);
  EXPECT_TRUE(fs::exists(empty + "/visp/result.json"));
  EXPECT_TRUE(fs::exists(empty + "/.handeye-output"));
  EXPECT_NE(test::ReadText(empty + "/.handeye-output").find("visp/result.json"), std::string::npos);
  for (const auto& e : fs::directory_iterator(root_))
    EXPECT_EQ(e.path().filename().string().find(".staged"), std::string::npos) << e.path();
}

TEST_F(OutputSafety, AFileAddedToOrChangedInAnOutputNeedsForce) {
  const std::vector<std::string> run = {"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", results_};
  test::WriteText(results_ + "/opencv-park/my-notes.txt", "mine");
  before_ = test::Snapshot(root_);
  ExpectRefused(run, "it is a handeye output but holds opencv-park/my-notes.txt (not written by handeye)");
  fs::remove(results_ + "/opencv-park/my-notes.txt");
  test::WriteText(results_ + "/summary.txt", "edited by hand");
  before_ = test::Snapshot(root_);
  ExpectRefused(run, "summary.txt (changed since handeye wrote it)");
  std::vector<std::string> forced = run;
  forced.push_back("--force");
  ASSERT_EQ(RunCli(forced).code, 0);
  EXPECT_NE(test::ReadText(results_ + "/summary.txt"), "edited by hand");
}

TEST_F(OutputSafety, EvaluateAddsItsFileToTheResultsItEvaluates) {
  const test::CliRun ev = RunCli({"evaluate", "--dataset", data_, "--result", results_, "--ground-truth-free"});
  ASSERT_EQ(ev.code, 0) << ev.err;
  EXPECT_TRUE(fs::exists(results_ + "/evaluation.json"));
  EXPECT_NE(test::ReadText(results_ + "/.handeye-output").find("evaluation.json"), std::string::npos);
  // Still a handeye output holding only its own files: the next calibrate replaces it.
  ASSERT_EQ(RunCli({"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", results_}).code, 0);
  EXPECT_FALSE(fs::exists(results_ + "/evaluation.json"));
}

TEST_F(OutputSafety, AFileWhereTheFolderGoesIsNeverReplaced) {
  ExpectRefused({"calibrate", "--dataset", data_, "--out", parent_ + "/sibling.txt"}, "exists and is not a folder");
  ExpectRefused({"calibrate", "--dataset", data_, "--out", parent_ + "/sibling.txt", "--force"}, "exists and is not a folder");
}

TEST_F(OutputSafety, FileOutputsReplaceOnlyFilesHandeyeWrote) {
  const std::vector<std::string> run = {"evaluate", "--dataset", data_, "--result", results_, "--ground-truth-free", "--out"};
  auto with = [&](const std::string& out, bool force = false) {
    std::vector<std::string> a = run;
    a.push_back(out);
    if (force) a.push_back("--force");
    return a;
  };
  const std::string file = root_ + "/evaluation.json";
  const test::CliRun first = RunCli(with(file));
  ASSERT_EQ(first.code, 0) << first.err;
  const test::CliRun again = RunCli(with(file));
  EXPECT_EQ(again.code, 0) << again.err;  // its own earlier file
  before_ = test::Snapshot(root_);
  ExpectRefused(with(parent_ + "/sibling.txt"), "exists and was not written by handeye; pass --force");
  ASSERT_EQ(RunCli(with(parent_ + "/sibling.txt", true)).code, 0);
  EXPECT_NE(test::ReadText(parent_ + "/sibling.txt").find("\"methods\""), std::string::npos);
}

}  // namespace
}  // namespace handeye
