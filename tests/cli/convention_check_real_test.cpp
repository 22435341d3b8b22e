// handeye check on the real recordings of ../shared/datasets: each is found consistent as
// declared, and a deliberately wrong manifest on each (another Euler order, degrees for radians,
// inverted, mm, a transposed matrix) is caught, by the check or by the load, with exit 2 and
// nothing written. The wrong manifests live in overlay folders (symbolic links to the shared
// files plus a dataset.yaml) in the test's scratch folder; ../shared is never written.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.h"
#include "handeye/test/datasets.h"
#include "handeye/test/recordings.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

using test::Recording;
using test::Recordings;

// A folder that links every entry of the recording and adds its manifest plus `extra` as
// dataset.yaml.
std::string Overlay(const std::string& src, const Recording& r, const std::string& name, const std::string& extra) {
  const std::string dir = test::ScratchDir("overlay_" + name);
  for (const auto& e : fs::directory_iterator(src)) fs::create_symlink(e.path(), fs::path(dir) / e.path().filename());
  test::WriteText(dir + "/dataset.yaml", std::string(r.manifest) + extra);
  if (std::string(r.name) == "rwhe-kuka1") test::WriteText(dir + "/intrinsics.yaml", test::RwheKuka1Intrinsics());
  return dir;
}

std::vector<std::string> Args(const std::string& command, const std::string& dir) { return {command, "--dataset", dir}; }

TEST(ConventionCheckReal, EveryRecordingIsConsistentAsDeclared) {
  for (const Recording& r : Recordings()) {
    SCOPED_TRACE(r.name);
    HANDEYE_REQUIRE_SHARED_DATASET(src, r.name);
    const std::string dir = Overlay(src, r, std::string(r.name) + "_declared", "");
    const std::string out = test::ScratchDir(std::string("check_") + r.name);
    std::vector<std::string> args = Args("check", dir);
    args.insert(args.end(), {"--out", out});
    const test::CliRun run = RunCli(args);
    ASSERT_EQ(run.code, 0) << run.out << run.err;
    EXPECT_NE(run.out.find("convention check: consistent:"), std::string::npos) << run.out;
    const nlohmann::json j = test::ReadJson(out + "/check.json");
    EXPECT_EQ(j.at("verdict"), "consistent") << j.dump(2).substr(0, 2000);
    EXPECT_TRUE(j.at("candidates").at(0).at("declared").get<bool>());
    EXPECT_LE(j.at("candidates").at(0).at("score").get<double>(), 3.0);
  }
}

struct Wrong {
  const char* recording;
  const char* what;
  const char* manifest;
  const char* expect;  // in the message
};

// Each wrong manifest, and what the message must say.
std::vector<Wrong> WrongManifests() {
  return {
      // theta-u vectors declared as Euler angles (another representation / Euler order).
      {"visp-panda-d435-2022", "euler", "robot_poses: {rotation: euler, sequence: xyz, axes: intrinsic}\n", "rotation: rotation-vector"},
      {"visp-panda-d435-2022", "degrees", "robot_poses: {angle_unit: deg}\n", "angle_unit: rad"},
      {"visp-panda-d435-2022", "inverted", "robot_poses: {direction: flange_from_base}\n", "direction: base_from_flange"},
      {"visp-panda-d435-2022", "mm", "robot_poses: {translation_unit: mm}\n", "translation_unit: m"},
      {"visp-franka-d435-2025", "euler", "robot_poses: {rotation: euler, sequence: zyx, axes: extrinsic}\n", "rotation: rotation-vector"},
      {"visp-franka-d435-2025", "degrees", "robot_poses: {angle_unit: deg}\n", "angle_unit: rad"},
      {"visp-franka-d435-2025", "inverted", "robot_poses: {direction: flange_from_base}\n", "direction: base_from_flange"},
      {"visp-franka-d435-2025", "mm", "robot_poses: {translation_unit: mm}\n", "translation_unit: m"},
      {"rwhe-kuka1", "inverted", "robot_poses: {direction: flange_from_base}\n", "direction: base_from_flange"},
      {"rwhe-kuka1", "column-major", "robot_poses: {matrix_order: column-major}\n", "last matrix row"},
      {"rwhe-kuka1", "mm", "robot_poses: {translation_unit: mm}\n", "translation_unit: m"},
      // jin3d: Rz Ry Rx by axis declared as Rx Ry Rz, radians as degrees, inverted, m for mm.
      {"jin3d-eyeinhand-d415", "euler", "robot_poses: {euler: xyz}\n", "axes: extrinsic"},
      {"jin3d-eyeinhand-d415", "degrees", "robot_poses: {angle_unit: deg}\n", "angle_unit: rad"},
      {"jin3d-eyeinhand-d415", "inverted", "robot_poses: {direction: flange_from_base}\n", "direction: base_from_flange"},
      {"jin3d-eyeinhand-d415", "m", "robot_poses: {translation_unit: m}\n", "translation_unit"},
  };
}

TEST(ConventionCheckReal, WrongManifestsAreCaughtBeforeCalibrating) {
  for (const Wrong& w : WrongManifests()) {
    SCOPED_TRACE(std::string(w.recording) + " " + w.what);
    HANDEYE_REQUIRE_SHARED_DATASET(src, w.recording);
    const Recording* rec = nullptr;
    static const std::vector<Recording> all = Recordings();
    for (const Recording& r : all)
      if (std::string(r.name) == w.recording) rec = &r;
    const std::string dir = Overlay(src, *rec, std::string(w.recording) + "_" + w.what, w.manifest);
    const test::CliRun check = RunCli(Args("check", dir));
    EXPECT_EQ(check.code, 2) << check.out << check.err;
    const std::string text = check.out + check.err;
    EXPECT_NE(text.find(w.expect), std::string::npos) << text;
    // calibrate stops too, and writes nothing.
    const std::string out = test::ScratchDir(std::string("calib_") + w.recording + "_" + w.what) + "/result";
    std::vector<std::string> args = Args("calibrate", dir);
    args.insert(args.end(), {"--method", "park", "--out", out});
    const test::CliRun calib = RunCli(args);
    EXPECT_EQ(calib.code, 2) << calib.out << calib.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace handeye
