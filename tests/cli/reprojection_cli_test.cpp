// handeye calibrate with the issue 7 methods: reprojection on the detected corners of a real
// recording, its 1-sigma in result.json and in the summary, and the new flags' bad values.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.h"
#include "handeye/test/datasets.h"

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
    std::vector<std::string> args = {"calibrate", "--dataset", data, "--method", "park", "--out", root + "/o"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CliRun r = RunCli(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(root + "/o"));
  }
}

}  // namespace
}  // namespace handeye
