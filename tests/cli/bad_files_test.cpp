// Long text, special files, impossible poses, duplicate keys and look-alike names, through the
// command (docs/BAD_INPUT.md, "Files that are not what they say"): each is exit 2 with the file
// and sample named and nothing written, or, for what is only suspicious, a note.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "cli_helpers.h"
#include "handeye/io/pose_yaml.h"
#include <opencv2/imgcodecs.hpp>
#include "handeye/test/datasets.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using test::RunCli;

class BadFiles : public test::RejectedRunTest {
 protected:
  void SetUp() override {
    MakeFolders("bad_files_");
    ASSERT_EQ(RunCli({"simulate", "--out", data_, "--samples", "8", "--seed", "11"}).code, 0);
    fs::remove(data_ + "/.handeye-output");
  }
  void ExpectRejected(const std::vector<std::string>& needles, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"calibrate", "--dataset", data_, "--out", out_};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto start = std::chrono::steady_clock::now();
    RejectedRunTest::ExpectRejected(args, needles);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << "no refusal should take long";
  }
  // Replaces the 6 numbers of a pose file.
  void WritePose(const std::string& name, const std::vector<std::string>& v) {
    std::string text = "rows: 6\ncols: 1\ndata:\n";
    for (const std::string& x : v) text += "  - [" + x + "]\n";
    test::WriteText(data_ + "/" + name, text);
  }
};

TEST_F(BadFiles, LongFlagsAreRefusedWithoutACrash) {
  const std::string digits(30000, '1');
  ExpectRejected({"--square must be a length", "(30000 characters)"}, {"--square", digits});
  ExpectRejected({"--board must be COLSxROWS", "(30005 characters)"}, {"--board", digits + "x1234"});
  ExpectRejected({"--square must be a length"}, {"--square", std::string(30000, ' ') + "x"});
}

TEST_F(BadFiles, LongBoardFilesAreRefusedWithoutACrash) {
  test::WriteText(data_ + "/chessboard-data.txt", "Chessboard\n9 x 6\nsquare size: " + std::string(26000, '0') + "1 m\n");
  ExpectRejected({"chessboard-data.txt", "line 3: square size must be a positive length"});
  test::WriteText(data_ + "/chessboard-data.txt", "Chessboard\n" + std::string(26000, '9') + " x 6\nsquare size: 0.02 m\n");
  ExpectRejected({"chessboard-data.txt", "line 2"});
  fs::remove(data_ + "/chessboard-data.txt");
  test::WriteText(data_ + "/squaresize.txt", std::string(60000, '7') + "mm");
  ExpectRejected({"squaresize.txt", "square size must be a positive length"});
}

TEST_F(BadFiles, FifosAndDevicesAreRefusedWithoutWaiting) {
  for (const char* name : {"pose_fPe_3.yaml", "pose_cPo_4.yaml", "dataset.yaml", "camera.xml"}) {
    SCOPED_TRACE(name);
    const std::string path = data_ + "/" + name;
    const std::string keep = test::ReadText(path);
    fs::remove(path);
    ASSERT_EQ(mkfifo(path.c_str(), 0644), 0);
    ExpectRejected({std::string(name), "is a named pipe (FIFO), not a regular file"});
    fs::remove(path);
    test::WriteText(path, keep);
  }
  fs::remove(data_ + "/pose_fPe_5.yaml");
  fs::create_symlink("/dev/zero", data_ + "/pose_fPe_5.yaml");
  ExpectRejected({"pose_fPe_5.yaml (sample 5): is a character device (such as /dev/zero), not a regular file"});
}

TEST_F(BadFiles, AHugePoseFileIsRefusedBeforeItIsParsed) {
  std::string text = "rows: 6\ncols: 1\ndata:\n";
  for (int i = 0; i < 6; ++i) text += "  - [0.1]\n";
  text += "# " + std::string(55 << 20, 'x') + "\n";
  test::WriteText(data_ + "/pose_fPe_2.yaml", text);
  ExpectRejected({"pose_fPe_2.yaml (sample 2): is 57671765 bytes, more than the 1 MiB a pose file can be"});
}

TEST_F(BadFiles, BoardsOpenCvCannotDetectAreUsageErrors) {
  ExpectRejected({"--board needs 3 to 500 inner corners per side; got '2x2'"}, {"--board", "2x2"});
  ExpectRejected({"--board needs 3 to 500 inner corners per side; got '1000000x2'"}, {"--board", "1000000x2"});
  ExpectRejected({"--board needs 3 to 500 inner corners per side; got '99999999999x2'"}, {"--board", "99999999999x2"});
  ExpectRejected({"--board must be COLSxROWS"}, {"--board", "9999999999999999999999x2"});
}

TEST_F(BadFiles, OneRobotPoseFarOutNamesItsFileAndSample) {
  WritePose("pose_fPe_3.yaml", {"1e6", "0.2", "0.5", "0.1", "0.2", "0.3"});
  ExpectRejected({"pose_fPe_3.yaml (sample 3): robot flange position |t| = 1e+06 m", "Is this sample in another unit?"});
  WritePose("pose_fPe_3.yaml", {"1e300", "0.2", "0.5", "0.1", "0.2", "0.3"});
  ExpectRejected({"pose_fPe_3.yaml (sample 3): robot flange position |t| = 1e+300 m"});
  // One sample in mm among metres.
  WritePose("pose_fPe_3.yaml", {"420", "-130", "610", "0.1", "0.2", "0.3"});
  ExpectRejected({"pose_fPe_3.yaml (sample 3)", "Is this sample in another unit?"});
}

TEST_F(BadFiles, ATargetBehindTheCameraNamesItsFileAndSample) {
  WritePose("pose_cPo_6.yaml", {"0.02", "-0.01", "-0.45", "0.1", "3.0", "0.2"});
  ExpectRejected({"pose_cPo_6.yaml (sample 6): the target is behind the camera (z = -0.45 m in cam_from_target)"});
}

TEST_F(BadFiles, RotationVectorsInDegreesAreRefused) {
  WritePose("pose_fPe_4.yaml", {"0.4", "0.1", "0.5", "12", "-80", "95"});
  ExpectRejected({"pose_fPe_4.yaml (sample 4): robot pose: rotation vector (12, -80, 95) has length 124.776 rad, more than a half turn",
                  "If these are degrees, the angle is 2.17775 rad"});
}

TEST_F(BadFiles, DuplicateYamlKeysAreErrorsWithTheirLines) {
  const std::string manifest = test::ReadText(data_ + "/dataset.yaml");
  test::WriteText(data_ + "/dataset.yaml", manifest + "setup: eye-to-hand\n");
  ExpectRejected({"dataset.yaml: duplicate key 'setup' at line", "in the top level (first at line"});
  test::WriteText(data_ + "/dataset.yaml", manifest);
  test::WriteText(data_ + "/pose_fPe_2.yaml",
                  "rows: 6\ncols: 1\ndata: [0.4, 0.1, 0.5, 0.1, 0.2, 0.3]\ndata: [0.9, 0.1, 0.5, 0.1, 0.2, 0.3]\n");
  ExpectRejected({"pose_fPe_2.yaml (sample 2): duplicate key 'data' at line 4 in the top level (first at line 3)"});
  test::WriteText(data_ + "/pose_fPe_2.yaml", "rows: 6\ncols: 1\ndata: [0.4, 0.1, 0.5, 0.1, 0.2, 0.3]\n---\ndata: [1, 2]\n");
  ExpectRejected({"pose_fPe_2.yaml (sample 2): a second YAML document starts at line 4"});
}

TEST_F(BadFiles, LookAlikeSampleFilesAreNamedInANote) {
  const std::string pose = test::ReadText(data_ + "/pose_fPe_2.yaml");
  for (const char* name : {"pose_fPe_-7.yaml", "pose_fPe_7.yml", "pose_fPe_ 7.yaml", "pose_fPe_\xd9\xa7.yaml",
                                   "pose_cPo_2.yaml.bak"})
    test::WriteText(data_ + "/" + std::string(name), pose);
  const test::CliRun r = RunCli({"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", root_ + "/o"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* shown : {"5 files look like sample files but are not read", "pose_fPe_-7.yaml (the id must be digits only)",
                                   "pose_fPe_7.yml (.yml: the layout reads .yaml)", "'pose_fPe_ 7.yaml'",
                                   "(the id must be ASCII digits 0-9)", "pose_cPo_2.yaml.bak (a backup copy?)"})
    EXPECT_NE(r.out.find(shown), std::string::npos) << "missing '" << shown << "' in:\n" << r.out;
}

// Rendered images (320x240), 5 samples, no pose_cPo files: the target poses come from the images.
class BadImages : public test::RejectedRunTest {
 protected:
  void SetUp() override {
    MakeFolders("bad_images_");
    const test::CliRun sim = RunCli({"simulate", "--out", data_, "--samples", "5", "--seed", "2", "--images", "--image-scale", "0.5"});
    ASSERT_EQ(sim.code, 0) << sim.err;
  }
};

TEST_F(BadImages, TinyImagesAreDroppedSamplesNotInternalErrors) {
  for (int side = 1; side <= 7; ++side) {
    SCOPED_TRACE(side);
    ASSERT_TRUE(cv::imwrite(data_ + "/image-3.png", cv::Mat(side, side, CV_8UC1, cv::Scalar(128))));
    const test::CliRun r = RunCli({"calibrate", "--dataset", data_, "--method", "opencv-park", "--out", root_ + "/o"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string size = std::to_string(side) + "x" + std::to_string(side) + " px is too small";
    EXPECT_NE(r.out.find("dropped sample 3"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(size), std::string::npos) << r.out;
  }
}

TEST_F(BadImages, ATruncatedPngIsOurMessageAloneOnStderr) {
  const std::string path = data_ + "/image-2.png";
  const std::string bytes = test::ReadText(path);
  test::WriteText(path, bytes.substr(0, bytes.size() / 2));
  ::testing::internal::CaptureStderr();  // what the decoders would print straight to file descriptor 2
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"image-2.png (sample 2)", "the PNG file is corrupt or truncated"});
  const std::string raw = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(raw.find("libpng"), std::string::npos) << raw;
  EXPECT_EQ(raw.find("Read Error"), std::string::npos) << raw;
}

// CRC-32 of PNG chunks, to forge a PNG whose chunks are whole but whose pixel data is not.
std::uint32_t Crc32(const std::string& data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char ch : data) {
    c ^= ch;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

TEST_F(BadImages, APngWithValidChecksumsButBrokenDataIsOurMessageAlone) {
  const std::string path = data_ + "/image-1.png";
  std::string bytes = test::ReadText(path);
  // The first IDAT chunk: its compressed data zeroed from byte 2 on, its CRC made to match.
  const std::size_t at = bytes.find("IDAT") - 4;
  const std::size_t length = (std::uint32_t{static_cast<unsigned char>(bytes[at])} << 24) |
                             (std::uint32_t{static_cast<unsigned char>(bytes[at + 1])} << 16) |
                             (std::uint32_t{static_cast<unsigned char>(bytes[at + 2])} << 8) |
                             std::uint32_t{static_cast<unsigned char>(bytes[at + 3])};
  for (std::size_t k = 2; k < length; ++k) bytes[at + 8 + k] = static_cast<char>(0xA5);
  const std::uint32_t crc = Crc32(bytes.substr(at + 4, 4 + length));
  for (int k = 0; k < 4; ++k) bytes[at + 8 + length + k] = static_cast<char>((crc >> (24 - 8 * k)) & 0xFF);
  test::WriteText(path, bytes);
  ::testing::internal::CaptureStderr();
  const test::CliRun r = RunCli({"detect", "--dataset", data_, "--out", out_});
  const std::string raw = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("image-1.png (sample 1): cannot decode image"), std::string::npos) << r.err;
  EXPECT_EQ(raw, "") << "printed beside our message: " << raw;
  EXPECT_EQ(test::Snapshot(out_), earlier_);
}

TEST_F(BadImages, AnImageClaimingAHugeSizeIsRefusedBeforeDecoding) {
  // A valid header for 60000 x 60000 px (3.6 Gpx) with a few bytes of data.
  std::string bytes = test::ReadText(data_ + "/image-4.png");
  for (int k = 0; k < 4; ++k) bytes[16 + k] = bytes[20 + k] = static_cast<char>((60000u >> (24 - 8 * k)) & 0xFF);
  test::WriteText(data_ + "/image-4.png", bytes);
  ExpectRejected({"detect", "--dataset", data_, "--out", out_}, {"image-4.png", "claims 60000x60000 px"});
}

}  // namespace
}  // namespace handeye
