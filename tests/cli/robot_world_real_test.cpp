// The AX = ZB methods on the real recordings in ../shared/datasets, through handeye calibrate:
// robot-world's camera mount agrees with the pose-pair methods' within its own 1-sigma, both mounts
// are written as files and in result.json, and OpenCV's Shah and Li run beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cli_helpers.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"

namespace handeye {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr const char* kMethods = "robot-world,opencv-shah,opencv-li,opencv-park,opencv-tsai,park,tsai";

void CheckAgreement(const std::string& out) {
  const nlohmann::json rw = test::ReadJson(out + "/robot-world/result.json");
  ASSERT_TRUE(rw.at("usable").get<bool>()) << rw.at("message");
  const Pose x = test::PoseFromJson(rw.at("flange_from_cam"));
  const nlohmann::json& u = rw.at("uncertainty");
  ASSERT_TRUE(u.at("available").get<bool>());
  ASSERT_TRUE(rw.at("target_uncertainty").at("available").get<bool>());
  const double sigma_deg = u.at("rotation_sigma_deg").get<double>();
  const double sigma_mm = u.at("translation_sigma_mm").get<double>();
  // Both mounts as files, equal to result.json's.
  EXPECT_TRUE(test::IsNearPose(io::ReadVispPoseYaml(out + "/robot-world/eMc.yaml"), x, 1e-9, 1e-9));
  EXPECT_TRUE(test::IsNearPose(io::ReadVispPoseYaml(out + "/robot-world/fMo.yaml"),
                               test::PoseFromJson(rw.at("base_from_target")), 1e-9, 1e-9));
  EXPECT_EQ(rw.at("robot_world").at("residuals").size(), rw.at("residuals").size());
  for (const char* pair_method : {"opencv-park", "opencv-tsai", "park", "tsai"}) {
    SCOPED_TRACE(pair_method);
    const nlohmann::json p = test::ReadJson(out + "/" + pair_method + "/result.json");
    ASSERT_TRUE(p.at("usable").get<bool>()) << p.at("message");
    const Pose xp = test::PoseFromJson(p.at("flange_from_cam"));
    const double d_deg = RotationDistanceRad(x, xp) * kDegPerRad;
    const double d_mm = 1e3 * TranslationDistanceM(x, xp);
    std::printf("%s against robot-world: %.4f deg (1-sigma %.4f), %.3f mm (1-sigma %.3f)\n",
                pair_method, d_deg, sigma_deg, d_mm, sigma_mm);
    EXPECT_LT(d_deg, sigma_deg);
    EXPECT_LT(d_mm, sigma_mm);
  }
  for (const char* baseline : {"opencv-shah", "opencv-li"}) {
    SCOPED_TRACE(baseline);
    const nlohmann::json b = test::ReadJson(out + "/" + baseline + "/result.json");
    EXPECT_TRUE(b.at("usable").get<bool>()) << b.at("message");
  }
}

TEST(RobotWorldReal, VispPanda2022AgreesWithThePosePairMethods) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-panda-d435-2022");
  const std::string out = test::ScratchDir("rw_real_panda");
  const test::CliRun r = test::RunCli({"calibrate", "--dataset", data, "--board", "9x6", "--square",
                                        "0.0262", "--method", kMethods, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  CheckAgreement(out);
}

TEST(RobotWorldReal, VispFranka2025AgreesWithThePosePairMethods) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-franka-d435-2025");
  const std::string out = test::ScratchDir("rw_real_franka");
  const test::CliRun r = test::RunCli({"calibrate", "--dataset", data, "--method", kMethods, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  CheckAgreement(out);
}

}  // namespace
}  // namespace handeye
