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
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && rel != ".handeye-output") files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::map<std::string, std::string> Snapshot(const std::string& dir) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> files;
  std::error_code ec;
  const fs::file_status top = fs::symlink_status(dir, ec);
  if (fs::is_regular_file(top)) {
    files[""] = ReadText(dir);
    return files;
  }
  if (!fs::is_directory(top)) return files;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string rel = fs::relative(it->path(), dir, ec).string();
    const fs::file_status s = it->symlink_status(ec);
    if (fs::is_symlink(s)) files[rel] = "-> " + fs::read_symlink(it->path(), ec).string();
    else if (fs::is_regular_file(s)) files[rel] = ReadText(it->path().string());
    else if (fs::is_directory(s)) files[rel + "/"] = "";
    else files[rel] = "(special)";
  }
  return files;
}

void RejectedRunTest::MakeFolders(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  root_ = ScratchDir(prefix + info->name());
  data_ = root_ + "/data";
  out_ = root_ + "/out";
  // An earlier result: a handeye output (replaceable), which a rejected run must leave as it is.
  const CliRun earlier = RunCli({"simulate", "--out", out_, "--samples", "3", "--seed", "3"});
  ASSERT_EQ(earlier.code, 0) << earlier.err;
  earlier_ = Snapshot(out_);
  ASSERT_GT(earlier_.size(), 3u);
}

void RejectedRunTest::ExpectRejected(const std::vector<std::string>& args,
                                     const std::vector<std::string>& needles) {
  const CliRun r = RunCli(args);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  for (const std::string& n : needles)
    EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
  EXPECT_EQ(Snapshot(out_), earlier_) << "the earlier result in " << out_ << " changed";
  for (const auto& e : std::filesystem::directory_iterator(root_))
    EXPECT_EQ(e.path().filename().string().find(".staged"), std::string::npos) << e.path();
}

}  // namespace handeye::test
