// handeye calibrate and compare with the reprojection method: on the detected corners of a real
// recording, its 1-sigma in result.json and in the summary, and its flags' bad values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cli_helpers.h"
#include "handeye/solvers/fixed_point_options.h"
#include "handeye/solvers/motion_pairs.h"
#include "handeye/solvers/reprojection_options.h"
#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/monte_carlo.h"
#include "handeye/io/dataset.h"
#include "handeye/report/result_json.h"
#include "handeye/solvers/registry.h"
#include "handeye/test/datasets.h"
#include "handeye/test/recordings.h"

namespace handeye {
namespace {

using test::RunCli;

// A set of reprojection flags, what it sets in ReprojectionOptions, and what result.json's
// reprojection_options.robot_noise then says (model, frame, known 1-sigma per axis; 0 = estimated).
struct FlagCase {
  std::vector<std::string> flags;
  void (*set)(ReprojectionOptions*);
  std::string model, frame;
  double rotation_sigma_deg, translation_sigma_mm;
};
// The robot pose noise flags, one case each (calibrate on the Panda recording, compare on a
// rendered one).
const std::vector<FlagCase>& RobotNoiseFlagCases() {
  static const std::vector<FlagCase> cases = {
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
  return cases;
}

// The library's default options for `setup` and reprojection's result with them on `inputs`.
void DefaultReprojection(const evaluation::DatasetInputs& inputs, Setup setup, SolverOptions* defaults,
                         HandEyeResult* reference) {
  const MethodInfo* method = FindMethod("reprojection");
  ASSERT_NE(method, nullptr);
  defaults->setup = setup;
  *reference = evaluation::RunMethod(*method, inputs, *defaults);
  ASSERT_TRUE(reference->usable()) << reference->message;
}

// Runs `args` (calibrate or compare, the case's flags appended), reads reprojection's record at
// `result_json` and checks it against RunMethod with the case's library options on `inputs`: X
// equal to 1e-12, more than `min_shift_mm` from the default `reference`, and
// reprojection_options.robot_noise saying what the flags set. Returns the record, the library's
// options and result.
void ExpectFlagsAsTheLibrary(std::vector<std::string> args, const FlagCase& k, const std::string& result_json,
                             const evaluation::DatasetInputs& inputs, const SolverOptions& defaults,
                             const HandEyeResult& reference, double min_shift_mm, nlohmann::json* record,
                             SolverOptions* options, HandEyeResult* lib) {
  args.insert(args.end(), k.flags.begin(), k.flags.end());
  const test::CliRun r = RunCli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  *record = test::ReadJson(result_json);
  const nlohmann::json& j = *record;
  ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
  const Pose cli = test::PoseFromJson(j.at("flange_from_cam"));

  *options = defaults;
  k.set(&options->reprojection.mutable_get());
  *lib = evaluation::RunMethod(*FindMethod("reprojection"), inputs, *options);
  ASSERT_TRUE(lib->usable()) << lib->message;
  EXPECT_LT((cli.matrix() - lib->flange_from_cam.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(1000.0 * (cli.translation() - reference.flange_from_cam.translation()).norm(), min_shift_mm);

  const nlohmann::json& robot = j.at("reprojection_options").at("robot_noise");
  EXPECT_EQ(robot.at("modelled").get<bool>(), !k.model.empty());
  if (k.model.empty()) return;
  EXPECT_EQ(robot.at("model"), k.model);
  EXPECT_EQ(robot.at("frame"), k.frame);
  EXPECT_NEAR(robot.at("rotation_sigma_deg").get<double>(), k.rotation_sigma_deg, 1e-12);
  EXPECT_NEAR(robot.at("translation_sigma_mm").get<double>(), k.translation_sigma_mm, 1e-12);
}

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

TEST(ReprojectionCli, BadPairsValueExitsTwo) {
  const std::string root = test::ScratchDir("cli_reprojection_flags");
  const test::CliRun r = RunCli({"calibrate", "--dataset", test::BundledDatasetDir("sim-eye-in-hand"), "--method",
                                 "park,reprojection", "--out", root + "/o", "--pairs", "every"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--pairs"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(root + "/o"));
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
  SolverOptions defaults;
  HandEyeResult reference;
  ASSERT_NO_FATAL_FAILURE(DefaultReprojection(inputs, dataset.setup, &defaults, &reference));

  const std::vector<FlagCase>& cases = RobotNoiseFlagCases();
  const std::string root = test::ScratchDir("cli_reprojection_robot_flags");
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const FlagCase& k = cases[c];
    SCOPED_TRACE(k.flags[0] + " " + k.flags[1]);
    const std::string out = root + "/out" + std::to_string(c);
    nlohmann::json j;
    SolverOptions options;
    HandEyeResult lib;
    ASSERT_NO_FATAL_FAILURE(ExpectFlagsAsTheLibrary({"calibrate", "--dataset", data, "--board", "9x6", "--square", "0.0262",
                                                     "--method", "reprojection", "--out", out},
                                                    k, out + "/reprojection/result.json", inputs, defaults, reference, 0.1,
                                                    &j, &options, &lib));
    EXPECT_NEAR(j.at("uncertainty").at("translation_sigma_mm").get<double>(),
                1000.0 * lib.uncertainty.translation_sigma_m, 1e-9);
    const nlohmann::json& robot = j.at("reprojection_options").at("robot_noise");
    EXPECT_NEAR(robot.at("settle_fraction").get<double>(), options.reprojection->settle_fraction, 1e-15);
    EXPECT_EQ(robot.at("rotation_sigma"), k.rotation_sigma_deg > 0 ? "known (per axis)" : "estimated");
    EXPECT_EQ(j.at("reprojection_options").at("loss"), "none");
  }
}

// `handeye compare` takes the same reprojection flags as calibrate (ReprojectionFlags, one
// definition) and hands them to the method on every dataset: on a small rendered recording (6
// images of the plain scene at half scale, robot pose noise 0.05 deg / 0.5 mm per axis so that the
// robot noise options matter), reprojection's result.json in the report holds the very X that
// RunMethod gives with the library option on the same inputs (same code, same detections: equal to
// 1e-12, a JSON double round trip is exact), that X is not the default one, its record carries the
// options used, and the report's command line names the flags. Measured shifts of the translation
// from the default on this recording (seed 2): per-axis 0.10 mm, world frame 1.64 mm, known levels
// 0.1 deg / 1 mm 0.21 mm, full covariance with settle fraction 0.05 0.36 mm, exact robot poses
// 4.65 mm, huber at 0.02 px 0.19 mm (the corners sit about 0.04 px from the fit), refined
// intrinsics 0.80 mm; the test asserts more than 0.02 mm, five times below the smallest shift and
// far above the 1e-12 agreement.
TEST(ReprojectionCli, CompareFlagsReachTheLibraryOptions) {
  const std::string root = test::ScratchDir("cli_compare_reprojection_flags");
  const std::string data = root + "/rendered";
  ASSERT_EQ(RunCli({"simulate", "--out", data, "--samples", "6", "--images", "--image-scale", "0.5", "--seed", "2",
                    "--robot-noise-deg", "0.05", "--robot-noise-mm", "0.5"}).code, 0);
  const io::Dataset dataset = io::LoadDataset(data, io::LoadOptions{});
  // compare builds the target poses and the fixed points (where it scores every method).
  const evaluation::DatasetInputs inputs =
      evaluation::PrepareInputs(dataset, evaluation::ObservationOptions{}, /*need_poses=*/true, /*need_points=*/true);
  SolverOptions defaults;
  HandEyeResult reference;
  ASSERT_NO_FATAL_FAILURE(DefaultReprojection(inputs, dataset.setup, &defaults, &reference));

  // The robot noise flags of the calibrate test, and the flags of the pixel model.
  std::vector<FlagCase> cases = RobotNoiseFlagCases();
  cases.push_back({{"--exact-robot-poses"}, [](ReprojectionOptions* o) { o->robot_noise = false; }, "", "", 0.0, 0.0});
  cases.push_back({{"--loss", "huber", "--loss-scale", "0.02"},
                   [](ReprojectionOptions* o) {
                     o->loss = RobustLoss::kHuber;
                     o->loss_scale_px = 0.02;
                   },
                   "isotropic", "hand", 0.0, 0.0});
  cases.push_back({{"--refine-intrinsics"}, [](ReprojectionOptions* o) { o->refine_intrinsics = true; }, "isotropic", "hand", 0.0, 0.0});
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const FlagCase& k = cases[c];
    std::string typed;
    for (const std::string& f : k.flags) typed += " " + f;
    SCOPED_TRACE(typed);
    const std::string out = root + "/report" + std::to_string(c);
    nlohmann::json j;
    SolverOptions options;
    HandEyeResult lib;
    ASSERT_NO_FATAL_FAILURE(ExpectFlagsAsTheLibrary(
        {"compare", "--dataset", data, "--methods", "reprojection", "--folds", "2", "--out", out}, k,
        out + "/rendered/reprojection/result.json", inputs, defaults, reference, 0.02, &j, &options, &lib));
    EXPECT_EQ(j.at("reprojection_options"), report::ReprojectionOptionsToJson(*options.reprojection));
    const nlohmann::json s = test::ReadJson(out + "/summary.json");
    EXPECT_EQ(s.at("datasets").at(0).at("methods").at(0), j);  // one record, two places
    EXPECT_NE(s.at("command").get<std::string>().find("--methods reprojection" + typed), std::string::npos) << s.at("command");
  }
}

// The Monte Carlo form of compare runs reprojection with the same flags: the statistics in
// summary.json equal those of RunMonteCarlo with the library options on the same trials (same
// seed: equal to 1e-12), and differ from the default run's. Measured on these 2 trials: mean
// translation error 0.164 mm with a Cauchy loss at 0.1 px (the pixel noise is 0.3 px, so most
// corners are down-weighted), 0.041 mm by default; the test asserts a difference above 0.02 mm.
TEST(ReprojectionCli, CompareMonteCarloUsesTheFlags) {
  const std::string out = test::ScratchDir("cli_compare_reprojection_mc") + "/report";
  const test::CliRun r = RunCli({"compare", "--scenario", "yang2025", "--trials", "2", "--noise", "1", "--outliers", "0",
                                 "--methods", "reprojection", "--out", out, "--loss", "cauchy", "--loss-scale", "0.1",
                                 "--robot-noise-frame", "world"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = test::ReadJson(out + "/summary.json");
  const nlohmann::json& mc = s.at("monte_carlo");

  evaluation::MonteCarloOptions options;
  options.trials = 2;
  options.noise_levels = {1.0};
  options.seed = 1;
  options.scene.train_samples = 20;
  options.scene.outlier_count = 0;
  options.scene.point_ids = {0};
  const std::vector<const MethodInfo*> methods = {FindMethod("reprojection")};
  ASSERT_NE(methods[0], nullptr);
  const evaluation::MonteCarloResult defaults = evaluation::RunMonteCarlo(methods, options);
  options.reprojection.loss = RobustLoss::kCauchy;
  options.reprojection.loss_scale_px = 0.1;
  options.reprojection.robot_noise_frame = RobotNoiseFrame::kWorld;
  const evaluation::MonteCarloResult lib = evaluation::RunMonteCarlo(methods, options);
  ASSERT_EQ(lib.cells.size(), 1u);
  ASSERT_EQ(mc.at("cells").size(), 1u);
  const nlohmann::json& cell = mc.at("cells").at(0);
  ASSERT_EQ(lib.cells[0].rotation_deg.count, 2);
  EXPECT_EQ(cell.at("rotation_deg").at("count"), 2);
  EXPECT_NEAR(cell.at("rotation_deg").at("mean").get<double>(), lib.cells[0].rotation_deg.mean, 1e-12);
  EXPECT_NEAR(cell.at("translation_mm").at("mean").get<double>(), lib.cells[0].translation_mm.mean, 1e-12);
  EXPECT_NEAR(cell.at("translation_mm").at("max").get<double>(), lib.cells[0].translation_mm.max, 1e-12);
  EXPECT_GT(std::abs(lib.cells[0].translation_mm.mean - defaults.cells[0].translation_mm.mean), 0.02);
  EXPECT_EQ(mc.at("reprojection_options"), report::ReprojectionOptionsToJson(options.reprojection));
  EXPECT_NE(s.at("command").get<std::string>().find("--loss cauchy --loss-scale 0.1 --robot-noise-frame world"),
            std::string::npos) << s.at("command");
}

// Every bad value of the reprojection flags, and every flag where it cannot apply, for both
// commands that take them (one definition: ReprojectionFlags in tools/cli/src/common.h): exit 2,
// the message names the flag, nothing written (the earlier result untouched). The flags are
// checked before the dataset is read, so the bundled pose dataset (no images) serves.
class ReprojectionFlagsRejected : public test::RejectedRunTest, public ::testing::WithParamInterface<std::string> {
 protected:
  void SetUp() override { MakeFolders("cli_reprojection_bad_" + GetParam() + "_"); }
  // calibrate's method list flag is --method, compare's --methods.
  std::string MethodFlag() const { return GetParam() == "compare" ? "--methods" : "--method"; }
  void Expect(const std::string& methods, const std::vector<std::string>& flags, const std::vector<std::string>& needles) {
    std::vector<std::string> args = {GetParam(), "--dataset", test::BundledDatasetDir("sim-eye-in-hand"),
                                     MethodFlag(), methods, "--out", out_};
    args.insert(args.end(), flags.begin(), flags.end());
    ExpectRejected(args, needles);
  }
};

TEST_P(ReprojectionFlagsRejected, UnknownLoss) {
  // park,reprojection: the loss flags are checked for their value (with park alone they would be
  // refused as not applying).
  Expect("park,reprojection", {"--loss", "tukey"}, {"--loss tukey", "none, huber or cauchy"});
}
TEST_P(ReprojectionFlagsRejected, NegativeLossScale) {
  Expect("park,reprojection", {"--loss-scale", "-1"}, {"--loss-scale -1", "> 0"});
}
TEST_P(ReprojectionFlagsRejected, ZeroLossScale) {
  Expect("reprojection", {"--loss", "huber", "--loss-scale", "0"}, {"--loss-scale 0", "> 0"});
}
TEST_P(ReprojectionFlagsRejected, UnknownRobotNoiseModel) {
  Expect("reprojection", {"--robot-noise-model", "diagonal"}, {"--robot-noise-model diagonal", "per-axis"});
}
TEST_P(ReprojectionFlagsRejected, UnknownRobotNoiseFrame) {
  Expect("reprojection", {"--robot-noise-frame", "tool"}, {"--robot-noise-frame tool", "hand or world"});
}
TEST_P(ReprojectionFlagsRejected, NegativeRotationSigma) {
  Expect("reprojection", {"--robot-rotation-sigma-deg", "-0.1"}, {"--robot-rotation-sigma-deg -0.1", ">= 0", "degrees"});
}
TEST_P(ReprojectionFlagsRejected, NotANumberRotationSigma) {
  Expect("reprojection", {"--robot-rotation-sigma-deg", "nan"}, {"--robot-rotation-sigma-deg", "finite"});
}
TEST_P(ReprojectionFlagsRejected, NonNumericRotationSigma) {
  Expect("reprojection", {"--robot-rotation-sigma-deg", "0.1deg"}, {"--robot-rotation-sigma-deg"});
}
TEST_P(ReprojectionFlagsRejected, NegativeTranslationSigma) {
  Expect("reprojection", {"--robot-translation-sigma-mm", "-1"}, {"--robot-translation-sigma-mm -1", "millimetres"});
}
TEST_P(ReprojectionFlagsRejected, InfiniteTranslationSigma) {
  Expect("reprojection", {"--robot-translation-sigma-mm", "inf"}, {"--robot-translation-sigma-mm", "finite"});
}
TEST_P(ReprojectionFlagsRejected, NegativeSettleFraction) {
  Expect("reprojection", {"--settle-fraction", "-0.01"}, {"--settle-fraction -0.01", ">= 0"});
}
TEST_P(ReprojectionFlagsRejected, KnownLevelWithFullCovariance) {
  Expect("reprojection", {"--robot-noise-model", "full-covariance", "--robot-translation-sigma-mm", "0.5"},
         {"--robot-translation-sigma-mm", "isotropic or per-axis", "full-covariance"});
}
TEST_P(ReprojectionFlagsRejected, RobotNoiseFlagWithExactRobotPoses) {
  Expect("reprojection", {"--exact-robot-poses", "--robot-noise-frame", "world"},
         {"--robot-noise-frame", "--exact-robot-poses"});
}
TEST_P(ReprojectionFlagsRejected, RobotNoiseFlagWithoutTheReprojectionMethod) {
  Expect("park,tsai", {"--robot-noise-model", "per-axis"},
         {"--robot-noise-model", "only to the reprojection method", MethodFlag() + " park,tsai selects none"});
}
TEST_P(ReprojectionFlagsRejected, SeveralReprojectionFlagsWithoutTheMethodAreAllNamed) {
  Expect("park", {"--settle-fraction", "0.1", "--loss", "huber"},
         {"--loss", "--settle-fraction", "apply only to the reprojection method", "add reprojection to " + MethodFlag() + ")"});
}
TEST_P(ReprojectionFlagsRejected, EveryFlagWithoutTheMethodIsRefused) {
  // Each flag alone, with valid values, where no reprojection method is selected.
  for (const std::vector<std::string>& flag :
       {std::vector<std::string>{"--loss", "huber"}, {"--loss-scale", "2"}, {"--refine-intrinsics"}, {"--exact-robot-poses"},
        {"--robot-noise-model", "per-axis"}, {"--robot-noise-frame", "world"}, {"--robot-rotation-sigma-deg", "0.1"},
        {"--robot-translation-sigma-mm", "1"}, {"--settle-fraction", "0.1"}}) {
    SCOPED_TRACE(flag[0]);
    Expect("opencv-park", flag, {flag[0] + ": applies only to the reprojection method", MethodFlag() + " opencv-park selects none"});
  }
}

INSTANTIATE_TEST_SUITE_P(BothCommands, ReprojectionFlagsRejected, ::testing::Values("calibrate", "compare"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace handeye
