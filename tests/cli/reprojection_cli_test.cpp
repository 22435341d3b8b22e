// handeye calibrate with the issue 7 methods: reprojection on the detected corners of a real
// recording, its 1-sigma in result.json and in the summary, and the new flags' bad values.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.h"
#include "handeye/evaluation/compare.h"
#include "handeye/io/dataset.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/datasets.h"
#include "handeye/test/recordings.h"

namespace handeye {
namespace {

using test::RunCli;

TEST(ReprojectionCli, PandaResultCarriesItsUncertainty) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-panda-d435-2022");
  const std::string out = test::ScratchDir("cli_reprojection") + "/out";
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--board", "9x6", "--square", "0.0262",
                                 "--method", "reprojection,park", "--pairs", "star", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = test::ReadJson(out + "/reprojection/result.json");
  ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
  EXPECT_EQ(j.at("input"), "corner pixels");
  const nlohmann::json& u = j.at("uncertainty");
  ASSERT_TRUE(u.at("available").get<bool>()) << u;
  // 8 images of 54 corners: 864 residuals - 12 parameters. A subpixel detector on a sharp
  // 640x480 board leaves 0.1-1 px; the recorded run gives 0.47 px, 0.082 deg, 0.59 mm (robot
  // noise estimated; 0.51 px, 0.047 deg, 0.30 mm with --exact-robot-poses).
  // With the robot's pose noise estimated (the default), the pixels' dof lie between 2N - 12 - 6
  // per image and 2N - 12 (832 on this recording).
  EXPECT_LE(u.at("dof").get<int>(), 8 * 54 * 2 - 12);
  EXPECT_GE(u.at("dof").get<int>(), 8 * 54 * 2 - 12 - 6 * 8);
  EXPECT_NE(u.at("message").get<std::string>().find("robot rotation"), std::string::npos) << u;
  EXPECT_GT(u.at("noise_sigma").get<double>(), 0.1);
  EXPECT_LT(u.at("noise_sigma").get<double>(), 1.0);
  EXPECT_GT(u.at("translation_sigma_mm").get<double>(), 0.0);
  EXPECT_LT(u.at("translation_sigma_mm").get<double>(), 2.0);
  EXPECT_EQ(u.at("covariance").size(), 6u);
  EXPECT_NE(r.out.find("1-sigma (reprojection)"), std::string::npos) << r.out;
  // park ran with the star pairs; it reports no uncertainty.
  const nlohmann::json p = test::ReadJson(out + "/park/result.json");
  EXPECT_NE(p.at("message").get<std::string>().find("(star)"), std::string::npos) << p.at("message");
  EXPECT_FALSE(p.at("uncertainty").at("available").get<bool>());
}

TEST(ReprojectionCli, PoseFilesAloneCannotFeedReprojection) {
  const std::string out = test::ScratchDir("cli_reprojection_cpo") + "/out";
  const test::CliRun r = RunCli({"calibrate", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"),
                                 "--method", "reprojection", "--out", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("the reprojection method needs"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ReprojectionCli, BadFlagValuesExitTwo) {
  const std::string root = test::ScratchDir("cli_reprojection_flags");
  const std::string data = test::BundledDatasetDir("sim-eye-in-hand");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--pairs", "every"}, {"--loss", "tukey"}, {"--loss-scale", "-1"}}) {
    SCOPED_TRACE(extra[0]);
    // reprojection selected so that the loss flags are checked for their value (with park alone
    // they would be refused as not applying); the flags are checked before the dataset is read.
    std::vector<std::string> args = {"calibrate", "--dataset", data, "--method", "park,reprojection", "--out", root + "/o"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CliRun r = RunCli(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(root + "/o"));
  }
}

// The robot pose noise flags of `handeye calibrate` set ReprojectionOptions: on the Panda recording
// each flag gives the very X that SolveReprojection gives with the library option on the same
// inputs (same code, same detections: equal to 1e-12, a JSON double round trip is exact), and that
// X is not the default one. Measured shifts of the translation from the default (isotropic, hand
// frame, estimated levels; docs/METHOD_REPROJECTION.md): per-axis 0.94 mm, world frame 0.52 mm,
// known levels of 0.1 deg / 1 mm 0.80 mm, full covariance 1.38 mm (settle fraction 0.01); the
// test asserts more than 0.1 mm, five times below the smallest shift and far above the 1e-12
// agreement. result.json records the options used.
TEST(ReprojectionCli, RobotNoiseFlagsChangeTheResultAsTheLibraryOptionsDo) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-panda-d435-2022");
  const io::Dataset dataset = io::LoadDataset(data, test::PandaD435_2022Load());
  const evaluation::DatasetInputs inputs =
      evaluation::PrepareInputs(dataset, evaluation::ObservationOptions{}, /*need_poses=*/true, /*need_points=*/false);
  const MethodInfo* method = FindMethod("reprojection");
  ASSERT_NE(method, nullptr);
  SolverOptions defaults;
  defaults.setup = dataset.setup;
  const HandEyeResult reference = evaluation::RunMethod(*method, inputs, defaults);
  ASSERT_TRUE(reference.usable()) << reference.message;

  struct Case {
    std::vector<std::string> flags;
    void (*set)(ReprojectionOptions*);
    std::string model, frame;
    double rotation_sigma_deg, translation_sigma_mm;
  };
  const std::vector<Case> cases = {
      {{"--robot-noise-model", "per-axis"}, [](ReprojectionOptions* o) { o->robot_noise_model = RobotNoiseModel::kPerAxis; },
       "per-axis", "hand", 0.0, 0.0},
      {{"--robot-noise-frame", "world"}, [](ReprojectionOptions* o) { o->robot_noise_frame = RobotNoiseFrame::kWorld; },
       "isotropic", "world", 0.0, 0.0},
      {{"--robot-rotation-sigma-deg", "0.1", "--robot-translation-sigma-mm", "1"},
       [](ReprojectionOptions* o) {
         o->robot_rotation_sigma_rad = 0.1 * 3.14159265358979323846 / 180.0;
         o->robot_translation_sigma_m = 0.001;
       },
       "isotropic", "hand", 0.1, 1.0},
      {{"--robot-noise-model", "full-covariance", "--settle-fraction", "0.05"},
       [](ReprojectionOptions* o) {
         o->robot_noise_model = RobotNoiseModel::kFullCovariance;
         o->settle_fraction = 0.05;
       },
       "full-covariance", "hand", 0.0, 0.0},
  };
  const std::string root = test::ScratchDir("cli_reprojection_robot_flags");
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Case& k = cases[c];
    SCOPED_TRACE(k.flags[0] + " " + k.flags[1]);
    const std::string out = root + "/out" + std::to_string(c);
    std::vector<std::string> args = {"calibrate", "--dataset", data, "--board", "9x6", "--square", "0.0262",
                                     "--method", "reprojection", "--out", out};
    args.insert(args.end(), k.flags.begin(), k.flags.end());
    const test::CliRun r = RunCli(args);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = test::ReadJson(out + "/reprojection/result.json");
    ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
    const Pose cli = test::PoseFromJson(j.at("flange_from_cam"));

    SolverOptions options = defaults;
    k.set(&options.reprojection);
    const HandEyeResult lib = evaluation::RunMethod(*method, inputs, options);
    ASSERT_TRUE(lib.usable()) << lib.message;
    EXPECT_LT((cli.matrix() - lib.flange_from_cam.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(j.at("uncertainty").at("translation_sigma_mm").get<double>(),
                1000.0 * lib.uncertainty.translation_sigma_m, 1e-9);
    EXPECT_GT(1000.0 * (cli.translation() - reference.flange_from_cam.translation()).norm(), 0.1);

    const nlohmann::json& robot = j.at("reprojection_options").at("robot_noise");
    EXPECT_TRUE(robot.at("modelled").get<bool>());
    EXPECT_EQ(robot.at("model"), k.model);
    EXPECT_EQ(robot.at("frame"), k.frame);
    EXPECT_NEAR(robot.at("rotation_sigma_deg").get<double>(), k.rotation_sigma_deg, 1e-12);
    EXPECT_NEAR(robot.at("translation_sigma_mm").get<double>(), k.translation_sigma_mm, 1e-12);
    EXPECT_NEAR(robot.at("settle_fraction").get<double>(), options.reprojection.settle_fraction, 1e-15);
    EXPECT_EQ(robot.at("rotation_sigma"), k.rotation_sigma_deg > 0 ? "known (per axis)" : "estimated");
    EXPECT_EQ(j.at("reprojection_options").at("loss"), "none");
  }
}

// Every bad value of the reprojection flags, and every flag where it cannot apply: exit 2, the
// message names the flag, nothing written (the earlier result untouched). The flags are checked
// before the dataset is read, so the bundled pose dataset (no images) serves.
class ReprojectionFlagsRejected : public test::RejectedRunTest {
 protected:
  void SetUp() override { MakeFolders("cli_reprojection_bad_"); }
  void Expect(const std::string& methods, const std::vector<std::string>& flags, const std::vector<std::string>& needles) {
    std::vector<std::string> args = {"calibrate", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"),
                                     "--method", methods, "--out", out_};
    args.insert(args.end(), flags.begin(), flags.end());
    ExpectRejected(args, needles);
  }
};

TEST_F(ReprojectionFlagsRejected, UnknownRobotNoiseModel) {
  Expect("reprojection", {"--robot-noise-model", "diagonal"}, {"--robot-noise-model diagonal", "per-axis"});
}
TEST_F(ReprojectionFlagsRejected, UnknownRobotNoiseFrame) {
  Expect("reprojection", {"--robot-noise-frame", "tool"}, {"--robot-noise-frame tool", "hand or world"});
}
TEST_F(ReprojectionFlagsRejected, NegativeRotationSigma) {
  Expect("reprojection", {"--robot-rotation-sigma-deg", "-0.1"}, {"--robot-rotation-sigma-deg -0.1", ">= 0", "degrees"});
}
TEST_F(ReprojectionFlagsRejected, NotANumberRotationSigma) {
  Expect("reprojection", {"--robot-rotation-sigma-deg", "nan"}, {"--robot-rotation-sigma-deg", "finite"});
}
TEST_F(ReprojectionFlagsRejected, NonNumericRotationSigma) {
  Expect("reprojection", {"--robot-rotation-sigma-deg", "0.1deg"}, {"--robot-rotation-sigma-deg"});
}
TEST_F(ReprojectionFlagsRejected, NegativeTranslationSigma) {
  Expect("reprojection", {"--robot-translation-sigma-mm", "-1"}, {"--robot-translation-sigma-mm -1", "millimetres"});
}
TEST_F(ReprojectionFlagsRejected, InfiniteTranslationSigma) {
  Expect("reprojection", {"--robot-translation-sigma-mm", "inf"}, {"--robot-translation-sigma-mm", "finite"});
}
TEST_F(ReprojectionFlagsRejected, NegativeSettleFraction) {
  Expect("reprojection", {"--settle-fraction", "-0.01"}, {"--settle-fraction -0.01", ">= 0"});
}
TEST_F(ReprojectionFlagsRejected, KnownLevelWithFullCovariance) {
  Expect("reprojection", {"--robot-noise-model", "full-covariance", "--robot-translation-sigma-mm", "0.5"},
         {"--robot-translation-sigma-mm", "isotropic or per-axis", "full-covariance"});
}
TEST_F(ReprojectionFlagsRejected, RobotNoiseFlagWithExactRobotPoses) {
  Expect("reprojection", {"--exact-robot-poses", "--robot-noise-frame", "world"},
         {"--robot-noise-frame", "--exact-robot-poses"});
}
TEST_F(ReprojectionFlagsRejected, RobotNoiseFlagWithoutTheReprojectionMethod) {
  Expect("park,tsai", {"--robot-noise-model", "per-axis"},
         {"--robot-noise-model", "only to the reprojection method", "--method park,tsai selects none"});
}
TEST_F(ReprojectionFlagsRejected, SeveralReprojectionFlagsWithoutTheMethodAreAllNamed) {
  Expect("park", {"--settle-fraction", "0.1", "--loss", "huber"},
         {"--loss", "--settle-fraction", "apply only to the reprojection method"});
}

}  // namespace
}  // namespace handeye
