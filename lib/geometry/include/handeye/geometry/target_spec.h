// Every calibration target handeye detects, in one description: the type, its grid, its lengths,
// and the position of every target point by id in the target frame. The frames, id layouts and
// the one-line syntax (`--target`, `target:` in dataset.yaml) are in docs/DETECTION.md section
// "Targets"; the chessboard is BoardSpec's (target.h). Metres.
//
// Target points are numbered 0..PointCount()-1. A detector reports, per image, the ids it found
// with their pixels; a full-grid target (chessboard, circle grid) finds all of them or none, a
// ChArUco board or a grid of AprilTags any subset.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/target.h"

namespace handeye {

enum class TargetType {
  kChessboard,         // inner corners of a chessboard (BoardSpec)
  kCircles,            // symmetric circle grid (OpenCV findCirclesGrid, SYMMETRIC_GRID)
  kCirclesAsymmetric,  // asymmetric circle grid (ASYMMETRIC_GRID)
  kCharuco,            // ChArUco board (OpenCV aruco): the chessboard corners between the squares
  kAprilTag,           // one AprilTag or a grid of them: the four corners of every tag
};
// "chessboard", "circles", "circles-asym", "charuco", "apriltag": the names of --target and of
// target.type in dataset.yaml.
const char* ToString(TargetType type);
std::optional<TargetType> ParseTargetType(const std::string& name);

// Circle grids: dark circles on light paper, or light circles on dark paper.
enum class Polarity { kDarkOnLight, kLightOnDark };
const char* ToString(Polarity polarity);  // "dark-on-light", "light-on-dark"

struct TargetSpec {
  TargetType type = TargetType::kChessboard;
  // chessboard: inner corners per row and per column (OpenCV patternSize);
  // circles, circles-asym: circles per row and rows (OpenCV patternSize);
  // charuco: squares per row and per column (OpenCV CharucoBoard squaresX, squaresY);
  // apriltag: tags per row and rows (1 x 1: a single tag).
  int cols = 0, rows = 0;
  // chessboard, charuco: square edge. circles: distance between neighbouring centres.
  // circles-asym: the grid unit s, the distance between neighbouring rows (centres in one row are
  // 2 s apart; diagonal neighbours s sqrt(2)): OpenCV's squareSize of its calibration sample.
  // apriltag: tag edge (the outer edge of the black border).
  double pitch_m = 0.0;
  // charuco: marker edge (< pitch_m). apriltag: the gap between neighbouring tags (grids only).
  // circles: the circle diameter (0 = half the smallest centre distance; used by the renderer).
  double size_m = 0.0;
  // charuco: OpenCV dictionary name (DICT_4X4_50 ... DICT_7X7_1000, DICT_ARUCO_ORIGINAL);
  // apriltag: tag family (tag36h11, tag25h9, tag16h5: OpenCV's DICT_APRILTAG_* codes).
  std::string dictionary;
  Polarity polarity = Polarity::kDarkOnLight;  // circle grids
  int first_id = 0;  // apriltag: id of the first tag; tag k (row-major) has id first_id + k

  static TargetSpec Chessboard(const BoardSpec& board);
  bool IsValid(std::string* why = nullptr) const;
  // Chessboards only: the BoardSpec (cols, rows, square).
  BoardSpec AsBoard() const;
  // Number of target points (ids 0..PointCount()-1).
  int PointCount() const;
  // Position of point `id` in the target frame (z = 0: every target is planar).
  Eigen::Vector3d Point(int id) const;
  std::vector<Eigen::Vector3d> PointsInTarget() const;
  // Centre of the bounding box of the points, target frame.
  Eigen::Vector3d Centre() const;
  // Whether a detector finds every point or none (chessboards, circle grids) or any subset.
  bool FullGridOnly() const;
  // True when turning the printed target by 180 degrees about its normal maps it onto itself
  // (points and appearance): chessboards with cols + rows even, symmetric circle grids, asymmetric
  // circle grids with an even number of rows. The image alone cannot then tell point k from point
  // PointCount() - 1 - k; docs/DETECTION.md says how handeye resolves it from the robot motion.
  bool HalfTurnSymmetric() const;
  // The turn: x_in_detected = HalfTurn() * x_in_turned, a rotation by pi about z through Centre().
  Pose HalfTurn() const;
  // Canonical one-line form, e.g. "circles-asym:4x11:0.02", "charuco:DICT_5X5_100:8x11:0.03:0.022"
  // (ParseTargetSpec(ToText()) gives the same target).
  std::string ToText() const;
  // Extent of the printed pattern (squares, circles, markers, tags; without the white margin
  // around it), target frame, as the min and max corners of a rectangle in z = 0.
  void PatternExtent(Eigen::Vector2d* min_xy, Eigen::Vector2d* max_xy) const;
  // Bits per side of a ChArUco marker or an AprilTag's data (5 for DICT_5X5_*, 6 for tag36h11), and
  // the number of markers or tags in the dictionary or family; 0 when unknown.
  int DictionaryBits() const;
  int DictionarySize() const;
  // The dictionary as OpenCV's cv::aruco::PREDEFINED_DICTIONARY_NAME value (DICT_APRILTAG_* for the
  // AprilTag families); -1 when unknown.
  int OpenCvDictionaryId() const;
};

// Parses the one-line form (docs/DETECTION.md): lengths in metres or with a unit ("25mm",
// "0.025m", "2.5cm"). False with `why` set on a malformed text or an invalid target.
//   chessboard:COLSxROWS:SQUARE              inner corners
//   circles:COLSxROWS:SPACING[:light-on-dark]
//   circles-asym:COLSxROWS:UNIT[:light-on-dark]
//   charuco:DICTIONARY:COLSxROWS:SQUARE:MARKER   squares
//   apriltag:FAMILY:SIZE                      one tag (id 0)
//   apriltag:FAMILY:COLSxROWS:SIZE:GAP        a grid of tags, ids 0.. row-major
bool ParseTargetSpec(const std::string& text, TargetSpec* spec, std::string* why);

// A length with an optional unit: "0.025", "25mm", "2.5cm", "0.025m". False on anything else,
// and on a length that is not finite and positive.
bool ParseLengthText(const std::string& text, double* metres);

}  // namespace handeye
