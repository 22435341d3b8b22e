#include "cli_helpers.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "handeye/cli/cli.h"
#include "handeye/test/datasets.h"

namespace handeye::test {

CliRun RunCli(const std::vector<std::string>& args) {
  std::vector<std::string> storage = {"handeye"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  std::ostringstream out, err;
  CliRun run;
  run.code = cli::RunMain(static_cast<int>(argv.size()), argv.data(), out, err);
  run.out = out.str();
  run.err = err.str();
  return run;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

Pose PoseFromJson(const nlohmann::json& j) {
  Pose p = Pose::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) p.matrix()(r, c) = j.at("matrix").at(r).at(c).get<double>();
  return p;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::vector<std::string> ListFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).string());
  std::sort(files.begin(), files.end());
  return files;
}

void RejectedRunTest::MakeFolders(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  root_ = ScratchDir(prefix + info->name());
  data_ = root_ + "/data";
  out_ = root_ + "/out";
  std::filesystem::create_directories(out_);
  WriteText(out_ + "/earlier.txt", "earlier result");
}

void RejectedRunTest::ExpectRejected(const std::vector<std::string>& args,
                                     const std::vector<std::string>& needles) {
  const CliRun r = RunCli(args);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  for (const std::string& n : needles)
    EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
  EXPECT_EQ(ListFiles(out_), std::vector<std::string>{"earlier.txt"});
  EXPECT_EQ(ReadText(out_ + "/earlier.txt"), "earlier result");
  for (const auto& e : std::filesystem::directory_iterator(root_))
    EXPECT_EQ(e.path().filename().string().find(".staged"), std::string::npos) << e.path();
}

}  // namespace handeye::test
