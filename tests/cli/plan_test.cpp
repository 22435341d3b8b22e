// `handeye plan --next N` and `--tolerance` (calibrate, check, plan) on the bundled simulated
// datasets: the planned poses come back through the dataset's own robot pose reading (a KUKA-style
// table: appended to it, the loader reads exactly the planned poses), and as ViSP files; the
// tolerance verdicts; every bad flag exits 2 writing nothing; the two modes of `plan` refuse each
// other's flags.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_helpers.h"
#include "handeye/geometry/pose_reading.h"
#include "handeye/io/dataset.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

Pose MatrixPose(const nlohmann::json& m) {
  Pose p = Pose::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) p.matrix()(r, c) = m.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
  return p;
}

double PoseGap(const Pose& a, const Pose& b) { return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff(); }

std::string Row(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(17);
  for (std::size_t k = 0; k < v.size(); ++k) os << (k ? " " : "") << v[k];
  return os.str();
}

// sim-eye-in-hand rewritten as a controller export: robot poses in a table of X Y Z [mm] A B C
// [deg], R = Rz(A) Ry(B) Rx(C) (KUKA), target poses in a table of rotation vectors.
std::string KukaDataset(const std::string& name) {
  const std::string dir = test::ScratchDir(name);
  const io::Dataset src = io::LoadDataset(test::BundledDatasetDir("sim-eye-in-hand"));
  PoseReading kuka;
  kuka.format = RotationFormat::kEuler;
  kuka.euler = *ParseEulerSequence("zyx", true);
  kuka.angles_deg = true;
  kuka.translation_scale_to_m = 1e-3;
  std::ofstream robot(dir + "/poses.txt"), target(dir + "/targets.txt");
  for (const io::DatasetSample& s : src.samples) {
    robot << Row(PoseToValues(kuka, s.base_from_flange)) << "\n";
    target << Row(PoseToValues(PoseReading{}, *s.cam_from_target)) << "\n";
  }
  fs::copy_file(test::BundledDatasetDir("sim-eye-in-hand") + "/camera.xml", dir + "/camera.xml");
  test::WriteText(dir + "/dataset.yaml",
                  "setup: eye-in-hand\ntarget: {type: chessboard, inner_corners: [9, 6], square_size_m: 0.025}\n"
                  "camera: camera.xml\n"
                  "robot_poses: {table: poses.txt, rotation: euler, sequence: zyx, axes: intrinsic, angle_unit: deg, "
                  "translation_unit: mm}\n"
                  "target_poses: {table: targets.txt, rotation: rotation-vector}\n");
  return dir;
}

TEST(PlanCli, NextPosesComeBackThroughTheDatasetsOwnReading) {
  const std::string dir = KukaDataset("plan_kuka");
  const std::string out = test::ScratchDir("plan_kuka_out") + "/next";
  const test::CliRun r = RunCli({"plan", "--next", "3", "--dataset", dir, "--out", out});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("model: closed-loop's information"), std::string::npos) << r.out;
  const nlohmann::json plan = test::ReadJson(out + "/plan.json");
  ASSERT_EQ(plan.at("poses").size(), 3u);
  EXPECT_EQ(plan.at("robot_reading"), "euler intrinsic ZYX, deg, mm");
  // The ids continue the recording's (20 samples).
  EXPECT_EQ(plan.at("poses").at(0).at("id"), "21");
  EXPECT_EQ(plan.at("poses").at(2).at("id"), "23");
  // next_poses.txt appended to the table: the loader reads the planned poses as samples 21-23.
  std::ifstream in(out + "/next_poses.txt");
  std::ofstream table(dir + "/poses.txt", std::ios::app);
  int lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    table << line << "\n";
    ++lines;
  }
  table.close();
  EXPECT_EQ(lines, 3);
  const io::Dataset again = io::LoadDataset(dir);
  ASSERT_EQ(again.samples.size(), 23u);
  double sigma_before = 1e9;
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json& p = plan.at("poses").at(static_cast<std::size_t>(k));
    const Pose planned = MatrixPose(p.at("base_from_flange"));
    const io::DatasetSample& s = again.samples[static_cast<std::size_t>(20 + k)];
    EXPECT_EQ(s.id, p.at("id").get<std::string>());
    EXPECT_LT(PoseGap(s.base_from_flange, planned), 1e-12) << s.id;
    EXPECT_LT(PoseGap(io::ReadVispPoseYaml(out + "/pose_fPe_" + s.id + ".yaml"), planned), 1e-12) << s.id;
    const double sigma = p.at("sigma_after").at("translation_mm").get<double>();
    EXPECT_LE(sigma, sigma_before);
    sigma_before = sigma;
  }
  // The first 20 are untouched.
  const io::Dataset src = io::LoadDataset(test::BundledDatasetDir("sim-eye-in-hand"));
  for (std::size_t k = 0; k < 20; ++k) EXPECT_LT(PoseGap(again.samples[k].base_from_flange, src.samples[k].base_from_flange), 1e-12);
}

TEST(PlanCli, EyeToHandAndTheCriteria) {
  for (const char* criterion : {"a", "d", "random"}) {
    SCOPED_TRACE(criterion);
    const std::string out = test::ScratchDir(std::string("plan_eth_") + criterion) + "/next";
    const test::CliRun r = RunCli({"plan", "--next", "2", "--dataset", test::BundledDatasetDir("sim-eye-to-hand"), "--out",
                                   out, "--criterion", criterion, "--candidates", "300"});
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const nlohmann::json plan = test::ReadJson(out + "/plan.json");
    EXPECT_EQ(plan.at("setup"), "eye-to-hand");
    EXPECT_EQ(plan.at("poses").size(), 2u);
    EXPECT_EQ(plan.at("candidates"), 300);
  }
}

TEST(PlanCli, ToleranceOnCalibrateCheckAndPlan) {
  const std::string data = test::BundledDatasetDir("sim-eye-in-hand");
  const std::string root = test::ScratchDir("plan_tolerance");
  // A tolerance the 20 samples meet, and one they do not.
  test::CliRun met = RunCli({"calibrate", "--dataset", data, "--out", root + "/met", "--method", "closed-loop,park",
                             "--tolerance", "5deg,50mm"});
  ASSERT_EQ(met.code, 0) << met.err;
  EXPECT_NE(met.out.find("tolerance 5.0000 deg, 50.000 mm (closed-loop, 1-sigma"), std::string::npos) << met.out;
  EXPECT_NE(met.out.find("): met"), std::string::npos) << met.out;
  EXPECT_TRUE(test::ReadJson(root + "/met/closed-loop/result.json").at("tolerance").at("met").get<bool>());
  EXPECT_FALSE(test::ReadJson(root + "/met/park/result.json").contains("tolerance"));  // park has no 1-sigma
  const nlohmann::json sigma = test::ReadJson(root + "/met/closed-loop/result.json").at("uncertainty");
  const double rot = sigma.at("rotation_sigma_deg").get<double>(), trans = sigma.at("translation_sigma_mm").get<double>();
  std::ostringstream tight;
  tight << 0.7 * rot << "deg," << 0.7 * trans << "mm";
  test::CliRun not_met = RunCli({"calibrate", "--dataset", data, "--out", root + "/not", "--method", "closed-loop",
                                 "--tolerance", tight.str()});
  ASSERT_EQ(not_met.code, 0) << not_met.err;
  EXPECT_NE(not_met.out.find("): not met; "), std::string::npos) << not_met.out;
  EXPECT_NE(not_met.out.find("planned pose(s) would meet it (handeye plan --next "), std::string::npos) << not_met.out;
  const nlohmann::json t = test::ReadJson(root + "/not/closed-loop/result.json").at("tolerance");
  ASSERT_TRUE(t.at("planned_poses_to_meet").is_number()) << t;
  const int n = t.at("planned_poses_to_meet").get<int>();
  EXPECT_GE(n, 1);
  // check: the 1-sigma of the default method (closed-loop here: no images) and the same verdict.
  test::CliRun check = RunCli({"check", "--dataset", data, "--tolerance", tight.str()});
  ASSERT_EQ(check.code, 0) << check.err;
  EXPECT_NE(check.out.find("1-sigma (closed-loop with its defaults, if calibrated now): rotation"), std::string::npos)
      << check.out;
  EXPECT_NE(check.out.find(std::to_string(n) + " planned pose(s) would meet it"), std::string::npos) << check.out;
  // plan --tolerance: exactly that many poses, the last within the tolerance.
  test::CliRun plan = RunCli({"plan", "--dataset", data, "--tolerance", tight.str(), "--out", root + "/plan"});
  ASSERT_EQ(plan.code, 0) << plan.err;
  const nlohmann::json pj = test::ReadJson(root + "/plan/plan.json");
  EXPECT_EQ(pj.at("poses").size(), static_cast<std::size_t>(n));
  EXPECT_EQ(pj.at("tolerance").at("planned_poses_to_meet"), n);
  EXPECT_LE(pj.at("poses").back().at("sigma_after").at("translation_mm").get<double>(), 0.7 * trans * (1 + 1e-9));
}

class PlanRejected : public test::RejectedRunTest {
 protected:
  void SetUp() override { MakeFolders("plan_bad_"); }
  void Expect(std::vector<std::string> extra, const std::vector<std::string>& needles) {
    std::vector<std::string> args = {"plan", "--out", out_, "--force"};
    args.insert(args.end(), extra.begin(), extra.end());
    ExpectRejected(args, needles);
  }
};

TEST_F(PlanRejected, BadFlags) {
  const std::string data = test::BundledDatasetDir("sim-eye-in-hand");
  Expect({"--next", "3"}, {"give --dataset DIR"});
  Expect({"--next", "0", "--dataset", data}, {"--next 0 plans nothing"});
  Expect({"--next", "-1", "--dataset", data}, {"--next must be >= 0"});
  Expect({"--next", "3", "--dataset", data, "--criterion", "e"}, {"--criterion e: expected d, a or random"});
  Expect({"--next", "3", "--dataset", data, "--tolerance", "0.1deg"}, {"--tolerance must be a rotation and a translation"});
  Expect({"--next", "3", "--dataset", data, "--tolerance", "0.1deg,0.2deg"}, {"--tolerance must be"});
  Expect({"--next", "3", "--dataset", data, "--box", "1,2,3"}, {"--box must be six lengths"});
  Expect({"--next", "3", "--dataset", data, "--box", "1,2,3,0,5,6"}, {"--box: each minimum must be below its maximum"});
  Expect({"--next", "3", "--dataset", data, "--method", "park"}, {"--method park: computes no uncertainty"});
  Expect({"--next", "3", "--dataset", data, "--method", "grid"}, {"--method grid: the grid method has its own motion set"});
  Expect({"--next", "3", "--dataset", data, "--step", "10mm"}, {"--step: applies to the grid method's motion set"});
  Expect({"--next", "3", "--dataset", data, "--loss", "huber"}, {"--loss", "this dataset uses closed-loop"});
  Expect({"--next", "3", "--dataset", data, "--box", "10,10,10,10.1,10.1,10.1"},
         {"no candidate pose passed the checks", "with the target out of view"});
  Expect({"--next", "3", "--dataset", root_ + "/missing"}, {"missing"});
  // The grid mode refuses the next-pose flags, and needs --start.
  Expect({}, {"plan needs --next N --dataset DIR"});
  Expect({"--candidates", "100"}, {"--candidates: applies to the next-pose plan of a recording"});
  Expect({"--method", "grid", "--start", data + "/pose_fPe_1.yaml", "--candidates", "100"},
         {"--candidates: applies to the next-pose plan of a recording"});
  // Without --force a folder that is not a handeye output is refused (docs/CLI.md "Output safety").
  const std::string user = root_ + "/user";
  std::filesystem::create_directories(user);
  test::WriteText(user + "/notes.txt", "someone's notes");
  ExpectRejected({"plan", "--out", user, "--next", "3", "--dataset", data}, {user, "Pass --force to replace it"});
  EXPECT_EQ(test::ReadText(user + "/notes.txt"), "someone's notes");
  // calibrate and check refuse a bad tolerance before reading anything.
  ExpectRejected({"calibrate", "--dataset", data, "--out", out_, "--tolerance", "0.1,0.5"}, {"--tolerance must be"});
  ExpectRejected({"check", "--dataset", data, "--out", out_, "--tolerance", "1deg,-1mm"}, {"--tolerance must be"});
}

}  // namespace
}  // namespace handeye
