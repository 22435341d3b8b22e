// Inputs found by the fuzz targets (tests/fuzz, docs/reliability.md section 6) that escape as an
// exception other than io::IoError (the CLI's "internal error", exit 1) unless the readers check
// for them. Each file in tests/io/regressions is the fuzzer's crash input, kept verbatim; it must be
// an IoError that names the file.
#include <gtest/gtest.h>

#include "handeye/io/camera_files.h"
#include "handeye/io/dataset.h"
#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/manifest.h"
#include "handeye/io/text_scan.h"
#include "handeye/io/truth.h"
#include "handeye/test/datasets.h"

namespace handeye::io {
namespace {

std::string Regression(const std::string& name) { return test::SourceDir() + "/tests/io/regressions/" + name; }

template <typename Read>
void ExpectIoError(const std::string& path, Read read, const std::string& words) {
  try {
    read(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const IoError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(FuzzRegressions, ManifestWithAComplexKey) {
  // "? htype: ..." makes the key itself a map; yaml-cpp's as<std::string>() threw BadConversion.
  ExpectIoError(Regression("manifest_complex_key.yaml"), [](const std::string& p) { ReadManifest(p); },
                "is a list or map, expected a plain name");
}

TEST(FuzzRegressions, TruthWithADescriptionThatIsNotText) {
  // 'description' as a map; yaml-cpp's as<std::string>() threw BadConversion.
  ExpectIoError(Regression("truth_description_map.yaml"), [](const std::string& p) { ReadTruthYaml(p); },
                "must be text");
}

TEST(FuzzRegressions, ChessboardWithZeroColumns) {
  // "0 x 6" was accepted as a board with no columns.
  ExpectIoError(Regression("chessboard_zero_columns.txt"),
                [](const std::string& p) { ReadChessboardDataTxt(p); }, "inner corners must be 2 to 9999");
}

TEST(FuzzRegressions, ChessboardWithAnOverflowingSize) {
  // Found by reading the code the fuzzer pointed at: std::stoi threw std::out_of_range.
  const std::string path = test::ScratchDir("fuzz_board_overflow") + "/chessboard-data.txt";
  WriteFileAtomic(path, "Chessboard\n99999999999 x 6\nsquare size: 0.02 m\n");
  ExpectIoError(path, [](const std::string& p) { ReadChessboardDataTxt(p); }, "inner corners must be 2 to 9999");
}

TEST(FuzzRegressions, OpenCvCameraYamlWithAHugeMatrixSize) {
  // cv::FileStorage allocated a matrix of the size the file claims (48 GB) before reading it.
  // The file itself is not valid YAML ("rows:(3"); the size check is tested on a valid one too.
  ExpectIoError(Regression("camera_yaml_huge_matrix.yaml"), [](const std::string& p) { ReadOpenCvCameraYaml(p); },
                "malformed YAML at line 7");
  const std::string huge = test::ScratchDir("fuzz_camera_yaml_huge") + "/intrinsics.yaml";
  WriteFileAtomic(huge, "camera_matrix: !!opencv-matrix\n  rows: 300000000\n  cols: 3\n  dt: d\n  data: [1]\n");
  ExpectIoError(huge, [](const std::string& p) { ReadOpenCvCameraYaml(p); },
                "'camera_matrix' 'rows' must be an integer from 1 to 16");
}

TEST(FuzzRegressions, OpenCvCameraYamlThatMakesOpenCvThrowLengthError) {
  // OpenCV's YAML reader threw std::length_error (basic_string::_M_create) out of this input. It is
  // valid YAML; its distortion key is garbled, which would silently mean "no distortion".
  ExpectIoError(Regression("camera_yaml_length_error.yaml"), [](const std::string& p) { ReadOpenCvCameraYaml(p); },
                "(did you mean 'distortion_coefficients'?)");
}

TEST(FuzzRegressions, OpenCvCameraYamlOnWhichOpenCvNeverReturns) {
  // cv::FileStorage::open (OpenCV 4.6) loops forever on this input (libFuzzer timeout), so the
  // reader parses with yaml-cpp. The minimal form of the pattern, checked by hand, is the second file.
  // A hang would make this test time out (ctest's limit) rather than fail an expectation.
  // The line at column 0 starts a second YAML document, which yaml-cpp alone would drop unread.
  ExpectIoError(Regression("camera_yaml_opencv_hang.yaml"), [](const std::string& p) { ReadOpenCvCameraYaml(p); },
                "a second YAML document starts at line 3");
  const std::string minimal = test::ScratchDir("fuzz_camera_yaml_hang") + "/intrinsics.yaml";
  WriteFileAtomic(minimal, "%YAML:1.0\n r: 3\n.5\n-");
  ExpectIoError(minimal, [](const std::string& p) { ReadOpenCvCameraYaml(p); }, "a second YAML document starts at line 3");
}

// fuzz_text_scan: a pattern of six placeholders (first line) against 200 digits (second line).
// A backtracking match tries every split of the digits among the placeholders (billions here) and
// never returned; the table match returns at once. The pattern's literal ".mfrankpose_rPe_" is
// not in the name: no match.
TEST(FuzzRegressions, NamePatternWithManyPlaceholders) {
  const std::string text = ReadFileToString(Regression("name_pattern_backtracking.txt"));
  const std::size_t nl = text.find('\n');
  ASSERT_NE(nl, std::string::npos);
  const NamePattern pattern(text.substr(0, nl));
  std::string id, frame;
  EXPECT_FALSE(pattern.Match(text.substr(nl + 1), &id, &frame));
  EXPECT_EQ(id, "");
  EXPECT_EQ(frame, "");
}

}  // namespace
}  // namespace handeye::io
