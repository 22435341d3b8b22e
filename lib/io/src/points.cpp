#include "handeye/io/points.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/input_file.h"
#include "handeye/io/pose_yaml.h"
#include "handeye/io/text_scan.h"
#include "io_util.h"

namespace handeye::io {
namespace {

namespace fs = std::filesystem;

struct Line {
  int number = 0;                   // 1-based
  std::vector<std::string> tokens;  // whitespace or comma separated, comment removed
};

// Non-empty lines of a text file, split into tokens. '#' starts a comment when `comments`.
std::vector<Line> TokenLines(const std::string& path, const std::string& sample_id, bool comments) {
  const std::string text = ReadInputFile(path, InputKind::kPointFile, sample_id);
  std::vector<Line> lines;
  std::istringstream in(text);
  int number = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++number;
    if (comments) raw = raw.substr(0, raw.find('#'));
    std::replace(raw.begin(), raw.end(), ',', ' ');
    std::istringstream ls(raw);
    Line line{number, {}};
    for (std::string tok; ls >> tok;) line.tokens.push_back(tok);
    if (!line.tokens.empty()) lines.push_back(std::move(line));
  }
  return lines;
}

std::string LineName(int number) { return "line " + std::to_string(number); }

// The numbers of a line, each finite; IoError naming the line and the token otherwise.
std::vector<double> Numbers(const Line& line, std::size_t expected, const std::string& layout,
                            const std::string& path, const std::string& sample_id) {
  const std::string where = LineName(line.number);
  if (line.tokens.size() != expected) {
    throw IoError(path, sample_id, where + ": expected " + std::to_string(expected) + " values (" +
                                       layout + "), found " + std::to_string(line.tokens.size()));
  }
  std::vector<double> v;
  for (const std::string& tok : line.tokens) {
    double x = 0;
    if (!internal::ParseDouble(tok, &x)) {
      throw IoError(path, sample_id, where + ": '" + tok + "' is not a number (" + layout + ")");
    }
    if (!std::isfinite(x)) {
      throw IoError(path, sample_id, where + " value " + std::to_string(v.size() + 1) + " is " +
                                         (std::isnan(x) ? "NaN" : "infinite"));
    }
    v.push_back(x);
  }
  return v;
}

int PointId(double value, const Line& line, const std::string& path, const std::string& sample_id) {
  if (value < 0 || value > 1e9 || std::floor(value) != value) {
    throw IoError(path, sample_id, LineName(line.number) + ": point id '" + line.tokens[0] +
                                       "' is not a non-negative integer");
  }
  return static_cast<int>(value);
}

void AddPoint(std::vector<PointRecord>* points, std::map<int, int>* seen, PointRecord p,
              const std::string& path, const std::string& sample_id) {
  const auto [it, inserted] = seen->emplace(p.point_id, p.line);
  if (!inserted) {
    throw IoError(path, sample_id, LineName(p.line) + ": point id " + std::to_string(p.point_id) +
                                       " already given on line " + std::to_string(it->second));
  }
  points->push_back(p);
}

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

void CheckPointDistances(const std::vector<PointRecord>& points, const std::string& path,
                         const std::string& sample_id, const std::string& unit_name) {
  double farthest = 0.0;
  for (const PointRecord& p : points) {
    const double d = p.p_in_cam_m.norm();
    farthest = std::max(farthest, d);
    if (d > kMaxPointDistanceM) {
      throw IoError(path, sample_id,
                    LineName(p.line) + ": point " + std::to_string(p.point_id) + " is " + Fmt(d) +
                        " m from the camera, more than any depth sensor measures (" +
                        Fmt(kMaxPointDistanceM) + " m): the file is read as " + unit_name +
                        "; if it is in mm, declare points: {unit: mm} in dataset.yaml");
    }
  }
  if (!points.empty() && farthest < kMinSampleDistanceM) {
    throw IoError(path, sample_id,
                  "every point is within " + Fmt(farthest * 1000.0) +
                      " mm of the camera centre, which no depth sensor measures: the file is read as " +
                      unit_name + "; if it is in metres, declare points: {unit: m} in dataset.yaml");
  }
}

std::vector<PointRecord> ReadPointsTxt(const std::string& path, const std::string& sample_id,
                                       double scale_to_m, const std::string& unit_name) {
  const std::vector<Line> lines = TokenLines(path, sample_id, true);
  std::vector<PointRecord> points;
  std::map<int, int> seen;
  for (const Line& line : lines) {
    const std::vector<double> v = Numbers(line, 4, "id X Y Z", path, sample_id);
    PointRecord p;
    p.point_id = PointId(v[0], line, path, sample_id);
    p.p_in_cam_m = scale_to_m * Eigen::Vector3d(v[1], v[2], v[3]);
    p.line = line.number;
    AddPoint(&points, &seen, p, path, sample_id);
  }
  if (points.empty()) {
    throw IoError(path, sample_id, "no points: a sample needs at least one line 'id X Y Z'");
  }
  CheckPointDistances(points, path, sample_id, unit_name);
  return points;
}

std::vector<PointRecord> ReadJin3dPointFile(const std::string& path, const std::string& sample_id,
                                            double scale_to_m, const std::string& unit_name) {
  const std::vector<Line> lines = TokenLines(path, sample_id, false);
  std::vector<PointRecord> points;
  std::map<int, int> seen;
  for (std::size_t i = 0; i < lines.size(); i += 2) {
    const Line& xyz = lines[i];
    const std::vector<double> v = Numbers(xyz, 4, "id X Y Z, then id u v 0", path, sample_id);
    PointRecord p;
    p.point_id = PointId(v[0], xyz, path, sample_id);
    p.p_in_cam_m = scale_to_m * Eigen::Vector3d(v[1], v[2], v[3]);
    p.line = xyz.number;
    if (i + 1 >= lines.size()) {
      throw IoError(path, sample_id, LineName(xyz.number) + ": point " + std::to_string(p.point_id) +
                                         " has no pixel line 'id u v 0' after it");
    }
    const Line& uv = lines[i + 1];
    const std::vector<double> w = Numbers(uv, 4, "id u v 0 after the 3D line", path, sample_id);
    if (w[0] != v[0] || w[3] != 0.0) {
      throw IoError(path, sample_id, LineName(uv.number) + ": expected the pixel line '" +
                                         xyz.tokens[0] + " u v 0' of point " + xyz.tokens[0] +
                                         ", found '" + uv.tokens[0] + " " + uv.tokens[1] + " " +
                                         uv.tokens[2] + " " + uv.tokens[3] + "'");
    }
    AddPoint(&points, &seen, p, path, sample_id);
  }
  if (points.empty()) throw IoError(path, sample_id, "no points (the file is empty)");
  CheckPointDistances(points, path, sample_id, unit_name);
  return points;
}

std::vector<Pose> ReadEulerPoseRows(const std::string& path, const EulerConvention& convention,
                                    double translation_scale_to_m, std::vector<std::vector<double>>* out_rows) {
  const std::string text = ReadInputFile(path, InputKind::kPoseTable);
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  while (!rows.empty() && rows.back().find_first_not_of(" \t\r") == std::string::npos) rows.pop_back();
  if (rows.empty()) throw IoError(path, "", "no robot poses (file is empty)");
  std::vector<Pose> poses;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::string row = std::to_string(k + 1);
    std::istringstream ls(rows[k]);
    Line line{static_cast<int>(k + 1), {}};
    for (std::string tok; ls >> tok;) line.tokens.push_back(tok);
    if (line.tokens.empty()) {
      throw IoError(path, row, "row " + row + " is empty (row k is sample k, so blank lines are not allowed)");
    }
    const std::vector<double> v =
        Numbers(line, 6, "x y z and three Euler angles, " + convention.Name(), path, row);
    const Eigen::Matrix3d r = EulerToRotation(convention, Eigen::Vector3d(v[3], v[4], v[5]));
    poses.push_back(MakePose(r, translation_scale_to_m * Eigen::Vector3d(v[0], v[1], v[2])));
    if (out_rows) out_rows->push_back(v);
  }
  return poses;
}

std::vector<FlangePose> ReadFlangePoses(const std::string& path) {
  std::error_code ec;
  std::vector<FlangePose> poses;
  if (fs::is_directory(path, ec)) {
    std::map<unsigned long long, std::string> by_id;
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      const std::string name = entry.path().filename().string();
      std::string id;
      if (!MatchNumbered(name, "pose_fPe_", ".yaml", &id)) continue;
      if (id.size() > 18) throw IoError(internal::JoinPath(path, name), id, "id has too many digits");
      const auto [it, inserted] = by_id.emplace(std::stoull(id), name);
      if (!inserted) {
        throw IoError(internal::JoinPath(path, name), id,
                      "duplicate pose id: " + name + " and " + it->second);
      }
    }
    if (by_id.empty()) throw IoError(path, "", "no pose_fPe_<i>.yaml files in the folder");
    RecordInputFolder(path);
    for (const auto& [value, name] : by_id) {
      FlangePose p;
      p.id = name.substr(9, name.size() - 9 - 5);
      p.source = internal::JoinPath(path, name);
      p.base_from_flange = ReadVispPoseYaml(p.source, p.id);
      poses.push_back(p);
    }
    return poses;
  }
  for (const Line& line : TokenLines(path, "", true)) {
    const std::string row = std::to_string(line.number);
    const std::vector<double> v = Numbers(line, 7, "x y z qx qy qz qw", path, row);
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      throw IoError(path, row, LineName(line.number) + ": quaternion (qx qy qz qw) is not unit (norm " +
                                   Fmt(q.norm()) + ")");
    }
    FlangePose p;
    p.id = row;
    p.source = path + " line " + row;
    p.base_from_flange = MakePose(q.normalized().toRotationMatrix(), Eigen::Vector3d(v[0], v[1], v[2]));
    poses.push_back(p);
  }
  if (poses.empty()) throw IoError(path, "", "no poses (expected lines 'x y z qx qy qz qw')");
  return poses;
}

TcpFile ReadTcpYaml(const std::string& path) {
  const YAML::Node root = internal::LoadYamlFile(path, InputKind::kSmallText);
  if (!root.IsMap()) throw IoError(path, "", "expected a map with p_in_flange_m and p_in_base_m (handeye tcp output)");
  TcpFile tcp;
  for (const char* key : {"p_in_flange_m", "p_in_base_m"}) {
    if (!root[key]) throw IoError(path, "", std::string("missing '") + key + "' (is this the output of handeye tcp?)");
    const auto v = internal::FiniteNumbers(root[key], 3, path, "", std::string("'") + key + "'");
    (std::string(key) == "p_in_flange_m" ? tcp.p_in_flange_m : tcp.p_in_base_m) = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  return tcp;
}

std::string FormatPointsTxt(const std::vector<PointObservation>& points, const std::string& comment) {
  std::string text = "# " + comment + "\n";
  for (const PointObservation& p : points)
    text += std::to_string(p.point_id) + " " + FormatDouble(p.p_in_cam.x()) + " " + FormatDouble(p.p_in_cam.y()) +
            " " + FormatDouble(p.p_in_cam.z()) + "\n";
  return text;
}

}  // namespace handeye::io
