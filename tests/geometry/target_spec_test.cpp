// Target descriptions (geometry/target_spec.h): the one-line syntax, validation, and the documented
// point layouts and ids of every target type (docs/DETECTION.md, section "Targets").
#include <gtest/gtest.h>

#include "handeye/geometry/target_spec.h"

namespace handeye {
namespace {

TargetSpec Parse(const std::string& text) {
  TargetSpec t;
  std::string why;
  EXPECT_TRUE(ParseTargetSpec(text, &t, &why)) << text << ": " << why;
  return t;
}

std::string ParseError(const std::string& text) {
  TargetSpec t;
  std::string why;
  EXPECT_FALSE(ParseTargetSpec(text, &t, &why)) << text;
  return why;
}

TEST(TargetSpec, OneLineFormsParseAndPrintBack) {
  for (const char* text : {"chessboard:9x6:0.025", "circles:7x5:0.03", "circles-asym:4x11:0.02",
                           "circles-asym:4x11:0.02:light-on-dark", "charuco:DICT_5X5_100:8x11:0.03:0.022",
                           "apriltag:tag36h11:0.05", "apriltag:tag36h11:6x6:0.04:0.012"}) {
    SCOPED_TRACE(text);
    const TargetSpec t = Parse(text);
    EXPECT_EQ(t.ToText(), text);
    EXPECT_EQ(Parse(t.ToText()).ToText(), text);
  }
  const TargetSpec c = Parse("charuco:DICT_5X5_100:8x11:30mm:2.2cm");
  EXPECT_EQ(c.type, TargetType::kCharuco);
  EXPECT_EQ(c.cols, 8);
  EXPECT_EQ(c.rows, 11);
  EXPECT_DOUBLE_EQ(c.pitch_m, 0.03);
  EXPECT_DOUBLE_EQ(c.size_m, 0.022);
  EXPECT_EQ(c.dictionary, "DICT_5X5_100");
  EXPECT_EQ(Parse("circles:7x5:0.03:dark-on-light").polarity, Polarity::kDarkOnLight);
  EXPECT_EQ(Parse("circles:7x5:0.03:light-on-dark").polarity, Polarity::kLightOnDark);
  const TargetSpec a = Parse("apriltag:tag25h9:0.08");
  EXPECT_EQ(a.cols, 1);
  EXPECT_EQ(a.rows, 1);
  EXPECT_EQ(a.PointCount(), 4);
}

TEST(TargetSpec, MalformedOrImpossibleTargetsAreNamed) {
  EXPECT_NE(ParseError("hexagons:4x4:0.02").find("unknown type 'hexagons'"), std::string::npos);
  EXPECT_NE(ParseError("chessboard:9x:0.025").find("'9x' is not inner corners COLSxROWS"), std::string::npos);
  EXPECT_NE(ParseError("chessboard:9x6").find("chessboard takes 2 fields"), std::string::npos);
  EXPECT_NE(ParseError("circles:7x5:-1").find("'-1' is not a spacing"), std::string::npos);
  EXPECT_NE(ParseError("circles:7x5:0.03mmm").find("is not a spacing"), std::string::npos);
  EXPECT_NE(ParseError("circles:5x5:0.03").find("90-degree turns"), std::string::npos);
  EXPECT_NE(ParseError("circles-asym:4x11:0.02:grey").find("not dark-on-light or light-on-dark"), std::string::npos);
  EXPECT_NE(ParseError("charuco:DICT_5X5_100:8x11:0.03:0.03").find("smaller than the square"), std::string::npos);
  EXPECT_NE(ParseError("charuco:DICT_9X9_1:8x11:0.03:0.02").find("unknown ArUco dictionary 'DICT_9X9_1'"), std::string::npos);
  EXPECT_NE(ParseError("charuco:DICT_4X4_50:12x12:0.03:0.02").find("72 markers, more than the 50"), std::string::npos);
  EXPECT_NE(ParseError("charuco:DICT_4X4_50:2x5:0.03:0.02").find("at least 3x3 squares"), std::string::npos);
  EXPECT_NE(ParseError("apriltag:tag16h5:6x6:0.04:0.01").find("ids 0..35 are not all in tag16h5"), std::string::npos);
  EXPECT_NE(ParseError("apriltag:tag99h1:0.04").find("unknown AprilTag family"), std::string::npos);
  EXPECT_NE(ParseError("").find("empty"), std::string::npos);
  // Bounded: a grid no printed target has, a length in the wrong unit.
  EXPECT_NE(ParseError("circles:99999x7:0.03").find("more than 500 a side"), std::string::npos);
  EXPECT_NE(ParseError("chessboard:9x99999:0.025").find("more than 500 a side"), std::string::npos);
  EXPECT_NE(ParseError("circles-asym:4x11:20").find("looks like mm given as m"), std::string::npos);
  EXPECT_NE(ParseError("apriltag:tag36h11:0.00004").find("looks like m given as mm"), std::string::npos);
  EXPECT_NE(ParseError("apriltag:tag36h11:2x2:0.04:3").find("looks like mm given as m"), std::string::npos);
  EXPECT_NE(ParseError("circles:7x5:1e300").find("larger than any printed target"), std::string::npos);
}

TEST(TargetSpec, ChessboardIsTheBoardSpec) {
  const BoardSpec b{9, 6, 0.025};
  const TargetSpec t = TargetSpec::Chessboard(b);
  ASSERT_TRUE(t.IsValid());
  EXPECT_EQ(t.PointCount(), b.CornerCount());
  EXPECT_EQ(t.PointsInTarget(), b.CornersInTarget());
  EXPECT_EQ(t.Centre(), b.Centre());
  EXPECT_FALSE(t.HalfTurnSymmetric());                               // 9 + 6 odd
  EXPECT_TRUE(TargetSpec::Chessboard({8, 6, 0.02}).HalfTurnSymmetric());  // 8 + 6 even
}

TEST(TargetSpec, SymmetricCircleGridLayout) {
  // Row-major, circle k = r * cols + c at (c s, r s): OpenCV's calibration sample.
  const TargetSpec t = Parse("circles:7x5:0.03");
  ASSERT_EQ(t.PointCount(), 35);
  EXPECT_EQ(t.Point(0), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(t.Point(1), Eigen::Vector3d(0.03, 0, 0));
  EXPECT_EQ(t.Point(7), Eigen::Vector3d(0, 0.03, 0));
  EXPECT_TRUE(t.Point(34).isApprox(Eigen::Vector3d(0.18, 0.12, 0)));
  EXPECT_TRUE(t.HalfTurnSymmetric());
}

TEST(TargetSpec, AsymmetricCircleGridLayout) {
  // Circle k = r * cols + c at ((2 c + r mod 2) s, r s): rows 2 s apart in x, odd rows shifted by s.
  const TargetSpec t = Parse("circles-asym:4x11:0.02");
  ASSERT_EQ(t.PointCount(), 44);
  const double s = 0.02;
  EXPECT_TRUE(t.Point(0).isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(t.Point(1).isApprox(Eigen::Vector3d(2 * s, 0, 0)));
  EXPECT_TRUE(t.Point(3).isApprox(Eigen::Vector3d(6 * s, 0, 0)));
  EXPECT_TRUE(t.Point(4).isApprox(Eigen::Vector3d(1 * s, 1 * s, 0)));
  EXPECT_TRUE(t.Point(7).isApprox(Eigen::Vector3d(7 * s, 1 * s, 0)));
  EXPECT_TRUE(t.Point(8).isApprox(Eigen::Vector3d(0, 2 * s, 0)));
  EXPECT_TRUE(t.Point(43).isApprox(Eigen::Vector3d(6 * s, 10 * s, 0)));
  EXPECT_TRUE(t.Centre().isApprox(Eigen::Vector3d(3.5 * s, 5 * s, 0)));
  // 11 rows: a half turn moves even rows onto odd ones, so the pattern is not symmetric; with an
  // even number of rows it is.
  EXPECT_FALSE(t.HalfTurnSymmetric());
  EXPECT_TRUE(Parse("circles-asym:4x10:0.02").HalfTurnSymmetric());
}

TEST(TargetSpec, HalfTurnMapsPointKOntoPointNMinus1MinusK) {
  for (const char* text : {"chessboard:8x6:0.02", "circles:7x5:0.03", "circles-asym:5x8:0.018"}) {
    SCOPED_TRACE(text);
    const TargetSpec t = Parse(text);
    ASSERT_TRUE(t.HalfTurnSymmetric());
    const int n = t.PointCount();
    for (int k = 0; k < n; ++k) EXPECT_LT((t.HalfTurn() * t.Point(n - 1 - k) - t.Point(k)).norm(), 1e-12) << k;
  }
}

TEST(TargetSpec, CharucoLayoutIsOpenCvs) {
  // Corner k = r * (cols - 1) + c at ((c + 1) s, (r + 1) s): the chessboard corners between the
  // squares, origin at the board's outer corner (OpenCV 4.6 CharucoBoard::chessboardCorners;
  // tests/detection/charuco_test.cpp compares with OpenCV itself).
  const TargetSpec t = Parse("charuco:DICT_5X5_100:5x4:0.04:0.03");
  ASSERT_EQ(t.PointCount(), 12);
  EXPECT_TRUE(t.Point(0).isApprox(Eigen::Vector3d(0.04, 0.04, 0)));
  EXPECT_TRUE(t.Point(3).isApprox(Eigen::Vector3d(0.16, 0.04, 0)));
  EXPECT_TRUE(t.Point(4).isApprox(Eigen::Vector3d(0.04, 0.08, 0)));
  EXPECT_TRUE(t.Point(11).isApprox(Eigen::Vector3d(0.16, 0.12, 0)));
  EXPECT_FALSE(t.FullGridOnly());
  EXPECT_FALSE(t.HalfTurnSymmetric());
}

TEST(TargetSpec, AprilTagGridLayout) {
  // Tag k (row-major) at ((c (size + gap), r (size + gap)); point 4 k + j is its corner j: top-left,
  // top-right, bottom-right, bottom-left as printed.
  const TargetSpec t = Parse("apriltag:tag36h11:3x2:0.04:0.01");
  ASSERT_EQ(t.PointCount(), 24);
  EXPECT_TRUE(t.Point(0).isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(t.Point(1).isApprox(Eigen::Vector3d(0.04, 0, 0)));
  EXPECT_TRUE(t.Point(2).isApprox(Eigen::Vector3d(0.04, 0.04, 0)));
  EXPECT_TRUE(t.Point(3).isApprox(Eigen::Vector3d(0, 0.04, 0)));
  EXPECT_TRUE(t.Point(4).isApprox(Eigen::Vector3d(0.05, 0, 0)));
  EXPECT_TRUE(t.Point(12).isApprox(Eigen::Vector3d(0, 0.05, 0)));
  EXPECT_TRUE(t.Point(23).isApprox(Eigen::Vector3d(0.10, 0.09, 0)));
}

}  // namespace
}  // namespace handeye
