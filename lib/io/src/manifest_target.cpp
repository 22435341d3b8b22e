#include "manifest_target.h"

#include <cmath>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "io_util.h"

namespace handeye::io::internal {
namespace {

std::string Scalar(const YAML::Node& n, const std::string& path, const std::string& what) {
  if (!n.IsScalar()) throw IoError(path, "", what + " must be a single value");
  return n.Scalar();
}

int PositiveInt(const YAML::Node& n, const std::string& path, const std::string& what, int max = 100000) {
  const double v = FiniteNumber(n, path, "", what);
  if (v < 1 || std::floor(v) != v || v > max)
    throw IoError(path, "", what + " must be a positive integer (at most " + std::to_string(max) + "), found '" + n.Scalar() + "'");
  return static_cast<int>(v);
}

// [cols, rows] of positive integers.
void Grid(const YAML::Node& n, const std::string& path, const std::string& what, int* cols, int* rows) {
  if (!n.IsSequence() || n.size() != 2) throw IoError(path, "", what + " must be [cols, rows]");
  *cols = PositiveInt(n[0], path, what + " cols");
  *rows = PositiveInt(n[1], path, what + " rows");
}

// `<key>_m` or `<key>_mm` (not both); false when neither is given.
bool Length(const YAML::Node& t, const std::string& key, const std::string& path, double* metres) {
  const std::string m = key + "_m", mm = key + "_mm";
  if (t[m] && t[mm]) throw IoError(path, "", "give 'target." + m + "' or 'target." + mm + "', not both");
  if (!t[m] && !t[mm]) return false;
  const double v = t[m] ? FiniteNumber(t[m], path, "", "'target." + m + "'") : 1e-3 * FiniteNumber(t[mm], path, "", "'target." + mm + "'");
  if (!(v > 0)) throw IoError(path, "", "'target." + (t[m] ? m : mm) + "' must be a positive length");
  *metres = v;
  return true;
}

void RequireLength(const YAML::Node& t, const std::string& key, const std::string& path, const std::string& type, double* metres) {
  if (!Length(t, key, path, metres))
    throw IoError(path, "", "a " + type + " target needs 'target." + key + "_m' (or '" + key + "_mm')");
}

void ReadChessboardMap(const YAML::Node& t, const std::string& path, Manifest* m) {
  RejectUnknownKeys(t, {"type", "inner_corners", "square_size_m", "square_size_mm"}, path, "'target'");
  BoardSpec board;
  if (t["inner_corners"]) {
    const YAML::Node ic = t["inner_corners"];
    if (!ic.IsSequence() || ic.size() != 2) throw IoError(path, "", "'target.inner_corners' must be [cols, rows]");
    board.cols = PositiveInt(ic[0], path, "'target.inner_corners' cols");
    board.rows = PositiveInt(ic[1], path, "'target.inner_corners' rows");
  }
  if (t["square_size_m"] && t["square_size_mm"])
    throw IoError(path, "", "give 'target.square_size_m' or 'target.square_size_mm', not both");
  if (t["square_size_m"]) board.square_m = FiniteNumber(t["square_size_m"], path, "", "'target.square_size_m'");
  if (t["square_size_mm"]) board.square_m = 1e-3 * FiniteNumber(t["square_size_mm"], path, "", "'target.square_size_mm'");
  if ((t["square_size_m"] || t["square_size_mm"]) && !(board.square_m > 0))
    throw IoError(path, "", "'target' square size must be positive");
  m->board = board;
}

TargetSpec ReadTargetMap(const YAML::Node& t, TargetType type, const std::string& path) {
  TargetSpec s;
  s.type = type;
  const std::string name = ToString(type);
  switch (type) {
    case TargetType::kChessboard:
      break;
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric:
      RejectUnknownKeys(t, {"type", "grid", "spacing_m", "spacing_mm", "diameter_m", "diameter_mm", "polarity"}, path, "'target'");
      if (!t["grid"]) throw IoError(path, "", "a " + name + " target needs 'target.grid: [cols, rows]' (circles per row, rows)");
      Grid(t["grid"], path, "'target.grid'", &s.cols, &s.rows);
      RequireLength(t, "spacing", path, name, &s.pitch_m);
      Length(t, "diameter", path, &s.size_m);
      if (t["polarity"]) {
        const std::string p = Scalar(t["polarity"], path, "'target.polarity'");
        if (p == "dark-on-light") s.polarity = Polarity::kDarkOnLight;
        else if (p == "light-on-dark") s.polarity = Polarity::kLightOnDark;
        else throw IoError(path, "", "'target.polarity' must be dark-on-light or light-on-dark, found '" + p + "'");
      }
      break;
    case TargetType::kCharuco:
      RejectUnknownKeys(t, {"type", "dictionary", "squares", "square_size_m", "square_size_mm", "marker_size_m", "marker_size_mm"},
                        path, "'target'");
      if (!t["dictionary"]) throw IoError(path, "", "a charuco target needs 'target.dictionary' (e.g. DICT_5X5_100)");
      s.dictionary = Scalar(t["dictionary"], path, "'target.dictionary'");
      if (!t["squares"]) throw IoError(path, "", "a charuco target needs 'target.squares: [cols, rows]'");
      Grid(t["squares"], path, "'target.squares'", &s.cols, &s.rows);
      RequireLength(t, "square_size", path, name, &s.pitch_m);
      RequireLength(t, "marker_size", path, name, &s.size_m);
      break;
    case TargetType::kAprilTag:
      RejectUnknownKeys(t, {"type", "family", "tags", "tag_size_m", "tag_size_mm", "gap_m", "gap_mm", "first_id"}, path, "'target'");
      if (!t["family"]) throw IoError(path, "", "an apriltag target needs 'target.family' (e.g. tag36h11)");
      s.dictionary = Scalar(t["family"], path, "'target.family'");
      s.cols = s.rows = 1;
      if (t["tags"]) Grid(t["tags"], path, "'target.tags'", &s.cols, &s.rows);
      RequireLength(t, "tag_size", path, name, &s.pitch_m);
      Length(t, "gap", path, &s.size_m);
      if (t["first_id"]) {
        const double v = FiniteNumber(t["first_id"], path, "", "'target.first_id'");
        if (v < 0 || std::floor(v) != v || v > 100000) throw IoError(path, "", "'target.first_id' must be a tag id >= 0");
        s.first_id = static_cast<int>(v);
      }
      break;
  }
  std::string why;
  if (!s.IsValid(&why)) throw IoError(path, "", "'target': " + why);
  return s;
}

std::string Mm(double m) { return FormatDouble(m); }

}  // namespace

void ReadTargetBlock(const YAML::Node& t, const std::string& path, Manifest* m) {
  if (t.IsScalar()) {
    TargetSpec s;
    std::string why;
    if (!ParseTargetSpec(t.Scalar(), &s, &why)) throw IoError(path, "", "'target' " + why);
    if (s.type == TargetType::kChessboard) m->board = s.AsBoard();
    else m->target = s;
    return;
  }
  if (!t.IsMap()) throw IoError(path, "", "'target' must be a map (type: ...) or a one-line target such as chessboard:9x6:0.025");
  TargetType type = TargetType::kChessboard;
  if (t["type"]) {
    const std::string name = Scalar(t["type"], path, "'target.type'");
    const std::optional<TargetType> parsed = ParseTargetType(name);
    if (!parsed)
      throw IoError(path, "", "'target.type' '" + name + "' is not supported (supported: chessboard, circles, circles-asym, charuco, apriltag)");
    type = *parsed;
  }
  if (type == TargetType::kChessboard) ReadChessboardMap(t, path, m);
  else m->target = ReadTargetMap(t, type, path);
}

void FormatTargetBlock(const Manifest& m, std::ostream& os) {
  if (m.target) {
    const TargetSpec& t = *m.target;
    os << "target:\n  type: " << ToString(t.type) << "\n";
    switch (t.type) {
      case TargetType::kChessboard:
        os << "  inner_corners: [" << t.cols << ", " << t.rows << "]\n  square_size_m: " << Mm(t.pitch_m) << "\n";
        break;
      case TargetType::kCircles:
      case TargetType::kCirclesAsymmetric:
        os << "  grid: [" << t.cols << ", " << t.rows << "]\n  spacing_m: " << Mm(t.pitch_m) << "\n";
        if (t.size_m > 0) os << "  diameter_m: " << Mm(t.size_m) << "\n";
        os << "  polarity: " << ToString(t.polarity) << "\n";
        break;
      case TargetType::kCharuco:
        os << "  dictionary: " << t.dictionary << "\n  squares: [" << t.cols << ", " << t.rows << "]\n  square_size_m: "
           << Mm(t.pitch_m) << "\n  marker_size_m: " << Mm(t.size_m) << "\n";
        break;
      case TargetType::kAprilTag:
        os << "  family: " << t.dictionary << "\n  tags: [" << t.cols << ", " << t.rows << "]\n  tag_size_m: " << Mm(t.pitch_m)
           << "\n";
        if (t.size_m > 0) os << "  gap_m: " << Mm(t.size_m) << "\n";
        if (t.first_id != 0) os << "  first_id: " << t.first_id << "\n";
        break;
    }
    return;
  }
  if (!m.board) return;
  os << "target:\n  type: chessboard\n";
  if (m.board->cols > 0 || m.board->rows > 0) os << "  inner_corners: [" << m.board->cols << ", " << m.board->rows << "]\n";
  if (m.board->square_m > 0) os << "  square_size_m: " << Mm(m.board->square_m) << "\n";
}

void ReadCameraBlock(const YAML::Node& c, const std::string& path, Manifest* m) {
  if (c.IsScalar()) {
    m->camera_file = c.Scalar();
    return;
  }
  if (!c.IsMap())
    throw IoError(path, "", "'camera' must be an intrinsics file name (camera.xml, intrinsics.yaml) or a map {fx, fy, cx, cy, size, distortion}");
  RejectUnknownKeys(c, {"fx", "fy", "cx", "cy", "size", "distortion"}, path, "'camera'");
  CameraIntrinsics cam;
  for (const char* key : {"fx", "fy", "cx", "cy", "size"})
    if (!c[key]) throw IoError(path, "", std::string("inline 'camera' needs '") + key + "' (fx, fy, cx, cy in px, size: [width, height] px)");
  cam.fx_px = FiniteNumber(c["fx"], path, "", "'camera.fx'");
  cam.fy_px = FiniteNumber(c["fy"], path, "", "'camera.fy'");
  cam.cx_px = FiniteNumber(c["cx"], path, "", "'camera.cx'");
  cam.cy_px = FiniteNumber(c["cy"], path, "", "'camera.cy'");
  if (!(cam.fx_px > 0) || !(cam.fy_px > 0)) throw IoError(path, "", "'camera.fx' and 'camera.fy' must be positive (pixels)");
  int w = 0, h = 0;
  if (!c["size"].IsSequence() || c["size"].size() != 2) throw IoError(path, "", "'camera.size' must be [width, height] in pixels");
  w = PositiveInt(c["size"][0], path, "'camera.size' width", 100000);
  h = PositiveInt(c["size"][1], path, "'camera.size' height", 100000);
  cam.width_px = w;
  cam.height_px = h;
  if (c["distortion"]) {
    const YAML::Node d = c["distortion"];
    if (!d.IsSequence()) throw IoError(path, "", "'camera.distortion' must be a list [k1, k2, p1, p2, k3] (OpenCV order)");
    for (std::size_t i = 0; i < d.size(); ++i) {
      const double v = FiniteNumber(d[i], path, "", "'camera.distortion' entry " + std::to_string(i + 1));
      if (i < 5) cam.distortion[i] = v;
      else if (v != 0.0)
        throw IoError(path, "", "'camera.distortion' entry " + std::to_string(i + 1) +
                                    " is not zero: only the 5 coefficients k1, k2, p1, p2, k3 are supported");
    }
  }
  m->camera = cam;
}

void FormatCameraBlock(const Manifest& m, std::ostream& os) {
  if (m.camera) {
    const CameraIntrinsics& c = *m.camera;
    os << "camera:\n  fx: " << FormatDouble(c.fx_px) << "\n  fy: " << FormatDouble(c.fy_px) << "\n  cx: " << FormatDouble(c.cx_px)
       << "\n  cy: " << FormatDouble(c.cy_px) << "\n  size: [" << c.width_px << ", " << c.height_px << "]\n  distortion: [";
    for (std::size_t i = 0; i < 5; ++i) os << (i ? ", " : "") << FormatDouble(c.distortion[i]);
    os << "]\n";
    return;
  }
  if (!m.camera_file.empty()) os << "camera: " << QuotedYaml(m.camera_file) << "\n";
}

}  // namespace handeye::io::internal
