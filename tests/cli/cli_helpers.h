// Runs the handeye command in-process and reads its outputs.
#pragma once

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
// Names of all files below a folder (relative), sorted; empty when the folder does not exist.
std::vector<std::string> ListFiles(const std::string& dir);

}  // namespace handeye::test
