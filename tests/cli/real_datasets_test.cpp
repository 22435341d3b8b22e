// handeye calibrate on the real recorded datasets in ../shared/datasets, from their images,
// against the ViSP reference eMc in their PROVENANCE.md (within 0.2 deg / 1 mm for
// Park, Horaud, Daniilidis and ViSP; 0.5 deg / 3 mm for Tsai; Andreff reported as it comes).
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_helpers.h"
#include "handeye/geometry/visp_convert.h"
#include "handeye/test/datasets.h"
#include "handeye/test/matchers.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Pose VispReference(double tx, double ty, double tz, double ux, double uy, double uz) {
  return FromVisp(vpPoseVector(tx, ty, tz, ux, uy, uz));
}

void CheckAgainstReference(const std::string& out, const Pose& reference) {
  struct Bound { const char* method; double deg, mm; };
  for (const Bound& b : {Bound{"opencv-park", 0.2, 1.0}, Bound{"opencv-horaud", 0.2, 1.0},
                         Bound{"opencv-daniilidis", 0.2, 1.0}, Bound{"visp", 0.2, 1.0},
                         Bound{"opencv-tsai", 0.5, 3.0}}) {
    SCOPED_TRACE(b.method);
    const nlohmann::json j = test::ReadJson(out + "/" + b.method + "/result.json");
    ASSERT_TRUE(j.at("usable").get<bool>()) << j.at("message");
    const Pose x = test::PoseFromJson(j.at("flange_from_cam"));
    EXPECT_TRUE(test::IsNearPose(x, reference, b.deg * kDegToRad, b.mm / 1000.0));
  }
  // Andreff is reported as it comes: it must run and say it is weak with 8 poses.
  const nlohmann::json a = test::ReadJson(out + "/opencv-andreff/result.json");
  EXPECT_TRUE(a.at("usable").get<bool>()) << a.at("message");
  EXPECT_FALSE(a.at("warnings").empty());
}

TEST(RealDatasets, VispPanda2022FromImagesMatchesVispReference) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-panda-d435-2022");
  const std::string out = test::ScratchDir("real_panda");
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--board", "9x6", "--square", "0.0262", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  // PROVENANCE.md: t = (-0.03609519, -0.05872368, 0.03030958) m, theta-u = (-0.00260441, 0.00671396, 0.02055947) rad.
  CheckAgainstReference(out, VispReference(-0.03609519, -0.05872368, 0.03030958, -0.00260441, 0.00671396, 0.02055947));
  const nlohmann::json d = test::ReadJson(out + "/detections.json");
  ASSERT_EQ(d.at("images").size(), 8u);
  for (const auto& img : d.at("images")) EXPECT_TRUE(img.at("pose_ok").get<bool>()) << img;
  // The summary prints the spread of the target in the base frame (PROVENANCE: about 1 mm mean).
  EXPECT_NE(r.out.find("spread"), std::string::npos) << r.out;
  const nlohmann::json park = test::ReadJson(out + "/opencv-park/result.json");
  EXPECT_LT(park.at("target_spread").at("mean_translation_m").get<double>(), 0.002);
}

TEST(RealDatasets, VispFranka2025FromImagesMatchesVispReference) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-franka-d435-2025");
  const std::string out = test::ScratchDir("real_franka");
  // Board facts come from the dataset's own chessboard-data.txt: no flags needed.
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  // PROVENANCE.md: t = (0.05771520, -0.03392489, -0.04227690) m, theta-u = (0.00178353, 0.00917375, 1.58178236) rad.
  CheckAgainstReference(out, VispReference(0.05771520, -0.03392489, -0.04227690, 0.00178353, 0.00917375, 1.58178236));
}

// Copies the panda dataset into a scratch folder (at test time only; never into the repository).
std::string ScratchPanda(const std::string& source, const std::string& name) {
  const std::string dir = test::ScratchDir(name) + "/panda";
  fs::copy(source, dir, fs::copy_options::recursive);
  for (const auto& e : fs::recursive_directory_iterator(dir))
    fs::permissions(e.path(), fs::perms::owner_write, fs::perm_options::add);
  return dir;
}

TEST(RealDatasets, ImageWithoutChessboardIsDroppedByIdAndSaysSo) {
  HANDEYE_REQUIRE_SHARED_DATASET(source, "visp-panda-d435-2022");
  const std::string data = ScratchPanda(source, "real_blank");
  cv::imwrite(data + "/image-5.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  const std::string out = fs::path(data).parent_path().string() + "/out";
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--board", "9x6", "--square", "0.0262", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("dropped sample 5: image"), std::string::npos) << r.out;
  const nlohmann::json j = test::ReadJson(out + "/opencv-park/result.json");
  EXPECT_EQ(j.at("residuals").size(), 7u);
  ASSERT_EQ(j.at("rejected").size(), 1u);
  EXPECT_EQ(j.at("rejected")[0].at("id"), "5");
}

TEST(RealDatasets, WrongBoardSizeFindsNoBoardAndExitsTwo) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-panda-d435-2022");
  const std::string out = test::ScratchDir("real_wrong_board") + "/out";
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--board", "8x6", "--square", "0.0262", "--out", out});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("dropped sample 1: image"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at least 3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RealDatasets, MissingBoardSizeExplainsTheFlags) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "visp-panda-d435-2022");
  const std::string out = test::ScratchDir("real_no_board") + "/out";
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--out", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--board"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RealDatasets, RwheWithoutIntrinsicsAsksForThemThenCalibratesOnTheFly) {
  HANDEYE_REQUIRE_SHARED_DATASET(data, "rwhe-kuka1");
  const std::string root = test::ScratchDir("real_rwhe");
  const test::CliRun no = RunCli({"calibrate", "--dataset", data, "--board", "28x17", "--out", root + "/o1"});
  EXPECT_EQ(no.code, 2);
  EXPECT_NE(no.err.find("--calibrate-intrinsics"), std::string::npos) << no.err;
  const test::CliRun r = RunCli({"calibrate", "--dataset", data, "--board", "28x17", "--calibrate-intrinsics",
                                 "--method", "opencv-park", "--out", root + "/o2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = test::ReadJson(root + "/o2/opencv-park/result.json");
  // PROVENANCE.md (OpenCV 5.1 Park on the same 27 images): t = (0.2593, 0.0326, -0.1036) m,
  // target spread 1.7 mm mean. Our own run of the same pipeline must agree to a few mm.
  const Pose x = test::PoseFromJson(j.at("flange_from_cam"));
  EXPECT_LT((x.translation() - Eigen::Vector3d(0.2593, 0.0326, -0.1036)).norm(), 0.005);
  EXPECT_LT(j.at("target_spread").at("mean_translation_m").get<double>(), 0.003);
  // Rows 10, 19 and 30 have no image: accounted for by id.
  std::vector<std::string> rejected;
  for (const auto& s : j.at("rejected")) rejected.push_back(s.at("id"));
  for (const char* id : {"10", "19", "30"})
    EXPECT_NE(std::find(rejected.begin(), rejected.end(), id), rejected.end()) << id;
}

}  // namespace
}  // namespace handeye
