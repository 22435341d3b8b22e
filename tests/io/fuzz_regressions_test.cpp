// Inputs found by the fuzz targets (tests/fuzz, docs/reliability.md section 6) that once escaped
// as an exception other than io::IoError (the CLI's "internal error", exit 1). Each file in
// tests/io/regressions is the fuzzer's crash input, kept verbatim; it must now be an IoError that
// names the file.
#include <gtest/gtest.h>

#include "handeye/io/camera_files.h"
#include "handeye/io/dataset.h"
#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/manifest.h"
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
  ExpectIoError(Regression("camera_yaml_huge_matrix.yaml"), [](const std::string& p) { ReadOpenCvCameraYaml(p); },
                "must be an integer from 1 to 16");
}

TEST(FuzzRegressions, OpenCvCameraYamlThatMakesOpenCvThrowLengthError) {
  // OpenCV's YAML reader threw std::length_error (basic_string::_M_create) out of this input.
  ExpectIoError(Regression("camera_yaml_length_error.yaml"), [](const std::string& p) { ReadOpenCvCameraYaml(p); },
                "OpenCV");
}

}  // namespace
}  // namespace handeye::io
