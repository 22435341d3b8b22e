// Every bad input of docs/BAD_INPUT.md: a clear message naming the file and sample, exit code 2,
// and no partial or overwritten output. Datasets are made by `handeye simulate` in scratch folders
// and then broken one way each.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include <random>

#include "cli_helpers.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/sim/scene.h"
#include "handeye/test/datasets.h"
#include "handeye/test/seed.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

class BadInput : public test::RejectedRunTest {
 protected:
  void SetUp() override {
    MakeFolders("bad_");
    ASSERT_EQ(RunCli({"simulate", "--out", data_, "--samples", "8", "--seed", "11"}).code, 0);
  }
  // calibrate on data_ into out_, with `extra` flags.
  void ExpectRejected(const std::vector<std::string>& needles, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"calibrate", "--dataset", data_, "--out", out_};
    args.insert(args.end(), extra.begin(), extra.end());
    RejectedRunTest::ExpectRejected(args, needles);
  }
  // Replaces the dataset's pose files with those of `scene` (8 samples at most).
  void ReplaceDataset(const sim::Scene& scene) {
    for (int i = 1; i <= 8; ++i) {
      fs::remove(data_ + "/pose_fPe_" + std::to_string(i) + ".yaml");
      fs::remove(data_ + "/pose_cPo_" + std::to_string(i) + ".yaml");
    }
    for (std::size_t k = 0; k < scene.samples.size() && k < 8; ++k) {
      const sim::SimSample& s = scene.samples[k];
      io::WriteVispPoseYaml(data_ + "/pose_fPe_" + s.id + ".yaml", s.base_from_flange);
      io::WriteVispPoseYaml(data_ + "/pose_cPo_" + s.id + ".yaml", s.cam_from_target);
    }
  }
};

TEST_F(BadInput, MissingFolder) {
  data_ = root_ + "/does-not-exist";
  ExpectRejected({"does-not-exist: dataset folder does not exist"});
}

TEST_F(BadInput, UnreadablePoseFile) {
  fs::remove(data_ + "/pose_fPe_3.yaml");
  fs::create_directory(data_ + "/pose_fPe_3.yaml");  // a folder where a file should be
  ExpectRejected({"pose_fPe_3.yaml (sample 3): is a directory, expected a file"});
}

TEST_F(BadInput, MalformedYaml) {
  test::WriteText(data_ + "/pose_fPe_4.yaml", "rows: 6\ncols: 1\ndata: [[0.1], [0.2\n");
  ExpectRejected({"pose_fPe_4.yaml (sample 4): malformed YAML at line"});
}

TEST_F(BadInput, WrongNumberOfValues) {
  test::WriteText(data_ + "/pose_cPo_2.yaml", "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [0.2]\n  - [0.3]\n  - [0.0]\n  - [0.0]\n");
  ExpectRejected({"pose_cPo_2.yaml (sample 2): expected 6 numbers under 'data', found 5"});
}

TEST_F(BadInput, NaNInAPose) {
  test::WriteText(data_ + "/pose_fPe_5.yaml", "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [.nan]\n  - [0.3]\n  - [0.0]\n  - [0.0]\n  - [0.1]\n");
  ExpectRejected({"pose_fPe_5.yaml (sample 5): 'data' entry 2 (ty) is NaN"});
}

TEST_F(BadInput, MismatchedIds) {
  fs::rename(data_ + "/pose_fPe_6.yaml", data_ + "/pose_fPe_60.yaml");
  ExpectRejected({"pose_cPo_6.yaml (sample 6): target pose pose_cPo_6.yaml has no robot pose pose_fPe_6.yaml"});
}

TEST_F(BadInput, FewerThanThreeSamples) {
  for (int i = 3; i <= 8; ++i) {
    fs::remove(data_ + "/pose_fPe_" + std::to_string(i) + ".yaml");
    fs::remove(data_ + "/pose_cPo_" + std::to_string(i) + ".yaml");
  }
  ExpectRejected({"only 2 samples have a target pose; at least 3 are needed"});
}

TEST_F(BadInput, UnknownMethod) { ExpectRejected({"unknown method 'tsia'", "opencv-tsai"}, {"--method", "tsia"}); }

TEST_F(BadInput, BadBoardFlag) { ExpectRejected({"--board must be COLSxROWS inner corners", "got '9by6'"}, {"--board", "9by6"}); }

TEST_F(BadInput, BadSquareFlag) { ExpectRejected({"--square must be a length", "got '-3'"}, {"--board", "9x6", "--square", "-3"}); }

TEST_F(BadInput, CameraPoseFileWithoutRobotPose) {
  test::WriteText(data_ + "/pose_cPo_42.yaml", test::ReadText(data_ + "/pose_cPo_1.yaml"));
  ExpectRejected({"pose_cPo_42.yaml (sample 42): target pose pose_cPo_42.yaml has no robot pose pose_fPe_42.yaml"});
}

TEST_F(BadInput, SimulateRejectsBadArguments) {
  const test::CliRun r = RunCli({"simulate", "--out", root_ + "/x", "--samples", "2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--samples: Value 2 not in range 3 to 100000"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ + "/x"));
  const test::CliRun s = RunCli({"simulate", "--out", root_ + "/y", "--noise-px", "-1"});
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("--noise-px must be a noise level from 0 to 100; got -1"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(root_ + "/y"));
  // A level no measurement has is refused before it makes the corners non-finite, for every
  // scenario (yang2025 reads --noise-px too).
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--noise-px", "1e308"}, {"--noise-px", "inf"}, {"--robot-noise-mm", "1e6"},
        {"--scenario", "yang2025", "--noise-px", "1e308"}}) {
    std::vector<std::string> args = {"simulate", "--out", root_ + "/z"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CliRun t = RunCli(args);
    EXPECT_EQ(t.code, 2) << extra[extra.size() - 2] << " " << extra.back() << ": " << t.err;
    EXPECT_NE(t.err.find("must be a noise level from 0 to"), std::string::npos) << t.err;
    EXPECT_FALSE(fs::exists(root_ + "/z"));
  }
}

TEST_F(BadInput, IntrinsicsRejectsUnknownOutputFormat) {
  const test::CliRun r = RunCli({"intrinsics", "--dataset", data_, "--out", root_ + "/cam.txt"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out must end in .xml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ + "/cam.txt"));
}

TEST_F(BadInput, NonOrthonormalRotationInAMatrixFile) {
  // RWHE layout: one row-major 4x4 per line; row 2 has a scaled rotation column.
  const std::string rwhe = root_ + "/rwhe";
  fs::create_directories(rwhe);
  test::WriteText(rwhe + "/RobotPosesVec.txt",
                  "1 0 0 0.1 0 1 0 0.2 0 0 1 0.3 0 0 0 1\n"
                  "1.05 0 0 0.1 0 1 0 0.2 0 0 1 0.3 0 0 0 1\n"
                  "1 0 0 0.2 0 1 0 0.2 0 0 1 0.3 0 0 0 1\n");
  test::WriteText(rwhe + "/squaresize.txt", "20mm");
  data_ = rwhe;
  ExpectRejected({"RobotPosesVec.txt", "row 2", "orthonormal"}, {"--board", "9x6"});
}

TEST_F(BadInput, RotationsAboutOneAxisOnly) {
  std::mt19937_64 rng(test::TestSeed());
  ReplaceDataset(sim::SynthesizeSingleAxisScene({}, Eigen::Vector3d(0, 0.3, 1), rng));
  ExpectRejected({"degenerate", "same axis"});
}

TEST_F(BadInput, PureTranslationsOnly) {
  std::mt19937_64 rng(test::TestSeed());
  ReplaceDataset(sim::SynthesizePureTranslationScene({}, rng));
  ExpectRejected({"degenerate motion: fewer than two robot motions rotate by at least 1 deg"});
}

}  // namespace
}  // namespace handeye
