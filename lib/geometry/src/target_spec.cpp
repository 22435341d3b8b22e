#include "handeye/geometry/target_spec.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace handeye {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct DictionaryInfo {
  const char* name;
  int bits;
  int size;
  int opencv_id;  // cv::aruco::PREDEFINED_DICTIONARY_NAME
};

// OpenCV's predefined ArUco dictionaries (cv::aruco::PREDEFINED_DICTIONARY_NAME) and the classic
// AprilTag families of libapriltag (a square data grid inside one black border cell).
constexpr DictionaryInfo kArucoDictionaries[] = {
    {"DICT_4X4_50", 4, 50, 0},        {"DICT_4X4_100", 4, 100, 1},     {"DICT_4X4_250", 4, 250, 2},
    {"DICT_4X4_1000", 4, 1000, 3},    {"DICT_5X5_50", 5, 50, 4},       {"DICT_5X5_100", 5, 100, 5},
    {"DICT_5X5_250", 5, 250, 6},      {"DICT_5X5_1000", 5, 1000, 7},   {"DICT_6X6_50", 6, 50, 8},
    {"DICT_6X6_100", 6, 100, 9},      {"DICT_6X6_250", 6, 250, 10},     {"DICT_6X6_1000", 6, 1000, 11},
    {"DICT_7X7_50", 7, 50, 12},        {"DICT_7X7_100", 7, 100, 13},     {"DICT_7X7_250", 7, 250, 14},
    {"DICT_7X7_1000", 7, 1000, 15},    {"DICT_ARUCO_ORIGINAL", 5, 1024, 16}};
constexpr DictionaryInfo kAprilTagFamilies[] = {
    {"tag16h5", 4, 30, 17}, {"tag25h9", 5, 35, 18}, {"tag36h11", 6, 587, 20}};

const DictionaryInfo* FindDictionary(TargetType type, const std::string& name) {
  if (type == TargetType::kCharuco) {
    for (const DictionaryInfo& d : kArucoDictionaries)
      if (name == d.name) return &d;
  } else if (type == TargetType::kAprilTag) {
    for (const DictionaryInfo& d : kAprilTagFamilies)
      if (name == d.name) return &d;
  }
  return nullptr;
}

std::string Names(TargetType type) {
  std::string s;
  if (type == TargetType::kCharuco)
    for (const DictionaryInfo& d : kArucoDictionaries) s += (s.empty() ? "" : ", ") + std::string(d.name);
  else
    for (const DictionaryInfo& d : kAprilTagFamilies) s += (s.empty() ? "" : ", ") + std::string(d.name);
  return s;
}

std::string Len(double m) {
  std::ostringstream os;
  os.precision(12);
  os << m;
  return os.str();
}

bool Fail(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

bool PositiveLength(double v) { return std::isfinite(v) && v > 0.0; }

// No printed target has more than this many points, squares or tags a side (io::kMaxBoardSide is
// the chessboard's): a larger grid is a typing error, and its point arrays would not fit in memory.
constexpr int kMaxSide = 500;
// Printed targets have squares, spacings and tags of 0.5 mm to 0.5 m, the chessboard square's
// bounds (io/plausibility.h): outside them a length was given in the wrong unit.
constexpr double kMinPitchM = 0.0005, kMaxPitchM = 0.5;

// The bounds every type shares: grid sides and the pitch's unit.
bool WithinBounds(const TargetSpec& t, std::string* why) {
  const std::string name = ToString(t.type);
  if (t.cols > kMaxSide || t.rows > kMaxSide)
    return Fail(why, name + " grid " + std::to_string(t.cols) + "x" + std::to_string(t.rows) + " has more than " +
                         std::to_string(kMaxSide) + " a side: no printed target has");
  if (PositiveLength(t.pitch_m) && t.pitch_m > kMaxPitchM)
    return Fail(why, name + " length " + Len(t.pitch_m) + " m is larger than any printed target (0.5 m): it looks like mm given "
                         "as m (write e.g. 25mm or 0.025)");
  if (PositiveLength(t.pitch_m) && t.pitch_m < kMinPitchM)
    return Fail(why, name + " length " + Len(t.pitch_m) + " m is smaller than any printed target (0.5 mm): it looks like m "
                         "given as mm");
  if (std::isfinite(t.size_m) && t.size_m > kMaxPitchM)
    return Fail(why, name + " length " + Len(t.size_m) + " m is larger than any printed target (0.5 m): it looks like mm given "
                         "as m");
  return true;
}

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}

bool ParseGrid(const std::string& text, int* cols, int* rows) {
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size() || text.size() > 11) return false;
  const std::string a = text.substr(0, x), b = text.substr(x + 1);
  for (const std::string& s : {a, b})
    if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  *cols = std::atoi(a.c_str());
  *rows = std::atoi(b.c_str());
  return true;
}

}  // namespace

const char* ToString(TargetType type) {
  switch (type) {
    case TargetType::kChessboard:
      return "chessboard";
    case TargetType::kCircles:
      return "circles";
    case TargetType::kCirclesAsymmetric:
      return "circles-asym";
    case TargetType::kCharuco:
      return "charuco";
    case TargetType::kAprilTag:
      return "apriltag";
  }
  return "unknown";
}

std::optional<TargetType> ParseTargetType(const std::string& name) {
  for (TargetType t : {TargetType::kChessboard, TargetType::kCircles, TargetType::kCirclesAsymmetric,
                       TargetType::kCharuco, TargetType::kAprilTag})
    if (name == ToString(t)) return t;
  return std::nullopt;
}

const char* ToString(Polarity polarity) {
  return polarity == Polarity::kDarkOnLight ? "dark-on-light" : "light-on-dark";
}

TargetSpec TargetSpec::Chessboard(const BoardSpec& board) {
  TargetSpec t;
  t.type = TargetType::kChessboard;
  t.cols = board.cols;
  t.rows = board.rows;
  t.pitch_m = board.square_m;
  return t;
}

BoardSpec TargetSpec::AsBoard() const { return BoardSpec{cols, rows, pitch_m}; }

bool TargetSpec::IsValid(std::string* why) const {
  const std::string name = ToString(type);
  if (!WithinBounds(*this, why)) return false;
  switch (type) {
    case TargetType::kChessboard:
      return AsBoard().IsValid(why);
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric: {
      const bool asym = type == TargetType::kCirclesAsymmetric;
      if (cols < 2 || rows < (asym ? 3 : 2))
        return Fail(why, name + " grid needs at least " + (asym ? "2 circles per row and 3 rows" : "2x2 circles") +
                             ", got " + std::to_string(cols) + "x" + std::to_string(rows));
      if (!asym && cols == rows)
        return Fail(why, "a square symmetric circle grid (" + std::to_string(cols) + "x" + std::to_string(rows) +
                             ") maps onto itself under 90-degree turns, so its point ids cannot be told apart; use "
                             "cols != rows");
      if (!PositiveLength(pitch_m)) return Fail(why, name + " spacing must be a positive length, got " + Len(pitch_m) + " m");
      const double nearest = asym ? pitch_m * std::sqrt(2.0) : pitch_m;
      if (!(size_m >= 0.0) || !std::isfinite(size_m) || size_m >= nearest)
        return Fail(why, name + " circle diameter must be below the distance of neighbouring centres (" + Len(nearest) +
                             " m), got " + Len(size_m) + " m");
      return true;
    }
    case TargetType::kCharuco: {
      if (cols < 3 || rows < 3)
        return Fail(why, "charuco board needs at least 3x3 squares (2x2 inner corners), got " +
                             std::to_string(cols) + "x" + std::to_string(rows) + " squares");
      if (!PositiveLength(pitch_m)) return Fail(why, "charuco square size must be a positive length, got " + Len(pitch_m) + " m");
      if (!PositiveLength(size_m) || size_m >= pitch_m)
        return Fail(why, "charuco marker size must be positive and smaller than the square (" + Len(pitch_m) + " m), got " +
                             Len(size_m) + " m");
      const DictionaryInfo* d = FindDictionary(type, dictionary);
      if (!d) return Fail(why, "unknown ArUco dictionary '" + dictionary + "' (known: " + Names(type) + ")");
      const int markers = (cols * rows) / 2;
      if (markers > d->size)
        return Fail(why, "a " + std::to_string(cols) + "x" + std::to_string(rows) + " charuco board has " +
                             std::to_string(markers) + " markers, more than the " + std::to_string(d->size) + " of " +
                             dictionary);
      return true;
    }
    case TargetType::kAprilTag: {
      if (cols < 1 || rows < 1) return Fail(why, "apriltag grid needs at least 1x1 tags");
      if (!PositiveLength(pitch_m)) return Fail(why, "apriltag tag size must be a positive length, got " + Len(pitch_m) + " m");
      if ((cols > 1 || rows > 1) && !PositiveLength(size_m))
        return Fail(why, "apriltag grid needs a positive gap between tags, got " + Len(size_m) + " m");
      if (!(size_m >= 0.0) || !std::isfinite(size_m)) return Fail(why, "apriltag gap must be >= 0");
      const DictionaryInfo* d = FindDictionary(type, dictionary);
      if (!d) return Fail(why, "unknown AprilTag family '" + dictionary + "' (known: " + Names(type) + ")");
      if (first_id < 0 || first_id + cols * rows > d->size)
        return Fail(why, "apriltag ids " + std::to_string(first_id) + ".." + std::to_string(first_id + cols * rows - 1) +
                             " are not all in " + dictionary + " (ids 0.." + std::to_string(d->size - 1) + ")");
      return true;
    }
  }
  return Fail(why, "unknown target type");
}

int TargetSpec::PointCount() const {
  switch (type) {
    case TargetType::kChessboard:
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric:
      return cols * rows;
    case TargetType::kCharuco:
      return (cols - 1) * (rows - 1);
    case TargetType::kAprilTag:
      return 4 * cols * rows;
  }
  return 0;
}

Eigen::Vector3d TargetSpec::Point(int id) const {
  const double s = pitch_m;
  switch (type) {
    case TargetType::kChessboard:
    case TargetType::kCircles:
      return {(id % cols) * s, (id / cols) * s, 0.0};
    case TargetType::kCirclesAsymmetric: {
      const int r = id / cols, c = id % cols;
      return {(2 * c + r % 2) * s, r * s, 0.0};
    }
    case TargetType::kCharuco:
      return {(id % (cols - 1) + 1) * s, (id / (cols - 1) + 1) * s, 0.0};
    case TargetType::kAprilTag: {
      const int tag = id / 4, corner = id % 4;
      const double x0 = (tag % cols) * (s + size_m), y0 = (tag / cols) * (s + size_m);
      // Corners of the tag as printed: top-left, top-right, bottom-right, bottom-left.
      const double dx[4] = {0, s, s, 0}, dy[4] = {0, 0, s, s};
      return {x0 + dx[corner], y0 + dy[corner], 0.0};
    }
  }
  return Eigen::Vector3d::Zero();
}

std::vector<Eigen::Vector3d> TargetSpec::PointsInTarget() const {
  std::vector<Eigen::Vector3d> p;
  const int n = PointCount();
  p.reserve(static_cast<std::size_t>(std::max(0, n)));
  for (int id = 0; id < n; ++id) p.push_back(Point(id));
  return p;
}

Eigen::Vector3d TargetSpec::Centre() const {
  if (type == TargetType::kChessboard) return AsBoard().Centre();
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Eigen::Vector3d& p : PointsInTarget()) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  return {c.x(), c.y(), 0.0};
}

bool TargetSpec::FullGridOnly() const {
  return type == TargetType::kChessboard || type == TargetType::kCircles || type == TargetType::kCirclesAsymmetric;
}

bool TargetSpec::HalfTurnSymmetric() const {
  switch (type) {
    case TargetType::kChessboard:
      return (cols + rows) % 2 == 0;
    case TargetType::kCircles:
      return true;
    case TargetType::kCirclesAsymmetric:
      return rows % 2 == 0;
    case TargetType::kCharuco:
    case TargetType::kAprilTag:
      return false;  // the markers' codes are not symmetric
  }
  return false;
}

Pose TargetSpec::HalfTurn() const {
  Pose flip = Pose::Identity();
  flip.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d c = Centre();
  flip.translation() = Eigen::Vector3d(2.0 * c.x(), 2.0 * c.y(), 0.0);
  return flip;
}

void TargetSpec::PatternExtent(Eigen::Vector2d* min_xy, Eigen::Vector2d* max_xy) const {
  const double s = pitch_m;
  switch (type) {
    case TargetType::kChessboard:
      *min_xy = Eigen::Vector2d(-s, -s);
      *max_xy = Eigen::Vector2d(cols * s, rows * s);
      return;
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric: {
      const double nearest = type == TargetType::kCircles ? s : s * std::sqrt(2.0);
      const double r = 0.5 * (size_m > 0 ? size_m : 0.5 * nearest);
      const double w = type == TargetType::kCircles ? (cols - 1) * s : (2 * cols - 1) * s;
      *min_xy = Eigen::Vector2d(-r, -r);
      *max_xy = Eigen::Vector2d(w + r, (rows - 1) * s + r);
      return;
    }
    case TargetType::kCharuco:
      *min_xy = Eigen::Vector2d(0, 0);
      *max_xy = Eigen::Vector2d(cols * s, rows * s);
      return;
    case TargetType::kAprilTag:
      *min_xy = Eigen::Vector2d(0, 0);
      *max_xy = Eigen::Vector2d(cols * s + (cols - 1) * size_m, rows * s + (rows - 1) * size_m);
      return;
  }
}

int TargetSpec::DictionaryBits() const {
  const DictionaryInfo* d = FindDictionary(type, dictionary);
  return d ? d->bits : 0;
}

int TargetSpec::OpenCvDictionaryId() const {
  const DictionaryInfo* d = FindDictionary(type, dictionary);
  return d ? d->opencv_id : -1;
}

int TargetSpec::DictionarySize() const {
  const DictionaryInfo* d = FindDictionary(type, dictionary);
  return d ? d->size : 0;
}

std::string TargetSpec::ToText() const {
  std::ostringstream os;
  os << ToString(type) << ":";
  const std::string grid = std::to_string(cols) + "x" + std::to_string(rows);
  switch (type) {
    case TargetType::kChessboard:
      os << grid << ":" << Len(pitch_m);
      break;
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric:
      os << grid << ":" << Len(pitch_m);
      if (polarity == Polarity::kLightOnDark) os << ":" << ToString(polarity);
      break;
    case TargetType::kCharuco:
      os << dictionary << ":" << grid << ":" << Len(pitch_m) << ":" << Len(size_m);
      break;
    case TargetType::kAprilTag:
      os << dictionary << ":";
      if (cols == 1 && rows == 1 && size_m == 0.0) os << Len(pitch_m);
      else os << grid << ":" << Len(pitch_m) << ":" << Len(size_m);
      break;
  }
  return os.str();
}

bool ParseLengthText(const std::string& text, double* metres) {
  std::string t = text;
  double scale = 1.0;
  auto ends = [&](const std::string& suffix) {
    return t.size() > suffix.size() && t.compare(t.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends("mm")) {
    scale = 1e-3;
    t.resize(t.size() - 2);
  } else if (ends("cm")) {
    scale = 1e-2;
    t.resize(t.size() - 2);
  } else if (ends("m")) {
    t.resize(t.size() - 1);
  }
  if (t.empty() || t.size() > 32 || t.find_first_not_of("0123456789.eE+-") != std::string::npos) return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !PositiveLength(v)) return false;
  *metres = v * scale;
  return PositiveLength(*metres);
}

bool ParseTargetSpec(const std::string& text, TargetSpec* spec, std::string* why) {
  const std::vector<std::string> f = Split(text, ':');
  const std::string usage =
      "expected chessboard:COLSxROWS:SQUARE, circles:COLSxROWS:SPACING[:light-on-dark], "
      "circles-asym:COLSxROWS:UNIT[:light-on-dark], charuco:DICTIONARY:COLSxROWS:SQUARE:MARKER, "
      "apriltag:FAMILY:SIZE or apriltag:FAMILY:COLSxROWS:SIZE:GAP";
  auto bad = [&](const std::string& what) { return Fail(why, "target '" + text + "': " + what + " (" + usage + ")"); };
  if (f.empty()) return bad("empty");
  const std::optional<TargetType> type = ParseTargetType(f[0]);
  if (!type) return bad("unknown type '" + f[0] + "'");
  TargetSpec t;
  t.type = *type;
  auto grid = [&](const std::string& s, const char* what) {
    if (!ParseGrid(s, &t.cols, &t.rows)) return bad(std::string("'") + s + "' is not " + what + " COLSxROWS");
    return true;
  };
  auto length = [&](const std::string& s, double* v, const char* what) {
    if (!ParseLengthText(s, v)) return bad(std::string("'") + s + "' is not a " + what + " (metres, or with mm/cm/m)");
    return true;
  };
  switch (t.type) {
    case TargetType::kChessboard:
      if (f.size() != 3) return bad("chessboard takes 2 fields");
      if (!grid(f[1], "inner corners") || !length(f[2], &t.pitch_m, "square size")) return false;
      break;
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric:
      if (f.size() != 3 && f.size() != 4) return bad(f[0] + " takes 2 or 3 fields");
      if (!grid(f[1], "circles") || !length(f[2], &t.pitch_m, "spacing")) return false;
      if (f.size() == 4) {
        if (f[3] == "light-on-dark") t.polarity = Polarity::kLightOnDark;
        else if (f[3] == "dark-on-light") t.polarity = Polarity::kDarkOnLight;
        else return bad("'" + f[3] + "' is not dark-on-light or light-on-dark");
      }
      break;
    case TargetType::kCharuco:
      if (f.size() != 5) return bad("charuco takes 4 fields");
      t.dictionary = f[1];
      if (!grid(f[2], "squares") || !length(f[3], &t.pitch_m, "square size") || !length(f[4], &t.size_m, "marker size"))
        return false;
      break;
    case TargetType::kAprilTag:
      t.dictionary = f.size() > 1 ? f[1] : "";
      if (f.size() == 3) {
        t.cols = t.rows = 1;
        if (!length(f[2], &t.pitch_m, "tag size")) return false;
      } else if (f.size() == 5) {
        if (!grid(f[2], "tags") || !length(f[3], &t.pitch_m, "tag size") || !length(f[4], &t.size_m, "gap")) return false;
      } else {
        return bad("apriltag takes 2 or 4 fields");
      }
      break;
  }
  std::string invalid;
  if (!t.IsValid(&invalid)) return Fail(why, "target '" + text + "': " + invalid);
  *spec = t;
  return true;
}

}  // namespace handeye
