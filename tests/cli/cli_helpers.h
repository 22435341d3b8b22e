// Runs the handeye command in-process and reads its outputs.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"

namespace handeye::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};
CliRun RunCli(const std::vector<std::string>& args);

nlohmann::json ReadJson(const std::string& path);
Pose PoseFromJson(const nlohmann::json& j);
std::string ReadText(const std::string& path);
void WriteText(const std::string& path, const std::string& text);
// Names of all files below a folder (relative), sorted; empty when the folder does not exist. The
// marker of a handeye output folder (.handeye-output) is left out: its own tests look at it.
std::vector<std::string> ListFiles(const std::string& dir);
// Every file and symlink below `dir` (the folder itself when it is a file), with its content or
// link target: equal snapshots mean nothing was touched.
std::map<std::string, std::string> Snapshot(const std::string& dir);

// Base of the bad-input fixtures: root_, data_ and out_ in a scratch folder named after the test,
// and an earlier result in out_ (a handeye output, so a run may replace it) that every rejected
// run must leave byte-identical.
class RejectedRunTest : public ::testing::Test {
 protected:
  void MakeFolders(const std::string& prefix);
  // Runs the command and checks the common contract: exit 2, the message contains every
  // `needles`, the output folder untouched, nothing staged beside it.
  void ExpectRejected(const std::vector<std::string>& args, const std::vector<std::string>& needles);
  std::string root_, data_, out_;
  std::map<std::string, std::string> earlier_;  // Snapshot(out_) before the run
};

}  // namespace handeye::test
