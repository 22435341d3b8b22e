// The export formats (lib/report/exports.h): URDF rpy in URDF's own convention, checked against
// elementary rotations written out here; every file parsed back by a small parser of this test
// (not the writer's code) gives the transform to 1e-12, random rotations and next to gimbal lock.
#include "handeye/report/exports.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "handeye/test/seed.h"

namespace handeye::report {
namespace {

constexpr double kPi = 3.14159265358979323846;

// URDF (urdfdom, the spec's <origin>): roll about x, pitch about y, yaw about z, fixed axes:
// R = Rz(yaw) Ry(pitch) Rx(roll). The elementary rotations are written out.
Eigen::Matrix3d UrdfMatrix(double roll, double pitch, double yaw) {
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, std::cos(roll), -std::sin(roll), 0, std::sin(roll), std::cos(roll);
  ry << std::cos(pitch), 0, std::sin(pitch), 0, 1, 0, -std::sin(pitch), 0, std::cos(pitch);
  rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
  return rz * ry * rx;
}

// Unit quaternion (x, y, z, w) to a matrix, the textbook formula (ROS tf2's convention).
Eigen::Matrix3d QuaternionMatrix(double x, double y, double z, double w) {
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),   //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return r;
}

double MaxDiff(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) { return (a - b).cwiseAbs().maxCoeff(); }

std::vector<double> Numbers(const std::string& text) {
  std::istringstream is(text);
  std::vector<double> v;
  for (double x; is >> x;) v.push_back(x);
  return v;
}

// The attribute `name` of the first <tag ...> element.
std::string Attribute(const std::string& xml, const std::string& tag, const std::string& name) {
  const std::regex re("<" + tag + "\\b[^>]*\\b" + name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(xml, m, re) ? m[1].str() : std::string("(missing)");
}

Eigen::Matrix4d FromUrdf(const std::string& urdf) {
  const std::vector<double> xyz = Numbers(Attribute(urdf, "origin", "xyz"));
  const std::vector<double> rpy = Numbers(Attribute(urdf, "origin", "rpy"));
  EXPECT_EQ(xyz.size(), 3u);
  EXPECT_EQ(rpy.size(), 3u);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (xyz.size() != 3 || rpy.size() != 3) return m;
  m.topLeftCorner<3, 3>() = UrdfMatrix(rpy[0], rpy[1], rpy[2]);
  m.topRightCorner<3, 1>() << xyz[0], xyz[1], xyz[2];
  return m;
}

// The flags of one static_transform_publisher argument list ("--x" "0.1" ...), as tf2_ros's
// parse_args reads them: each flag takes the next word.
std::map<std::string, std::string> Flags(const std::vector<std::string>& words) {
  std::map<std::string, std::string> f;
  for (std::size_t k = 0; k + 1 < words.size(); ++k) {
    if (words[k].rfind("--", 0) != 0) continue;
    f[words[k]] = words[k + 1];
    ++k;
  }
  return f;
}

Eigen::Matrix4d FromFlags(const std::map<std::string, std::string>& f) {
  auto get = [&](const char* k) { return f.count(k) ? std::stod(f.at(k)) : std::nan(""); };
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  const double x = get("--qx"), y = get("--qy"), z = get("--qz"), w = get("--qw");
  const double n = std::sqrt(x * x + y * y + z * z + w * w);  // tf2 normalises
  m.topLeftCorner<3, 3>() = QuaternionMatrix(x / n, y / n, z / n, w / n);
  m.topRightCorner<3, 1>() << get("--x"), get("--y"), get("--z");
  return m;
}

// Every quoted word of every `arguments=[...]` list of a launch file.
std::vector<std::vector<std::string>> LaunchArguments(const std::string& py) {
  std::vector<std::vector<std::string>> lists;
  const std::regex list_re(R"(arguments=\[([^\]]*)\])");
  const std::regex word_re("\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(py.begin(), py.end(), list_re); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[1].str();
    std::vector<std::string> words;
    for (auto w = std::sregex_iterator(body.begin(), body.end(), word_re); w != std::sregex_iterator(); ++w)
      words.push_back((*w)[1].str());
    lists.push_back(words);
  }
  return lists;
}

// The non-comment lines of a shell script that run static_transform_publisher, split into words.
std::vector<std::vector<std::string>> CommandLines(const std::string& sh) {
  std::vector<std::vector<std::string>> lines;
  std::istringstream is(sh);
  for (std::string line; std::getline(is, line);) {
    if (line.rfind("ros2 run tf2_ros static_transform_publisher", 0) != 0) continue;
    std::istringstream ws(line);
    std::vector<std::string> words;
    for (std::string w; ws >> w;) words.push_back(w);
    lines.push_back(words);
  }
  return lines;
}

Eigen::Matrix4d FromMatrixText(const std::string& text) {
  std::istringstream is(text);
  std::vector<double> v;
  for (std::string line; std::getline(is, line);) {
    if (line.empty() || line[0] == '#') continue;
    for (double x : Numbers(line)) v.push_back(x);
  }
  EXPECT_EQ(v.size(), 16u);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (std::size_t k = 0; k < 16 && k < v.size(); ++k) m(static_cast<int>(k / 4), static_cast<int>(k % 4)) = v[k];
  return m;
}

// Rotations: random, and next to and at gimbal lock (pitch = +-90 deg minus 0 .. 1e-3).
std::vector<Pose> TestPoses() {
  std::mt19937_64 rng(test::TestSeed());
  std::uniform_real_distribution<double> u(-kPi, kPi), t(-1.0, 1.0);
  std::vector<Pose> poses;
  auto add = [&](const Eigen::Matrix3d& r) {
    poses.push_back(MakePose(r, Eigen::Vector3d(t(rng), t(rng), t(rng))));
  };
  for (int k = 0; k < 100; ++k) add(UrdfMatrix(u(rng), std::asin(t(rng)), u(rng)));
  for (double offset : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15, 0.0})
    for (double sign : {1.0, -1.0}) add(UrdfMatrix(u(rng), sign * (kPi / 2 - offset), u(rng)));
  add(Eigen::Matrix3d::Identity());
  add(UrdfMatrix(kPi, 0.0, 0.0));
  return poses;
}

TEST(Exports, UrdfRpyIsUrdfsFixedAxisConvention) {
  const double roll = 0.3, pitch = -0.7, yaw = 2.1;
  const Eigen::Matrix3d r = UrdfMatrix(roll, pitch, yaw);
  EXPECT_LT((RotationFromUrdfRpy({roll, pitch, yaw}) - r).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Vector3d back = UrdfRpy(r);
  EXPECT_NEAR(back.x(), roll, 1e-14);
  EXPECT_NEAR(back.y(), pitch, 1e-14);
  EXPECT_NEAR(back.z(), yaw, 1e-14);
  // The other order, R = Rx Ry Rz, is a different rotation for the same three numbers: a swapped
  // convention cannot pass the round trips below.
  const Eigen::Matrix3d swapped = UrdfMatrix(0.0, 0.0, yaw).transpose() * r;
  EXPECT_GT((swapped - r).cwiseAbs().maxCoeff(), 0.1);
}

TEST(Exports, UrdfRpyRoundTripsThroughTheMatrixNextToGimbalLock) {
  double worst = 0.0;
  for (const Pose& p : TestPoses()) {
    const Eigen::Vector3d rpy = UrdfRpy(p.linear());
    const double diff = (UrdfMatrix(rpy.x(), rpy.y(), rpy.z()) - p.linear()).cwiseAbs().maxCoeff();
    worst = std::max(worst, diff);
    EXPECT_LT(diff, 1e-14) << p.matrix();
    EXPECT_LE(std::abs(rpy.y()), kPi / 2 + 1e-15);
  }
  RecordProperty("worst", std::to_string(worst));
}

TEST(Exports, EveryFileParsedBackGivesTheTransformTo1e12) {
  const ExportSource source{"reprojection", Setup::kEyeInHand, "some/dataset", "0.1.0"};
  std::vector<ExportFormat> all;
  std::string why;
  ASSERT_TRUE(ParseExportFormats("all", &all, &why)) << why;
  for (const Pose& camera : TestPoses()) {
    const Pose target = camera.inverse();
    const std::vector<FrameTransform> transforms =
        TransformsOf(Setup::kEyeInHand, camera, target, DefaultExportFrames(Setup::kEyeInHand));
    ASSERT_EQ(transforms.size(), 2u);
    const std::vector<ExportFile> files = FormatExports(transforms, all, source);
    std::map<std::string, std::string> by_name;
    for (const ExportFile& f : files) by_name[f.name] = f.text;
    ASSERT_EQ(by_name.size(), 7u);
    const Pose expected[2] = {camera, target};
    const char* stems[2] = {"camera_mount", "target_mount"};
    const auto launch = LaunchArguments(by_name.at("static_transforms.launch.py"));
    const auto commands = CommandLines(by_name.at("static_transforms.sh"));
    ASSERT_EQ(launch.size(), 2u);
    ASSERT_EQ(commands.size(), 2u);
    const nlohmann::json json = nlohmann::json::parse(by_name.at("transforms.json"));
    for (int k = 0; k < 2; ++k) {
      const Eigen::Matrix4d& m = expected[k].matrix();
      EXPECT_LT(MaxDiff(FromUrdf(by_name.at(std::string(stems[k]) + ".urdf")), m), 1e-12) << stems[k] << "\n" << m;
      EXPECT_EQ(MaxDiff(FromMatrixText(by_name.at(std::string(stems[k]) + ".txt")), m), 0.0) << stems[k];
      EXPECT_LT(MaxDiff(FromFlags(Flags(launch[static_cast<std::size_t>(k)])), m), 1e-12) << stems[k];
      const std::vector<std::string> words(commands[static_cast<std::size_t>(k)].begin() + 4,
                                           commands[static_cast<std::size_t>(k)].end());
      EXPECT_LT(MaxDiff(FromFlags(Flags(words)), m), 1e-12) << stems[k];
      Eigen::Matrix4d from_json;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          from_json(r, c) = json.at("transforms").at(static_cast<std::size_t>(k)).at("matrix").at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
      EXPECT_EQ(MaxDiff(from_json, m), 0.0);
      const nlohmann::json& rpy = json.at("transforms").at(static_cast<std::size_t>(k)).at("urdf_rpy_rad");
      EXPECT_LT((UrdfMatrix(rpy.at(0).get<double>(), rpy.at(1).get<double>(), rpy.at(2).get<double>()) -
                 m.topLeftCorner<3, 3>())
                    .cwiseAbs()
                    .maxCoeff(),
                1e-12);
    }
  }
}

TEST(Exports, FramesArePublishedParentToChildAsTheSetupMounts) {
  const Pose x = MakePose(UrdfMatrix(0.1, 0.2, 0.3), {0.01, 0.02, 0.03});
  const Pose w = MakePose(UrdfMatrix(3.0, 0.0, 0.5), {0.5, 0.0, 0.0});
  const auto in_hand = TransformsOf(Setup::kEyeInHand, x, w, DefaultExportFrames(Setup::kEyeInHand));
  EXPECT_EQ(in_hand[0].name, "flange_from_cam");
  EXPECT_EQ(in_hand[0].parent, "flange");
  EXPECT_EQ(in_hand[0].child, "camera_optical_frame");
  EXPECT_EQ(in_hand[1].name, "base_from_target");
  EXPECT_EQ(in_hand[1].parent, "base");
  EXPECT_EQ(in_hand[1].child, "calibration_target");
  const auto to_hand = TransformsOf(Setup::kEyeToHand, x, w, DefaultExportFrames(Setup::kEyeToHand));
  EXPECT_EQ(to_hand[0].name, "base_from_cam");
  EXPECT_EQ(to_hand[0].parent, "base");
  EXPECT_EQ(to_hand[1].name, "flange_from_target");
  EXPECT_EQ(to_hand[1].parent, "flange");
  EXPECT_EQ(TransformsOf(Setup::kEyeInHand, x, std::nullopt, DefaultExportFrames(Setup::kEyeInHand)).size(), 1u);
  // The URDF joint: parent link = the frame the child is attached to.
  const std::string urdf = FormatUrdf(in_hand[0], {"m", Setup::kEyeInHand, "d -- x", "v"});
  EXPECT_EQ(Attribute(urdf, "parent", "link"), "flange");
  EXPECT_EQ(Attribute(urdf, "child", "link"), "camera_optical_frame");
  EXPECT_EQ(Attribute(urdf, "joint", "type"), "fixed");
  // An XML comment may not hold "--": the dataset path "d -- x" is written without it.
  const std::size_t open = urdf.find("<!--"), close = urdf.find("-->");
  ASSERT_NE(open, std::string::npos);
  EXPECT_EQ(urdf.substr(open + 4, close - open - 4).find("--"), std::string::npos) << urdf;
  // The launch and the commands name the parent with --frame-id and the child with --child-frame-id.
  const auto f = Flags(LaunchArguments(FormatRos2Launch(in_hand, {"m", Setup::kEyeInHand, "d", "v"}))[0]);
  EXPECT_EQ(f.at("--frame-id"), "flange");
  EXPECT_EQ(f.at("--child-frame-id"), "camera_optical_frame");
}

TEST(Exports, FormatListsAndFrameNamesAreChecked) {
  std::vector<ExportFormat> f;
  std::string why;
  ASSERT_TRUE(ParseExportFormats("matrix,urdf", &f, &why));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0], ExportFormat::kUrdf);
  EXPECT_EQ(f[1], ExportFormat::kMatrix);
  EXPECT_FALSE(ParseExportFormats("urdf,sdf", &f, &why));
  EXPECT_NE(why.find("unknown format 'sdf'"), std::string::npos) << why;
  EXPECT_FALSE(ParseExportFormats("urdf,urdf", &f, &why));
  EXPECT_NE(why.find("twice"), std::string::npos) << why;
  EXPECT_FALSE(ParseExportFormats("", &f, &why));
  EXPECT_TRUE(FrameNameProblem("tool0").empty());
  EXPECT_TRUE(FrameNameProblem("ur5e/camera_color_optical_frame").empty());
  EXPECT_NE(FrameNameProblem("/flange").find("starts with '/'"), std::string::npos);
  EXPECT_NE(FrameNameProblem("my camera").find("' '"), std::string::npos);
  EXPECT_NE(FrameNameProblem("a\"b").find("'\"'"), std::string::npos);
  EXPECT_NE(FrameNameProblem("").find("empty"), std::string::npos);
  ExportFrames frames = DefaultExportFrames(Setup::kEyeInHand);
  frames.camera = "flange";
  EXPECT_NE(ExportFramesProblem(frames).find("camera mount"), std::string::npos);
}

}  // namespace
}  // namespace handeye::report
