#include "handeye/io/dataset.h"
#include "handeye/io/plausibility.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "handeye/io/camera_files.h"
#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/input_file.h"
#include "handeye/io/pose_yaml.h"
#include "dataset_internal.h"
#include "handeye/io/text_scan.h"
#include "dataset_poses.h"
#include "io_util.h"
#include "lookalike.h"

namespace handeye::io {
namespace {

namespace fs = std::filesystem;
using internal::JoinPath;

const std::vector<std::string> kImageExtensions = {"png", "jpg", "jpeg", "bmp", "pgm", "ppm", "tif", "tiff"};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// Numeric value of a digit-only id; ids are compared and de-duplicated by it ("01" == "1").
unsigned long long IdValue(const std::string& id) { return std::stoull(id); }

// id -> file name, with duplicates ("1" and "01", or image-1.png and image-1.jpg) rejected.
class IdMap {
 public:
  IdMap(std::string dir, std::string what) : dir_(std::move(dir)), what_(std::move(what)) {}
  void Add(const std::string& id, const std::string& file) {
    if (id.size() > 18) throw IoError(JoinPath(dir_, file), id, "sample id has too many digits");
    const auto [it, inserted] = by_value_.emplace(IdValue(id), std::make_pair(id, file));
    if (!inserted) {
      throw IoError(JoinPath(dir_, file), id,
                    "duplicate " + what_ + " id: " + file + " and " + it->second.second +
                        " both give sample " + std::to_string(it->first));
    }
  }
  const std::pair<std::string, std::string>* Find(unsigned long long v) const {
    const auto it = by_value_.find(v);
    return it == by_value_.end() ? nullptr : &it->second;
  }
  const std::map<unsigned long long, std::pair<std::string, std::string>>& All() const {
    return by_value_;
  }
  bool empty() const { return by_value_.empty(); }

 private:
  std::string dir_, what_;
  std::map<unsigned long long, std::pair<std::string, std::string>> by_value_;
};

// <prefix>depth-<i>.<ext> or <prefix>depth-<i>_<k>.<ext>, ext png (16-bit) or tif / tiff (float
// depth or XYZ), ignoring case; *frame is "" without _<k>.
bool MatchDepthName(const std::string& f, const std::string& prefix, std::string* id, std::string* frame) {
  for (const char* ext : {".png", ".tif", ".tiff"}) {
    frame->clear();
    if (MatchNumbered(f, prefix + "depth-", ext, id, /*icase=*/true)) return true;
    const std::size_t us = f.rfind('_');
    if (us != std::string::npos && MatchNumbered(f.substr(0, us), prefix + "depth-", "", id, true) &&
        MatchNumbered(f.substr(us), "_", ext, frame, true))
      return true;
  }
  return false;
}

struct VispFiles {
  std::string prefix;
  std::string pose_tag;  // "fPe" or "rPe"
  IdMap poses, cpos, images;
  std::string camera_file;
  VispFiles(const std::string& dir)
      : poses(dir, "robot pose"), cpos(dir, "target pose"), images(dir, "image") {}
};

// dataset.yaml files.image / files.depth: the images of every sample from the manifest's
// patterns instead of the layout's file names (manifest.h).
void ApplyFilePatterns(const std::string& dir, const Manifest& manifest, Dataset* ds) {
  const std::string manifest_path = JoinPath(dir, "dataset.yaml");
  if (ds->layout == "jin3d")
    throw IoError(manifest_path, "", "'files' is for layouts with images (ViSP, ViSP 2025, RWHE); jin3d has point files");
  std::map<unsigned long long, DatasetSample*> by_value;
  for (DatasetSample& s : ds->samples) by_value[IdValue(s.id)] = &s;
  // id value -> frame value -> file (relative to dir).
  auto scan = [&](const std::string& pattern, const std::string& key) {
    const std::size_t slash = pattern.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : pattern.substr(0, slash);
    const std::string name = slash == std::string::npos ? pattern : pattern.substr(slash + 1);
    const NamePattern name_pattern(name);
    const bool frame_group = name.find("{frame}") != std::string::npos;
    const std::string folder_path = folder.empty() ? dir : JoinPath(dir, folder);
    std::error_code ec;
    if (!fs::is_directory(folder_path, ec))
      throw IoError(manifest_path, "", "'" + key + "' '" + pattern + "': folder " + folder_path + " does not exist");
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(folder_path, ec)) names.push_back(e.path().filename().string());
    RecordInputFolder(folder_path);
    std::sort(names.begin(), names.end());
    std::map<unsigned long long, std::map<unsigned long long, std::string>> found;
    for (const std::string& f : names) {
      std::string id, frame;
      if (!name_pattern.Match(f, &id, &frame)) continue;
      const std::string rel = folder.empty() ? f : folder + "/" + f;
      if (!frame_group) frame = "0";
      if (id.size() > 18 || frame.size() > 18) throw IoError(JoinPath(dir, rel), id, "id or frame number has too many digits");
      if (!by_value.count(IdValue(id)))
        throw IoError(JoinPath(dir, rel), id, rel + " (dataset.yaml " + key + ") has no robot pose: no sample " + id);
      const auto [it, inserted] = found[IdValue(id)].emplace(IdValue(frame), rel);
      if (!inserted)
        throw IoError(JoinPath(dir, rel), id, "duplicate " + key + " file: " + rel + " and " + it->second + " are the same " +
                                                  (frame_group ? "frame" : "sample"));
    }
    if (found.empty())
      throw IoError(manifest_path, "", "'" + key + "' '" + pattern + "' matches no file in " + folder_path);
    return found;
  };
  if (!manifest.image_pattern.empty()) {
    const auto images = scan(manifest.image_pattern, "files.image");
    // The layout's own notes about missing images no longer apply.
    ds->notes.erase(std::remove_if(ds->notes.begin(), ds->notes.end(),
                                   [](const std::string& n) { return n.find("has no image") != std::string::npos; }),
                    ds->notes.end());
    std::string without;
    for (DatasetSample& s : ds->samples) {
      const auto it = images.find(IdValue(s.id));
      s.image_path = it == images.end() ? "" : JoinPath(dir, it->second.begin()->second);
      if (s.image_path.empty()) without += " " + s.id;
    }
    if (!without.empty())
      ds->notes.push_back("samples without an image matching dataset.yaml files.image '" + manifest.image_pattern + "':" + without);
  }
  if (!manifest.depth_pattern.empty()) {
    const auto depth = scan(manifest.depth_pattern, "files.depth");
    for (DatasetSample& s : ds->samples) {
      s.depth_paths.clear();
      if (const auto it = depth.find(IdValue(s.id)); it != depth.end())
        for (const auto& [frame, rel] : it->second) s.depth_paths.push_back(JoinPath(dir, rel));
    }
  }
}

}  // namespace

std::vector<Pose> ReadRwheRobotPoses(const std::string& path, double translation_scale_to_m,
                                     std::vector<std::vector<double>>* rows) {
  const std::string text = ReadInputFile(path, InputKind::kPoseTable);
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  while (!lines.empty() && Trim(lines.back()).empty()) lines.pop_back();
  if (lines.empty()) throw IoError(path, "", "no robot poses (file is empty)");
  std::vector<Pose> poses;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string row = std::to_string(k + 1);
    const std::string where = "row " + row;
    std::istringstream ls(lines[k]);
    std::vector<double> v;
    for (std::string tok; ls >> tok;) {
      double x = 0;
      if (!internal::ParseDouble(tok, &x)) {
        throw IoError(path, row, where + ": '" + tok + "' is not a number");
      }
      if (!std::isfinite(x)) {
        throw IoError(path, row, where + " entry " + std::to_string(v.size() + 1) + " is " +
                                     (std::isnan(x) ? "NaN" : "infinite"));
      }
      v.push_back(x);
    }
    if (v.empty()) {
      throw IoError(path, row, where + " is empty (row k is sample k, so blank lines are not allowed)");
    }
    if (v.size() != 16) {
      throw IoError(path, row, where + ": expected 16 numbers (a row-major 4x4 matrix), found " +
                                   std::to_string(v.size()));
    }
    Eigen::Matrix4d m;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) m(i, j) = v[static_cast<std::size_t>(4 * i + j)];
    const double last = std::max({std::abs(m(3, 0)), std::abs(m(3, 1)), std::abs(m(3, 2)),
                                  std::abs(m(3, 3) - 1.0)});
    if (last > 1e-9) {
      std::ostringstream os;
      os << where << ": last matrix row must be 0 0 0 1, found " << m(3, 0) << " " << m(3, 1) << " "
         << m(3, 2) << " " << m(3, 3);
      throw IoError(path, row, os.str());
    }
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    std::string why;
    if (!IsRotation(r, 1e-5, &why)) throw IoError(path, row, where + ": " + why);
    poses.push_back(MakePose(ProjectToSO3(r), translation_scale_to_m * m.topRightCorner<3, 1>()));
    if (rows) rows->push_back(v);
  }
  return poses;
}

Dataset LoadDataset(const std::string& dir_in, const LoadOptions& options) {
  std::string dir = dir_in;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw IoError(dir, "", "dataset folder does not exist");
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "", "is a file, expected a dataset folder");

  std::vector<std::string> files;
  fs::directory_iterator it(dir, ec);
  if (ec) throw IoError(dir, "", "cannot list dataset folder: " + ec.message());
  for (const auto& entry : it) files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  RecordInputFolder(dir);
  const std::set<std::string> file_set(files.begin(), files.end());

  Dataset ds;
  ds.dir = dir;
  std::set<std::string> read_names;  // files of `dir` the layout reads, for the look-alike note
  std::string expected_names;        // the layout's sample file names, for that note
  if (file_set.count("dataset.yaml")) ds.manifest = ReadManifest(JoinPath(dir, "dataset.yaml"));
  const Manifest manifest = ds.manifest.value_or(Manifest{});
  const double robot_scale = manifest.robot_translation_scale_to_m.value_or(1.0);

  // ---- Layout detection.
  std::map<std::string, std::string> visp_prefixes;  // prefix + tag -> example file
  for (const auto& f : files) {
    std::string prefix, id;
    for (const char* tag : {"fPe", "rPe"})
      if (MatchAfterPrefix(f, std::string("pose_") + tag + "_", ".yaml", &prefix, &id))
        visp_prefixes.emplace(prefix + "|" + tag, f);
  }
  const bool has_rwhe = file_set.count("RobotPosesVec.txt") > 0;
  const bool has_jin3d = fs::is_regular_file(JoinPath(dir, "robot/tcp.txt"), ec) &&
                         fs::is_directory(JoinPath(dir, "pointUndistort"), ec);
  if (has_jin3d && (has_rwhe || !visp_prefixes.empty())) {
    throw IoError(dir, "", "several robot pose sets in one folder (robot/tcp.txt and " +
                               (has_rwhe ? std::string("RobotPosesVec.txt") : visp_prefixes.begin()->second) +
                               "); keep one dataset per folder");
  }
  if (visp_prefixes.size() > 1 || (has_rwhe && !visp_prefixes.empty())) {
    std::string list;
    for (const auto& [k, f] : visp_prefixes) list += (list.empty() ? "" : ", ") + f;
    if (has_rwhe) list += (list.empty() ? "" : ", ") + std::string("RobotPosesVec.txt");
    throw IoError(dir, "", "several robot pose sets in one folder (" + list +
                               "); keep one dataset per folder");
  }
  const bool has_manifest_poses = internal::HasManifestRobotPoses(manifest);
  if (has_manifest_poses && (has_jin3d || has_rwhe || !visp_prefixes.empty())) {
    throw IoError(JoinPath(dir, "dataset.yaml"), "",
                  "robot_poses names pose files, but the folder also holds " +
                      std::string(has_jin3d ? "robot/tcp.txt" : has_rwhe ? "RobotPosesVec.txt" : visp_prefixes.begin()->second) +
                      ": keep one source of robot poses per folder");
  }
  if (visp_prefixes.empty() && !has_rwhe && !has_jin3d && !has_manifest_poses) {
    throw IoError(dir, "",
                  "no dataset layout recognised: looked for pose_fPe_<i>.yaml (ViSP 3.x tutorial), "
                  "<prefix>pose_rPe_<i>.yaml (ViSP 2025 apps, e.g. franka_pose_rPe_1.yaml), "
                  "RobotPosesVec.txt (RWHE-Calib), robot/tcp.txt + pointUndistort/ (jin3d), and a dataset.yaml "
                  "robot_poses block with 'table' or 'files' (any controller's export, docs/BRING_YOUR_OWN_ROBOT.md)");
  }

  const double points_scale = manifest.points_scale_to_m.value_or(1.0);
  const std::string points_unit = points_scale == 1.0 ? "m" : "mm";
  if (has_manifest_poses) {
    internal::LoadManifestRobotPoses(dir, manifest, &ds);
  } else if (has_jin3d) {
    ds.layout = "jin3d";
    const std::string poses_path = JoinPath(dir, "robot/tcp.txt");
    // PROVENANCE of the data: mm and R = Rz(yaw) Ry(pitch) Rx(roll); the manifest may say otherwise.
    const EulerConvention euler = manifest.euler.value_or(*ParseEulerConvention("zyx"));
    const double jin_robot_scale = manifest.robot_translation_scale_to_m.value_or(1e-3);
    const double jin_points_scale = manifest.points_scale_to_m.value_or(1e-3);
    const std::string jin_points_unit = jin_points_scale == 1.0 ? "m" : "mm";
    std::vector<std::vector<double>> rows;
    const std::vector<Pose> poses = ReadEulerPoseRows(poses_path, euler, jin_robot_scale, &rows);
    ds.robot_reading.format = RotationFormat::kEuler;
    ds.robot_reading.euler = SequenceOf(euler, ds.robot_reading.euler_value);
    ds.robot_reading.translation_scale_to_m = jin_robot_scale;
    ds.robot_reading_source = "the jin3d layout (x y z roll pitch yaw, Euler " + euler.Name() + " by axis)";
    const std::string points_dir = JoinPath(dir, "pointUndistort");
    IdMap point_files(points_dir, "point file");
    std::vector<std::string> point_names;
    for (const auto& entry : fs::directory_iterator(points_dir, ec)) point_names.push_back(entry.path().filename().string());
    RecordInputFolder(points_dir);
    std::sort(point_names.begin(), point_names.end());
    std::set<std::string> point_names_read;
    for (const auto& f : point_names) {
      std::string id;
      if (MatchNumbered(f, "", "_undistort.txt", &id)) {
        point_files.Add(id, f);
        point_names_read.insert(f);
      }
    }
    const std::string point_note = internal::LookAlikeNote(points_dir, point_names, point_names_read, "<k>_undistort.txt");
    if (!point_note.empty()) ds.notes.push_back("pointUndistort/: " + point_note);
    expected_names = "robot/tcp.txt and pointUndistort/<k>_undistort.txt";
    for (const auto& [value, id_file] : point_files.All()) {
      if (value < 1 || value > poses.size()) {
        throw IoError(JoinPath(points_dir, id_file.second), id_file.first,
                      "point file " + id_file.second + " has no robot pose: " + poses_path +
                          " has rows 1.." + std::to_string(poses.size()));
      }
    }
    std::vector<std::string> without;
    for (std::size_t k = 1; k <= poses.size(); ++k) {
      DatasetSample s;
      s.id = std::to_string(k);
      s.base_from_flange = poses[k - 1];
      s.robot_values = rows[k - 1];
      s.pose_source = poses_path + " row " + s.id;
      if (const auto* pf = point_files.Find(k)) {
        s.points_path = JoinPath(points_dir, pf->second);
        s.points = ReadJin3dPointFile(s.points_path, s.id, jin_points_scale, jin_points_unit);
      } else {
        without.push_back(s.id);
      }
      ds.samples.push_back(std::move(s));
    }
    ds.notes.push_back("jin3d layout: robot/tcp.txt read as x y z in " +
                       std::string(jin_robot_scale == 1.0 ? "m" : "mm") + " and Euler angles " +
                       euler.Name() + " (rad), pointUndistort in " + jin_points_unit);
    if (!without.empty()) {
      std::string list;
      for (const std::string& id : without) list += " " + id;
      ds.notes.push_back(std::to_string(without.size()) + " of " + std::to_string(poses.size()) +
                         " robot rows have no pointUndistort file (samples without points):" + list);
    }
    if (fs::is_directory(JoinPath(dir, "pointCode"), ec)) {
      ds.notes.push_back("pointCode/ (ArUco marker centres) is not read: only the corners of pointUndistort are used");
    }
  } else if (has_rwhe) {
    ds.layout = "rwhe";
    const std::string poses_path = JoinPath(dir, "RobotPosesVec.txt");
    std::vector<std::vector<double>> rows;
    const std::vector<Pose> poses = ReadRwheRobotPoses(poses_path, robot_scale, &rows);
    ds.robot_reading.format = RotationFormat::kMatrix;
    ds.robot_reading.translation_scale_to_m = robot_scale;
    ds.robot_reading_source = "the rwhe layout (RobotPosesVec.txt: row-major 4x4 base_from_flange)";
    expected_names = "RobotPosesVec.txt and <k>.png (or another image extension) with <k> in digits 0-9";
    IdMap images(dir, "image");
    std::set<std::size_t> stem_widths;
    for (const auto& f : files) {
      std::string id;
      if (!MatchNumberedWithExtension(f, "", kImageExtensions, &id)) continue;
      images.Add(id, f);
      read_names.insert(f);
      stem_widths.insert(id.size());
    }
    for (const auto& [value, id_file] : images.All()) {
      if (value < 1 || value > poses.size()) {
        throw IoError(JoinPath(dir, id_file.second), id_file.first,
                      "image " + id_file.second + " has no robot pose: " + poses_path + " has rows 1.." +
                          std::to_string(poses.size()));
      }
    }
    const std::size_t width = stem_widths.size() == 1 ? *stem_widths.begin() : 0;
    for (std::size_t k = 1; k <= poses.size(); ++k) {
      DatasetSample s;
      s.base_from_flange = poses[k - 1];
      s.robot_values = rows[k - 1];
      s.pose_source = poses_path + " row " + std::to_string(k);
      if (const auto* img = images.Find(k)) {
        s.id = img->first;
        s.image_path = JoinPath(dir, img->second);
      } else {
        s.id = std::to_string(k);
        if (s.id.size() < width) s.id = std::string(width - s.id.size(), '0') + s.id;
        ds.notes.push_back("RobotPosesVec.txt row " + std::to_string(k) + " has no image " + s.id +
                           ".png: sample " + s.id + " has no image");
      }
      ds.samples.push_back(std::move(s));
    }
  } else {
    const std::string key = visp_prefixes.begin()->first;
    const std::string prefix = key.substr(0, key.find('|'));
    const std::string tag = key.substr(key.find('|') + 1);
    ds.layout = (prefix.empty() && tag == "fPe") ? "visp" : "visp-2025";
    ds.robot_reading.translation_scale_to_m = robot_scale;  // theta-u vectors
    ds.robot_reading_source = "the " + ds.layout + " layout (" + prefix + "pose_" + tag + "_<i>.yaml: t and theta-u, base_from_flange)";
    VispFiles vf(dir);
    IdMap point_files(dir, "point file");
    // sample id value -> (frame index, file); a single depth-<i>.png is frame 0.
    std::map<unsigned long long, std::map<unsigned long long, std::string>> depth_files;
    expected_names = prefix + "pose_" + tag + "_<i>.yaml, " + prefix + "pose_cPo_<i>.yaml, " + prefix + "image-<i>.png, " +
                     prefix + "points_<i>.txt, " + prefix + "depth-<i>[_<k>].png with <i> in digits 0-9";
    for (const auto& f : files) {
      std::string id, frame;
      bool matched = true;
      if (MatchNumbered(f, prefix + "pose_" + tag + "_", ".yaml", &id)) vf.poses.Add(id, f);
      else if (MatchNumbered(f, prefix + "pose_cPo_", ".yaml", &id)) vf.cpos.Add(id, f);
      else if (MatchNumberedWithExtension(f, prefix + "image-", kImageExtensions, &id)) vf.images.Add(id, f);
      else if (MatchNumbered(f, prefix + "points_", ".txt", &id)) point_files.Add(id, f);
      else if (MatchDepthName(f, prefix, &id, &frame)) {
        if (id.size() > 18 || frame.size() > 18) throw IoError(JoinPath(dir, f), id, "depth image id has too many digits");
        const auto [it, inserted] = depth_files[IdValue(id)].emplace(frame.empty() ? 0 : IdValue(frame), f);
        if (!inserted) {
          throw IoError(JoinPath(dir, f), id, "duplicate depth frame: " + f + " and " + it->second + " are the same frame");
        }
      } else {
        matched = false;
      }
      if (matched) read_names.insert(f);
    }
    for (const auto& [value, frames] : depth_files) {
      if (!vf.poses.Find(value)) {
        throw IoError(JoinPath(dir, frames.begin()->second), std::to_string(value),
                      "depth image " + frames.begin()->second + " has no robot pose " + prefix + "pose_" +
                          tag + "_" + std::to_string(value) + ".yaml");
      }
    }
    for (const auto& [value, id_file] : point_files.All()) {
      if (!vf.poses.Find(value)) {
        throw IoError(JoinPath(dir, id_file.second), id_file.first,
                      "point file " + id_file.second + " has no robot pose " + prefix + "pose_" + tag +
                          "_" + id_file.first + ".yaml");
      }
    }
    for (const auto& [value, id_file] : vf.images.All()) {
      if (!vf.poses.Find(value)) {
        throw IoError(JoinPath(dir, id_file.second), id_file.first,
                      "image " + id_file.second + " has no robot pose " + prefix + "pose_" + tag + "_" +
                          id_file.first + ".yaml");
      }
    }
    for (const auto& [value, id_file] : vf.cpos.All()) {
      if (!vf.poses.Find(value)) {
        throw IoError(JoinPath(dir, id_file.second), id_file.first,
                      "target pose " + id_file.second + " has no robot pose " + prefix + "pose_" + tag +
                          "_" + id_file.first + ".yaml");
      }
    }
    for (const auto& [value, id_file] : vf.poses.All()) {
      DatasetSample s;
      s.id = id_file.first;
      s.pose_source = JoinPath(dir, id_file.second);
      s.robot_values = ReadVispPoseValues(s.pose_source, s.id);
      const std::vector<double>& v = s.robot_values;
      s.base_from_flange = MakePose(ExpSO3(Eigen::Vector3d(v[3], v[4], v[5])), Eigen::Vector3d(v[0], v[1], v[2]));
      s.base_from_flange.translation() *= robot_scale;
      if (const auto* c = vf.cpos.Find(value)) {
        s.target_source = JoinPath(dir, c->second);
        s.target_values = ReadVispPoseValues(s.target_source, s.id);
        const std::vector<double>& w = s.target_values;
        s.cam_from_target = MakePose(ExpSO3(Eigen::Vector3d(w[3], w[4], w[5])), Eigen::Vector3d(w[0], w[1], w[2]));
      }
      if (const auto* pf = point_files.Find(value)) {
        s.points_path = JoinPath(dir, pf->second);
        s.points = ReadPointsTxt(s.points_path, s.id, points_scale, points_unit);
      }
      if (const auto d = depth_files.find(value); d != depth_files.end()) {
        for (const auto& [frame, file] : d->second) s.depth_paths.push_back(JoinPath(dir, file));
      }
      if (const auto* img = vf.images.Find(value)) {
        if (img->first != s.id) {
          throw IoError(JoinPath(dir, img->second), img->first,
                        "id spelled differently from " + id_file.second + " ('" + img->first + "' vs '" +
                            s.id + "')");
        }
        s.image_path = JoinPath(dir, img->second);
      } else if (!s.cam_from_target && s.points.empty()) {
        // Only worth saying when the sample has no target pose file either.
        ds.notes.push_back(id_file.second + " has no image " + prefix + "image-" + s.id +
                           ".png and no pose_cPo file: sample " + s.id + " has no target pose");
      }
      ds.samples.push_back(std::move(s));
    }
    if (file_set.count(prefix + "camera.xml")) vf.camera_file = prefix + "camera.xml";
    ds.camera_path = vf.camera_file.empty() ? "" : JoinPath(dir, vf.camera_file);
  }

  internal::ApplyPoseBlocks(dir, manifest, &ds);
  if (!manifest.image_pattern.empty() || !manifest.depth_pattern.empty()) ApplyFilePatterns(dir, manifest, &ds);

  // Every sample has points and none an image: intrinsics and board are not needed, so their
  // absence is not worth a note.
  const bool point_only = std::all_of(ds.samples.begin(), ds.samples.end(), [](const DatasetSample& s) {
    return s.image_path.empty() && !s.cam_from_target;
  }) && std::any_of(ds.samples.begin(), ds.samples.end(), [](const DatasetSample& s) { return !s.points.empty(); });

  // ---- Camera: the manifest names it or writes it inline; otherwise the layout's camera.xml,
  // then intrinsics.yaml.
  if (!manifest.camera_file.empty()) {
    ds.camera_path = JoinPath(dir, manifest.camera_file);
  } else if (manifest.camera) {
    ds.camera_path.clear();
  } else if (ds.camera_path.empty() && ds.layout == "manifest" && file_set.count("camera.xml")) {
    ds.camera_path = JoinPath(dir, "camera.xml");
  } else if (ds.camera_path.empty() && file_set.count("intrinsics.yaml")) {
    ds.camera_path = JoinPath(dir, "intrinsics.yaml");
  }
  if (manifest.camera) {
    ds.camera = manifest.camera;
    ds.camera_path = JoinPath(dir, "dataset.yaml") + " (camera:)";
  } else if (!ds.camera_path.empty()) {
    ds.camera = ReadCameraFile(ds.camera_path);
  } else if (!point_only) {
    ds.notes.push_back("no camera intrinsics in the folder: calibrate them from the images or add "
                       "'camera:' to dataset.yaml");
  }

  // ---- Target. A target other than a chessboard comes whole from the command line or the
  // manifest and then overrides every chessboard fact; otherwise the chessboard facts are merged,
  // highest priority first: options, manifest, chessboard-data.txt, squaresize.txt.
  if (options.target && (options.board_cols || options.board_rows || options.square_m))
    throw IoError(dir, "", "give the target or the chessboard inner corners and square size, not both");
  LoadOptions chess_options = options;
  std::optional<TargetSpec> other;
  std::string other_source;
  if (options.target && options.target->type != TargetType::kChessboard) {
    other = options.target;
    other_source = "the command line";
  } else if (options.target) {
    chess_options.board_cols = options.target->cols;
    chess_options.board_rows = options.target->rows;
    chess_options.square_m = options.target->pitch_m;
  } else if (manifest.target && !options.board_cols && !options.square_m) {
    other = manifest.target;
    other_source = "dataset.yaml";
  }
  if (other) {
    ds.target = other;
    ds.target_source = other_source;
    if (manifest.target && other_source != "dataset.yaml" && manifest.target->ToText() != other->ToText())
      ds.notes.push_back("dataset.yaml says the target is " + manifest.target->ToText() + "; using " + other->ToText() +
                         " from " + other_source);
    if (manifest.board) ds.notes.push_back("dataset.yaml describes a chessboard; using the " + other->ToText() + " target from " + other_source);
    for (const char* file : {"chessboard-data.txt", "squaresize.txt"})
      if (file_set.count(file)) ds.notes.push_back(std::string(file) + " describes a chessboard; using the " + other->ToText() + " target from " + other_source);
  } else {
    if (manifest.target)
      ds.notes.push_back("dataset.yaml says the target is " + manifest.target->ToText() + "; using the chessboard from the command line");
    internal::MergeBoardFacts(dir, file_set, manifest, chess_options, point_only, &ds);
    if (ds.board && ds.board->IsValid()) {
      ds.target = TargetSpec::Chessboard(*ds.board);
      ds.target_source = ds.board_source;
    }
  }

  // ---- Setup.
  ds.setup = options.setup.value_or(manifest.setup.value_or(Setup::kEyeInHand));
  if (options.setup && manifest.setup && *options.setup != *manifest.setup) {
    ds.notes.push_back(std::string("dataset.yaml says ") + ToString(*manifest.setup) + "; using " +
                       ToString(*options.setup) + " from the command line");
  }
  if (manifest.robot_translation_scale_to_m && *manifest.robot_translation_scale_to_m != 1.0 &&
      ds.layout != "jin3d") {
    ds.notes.push_back("robot pose translations converted from mm to m (dataset.yaml robot_poses.translation_unit)");
  }
  if (manifest.euler && ds.layout != "jin3d") {
    ds.notes.push_back("dataset.yaml robot_poses.euler is not used: " + ds.layout +
                       " robot poses are " + (ds.layout == "rwhe" ? "4x4 matrices" : "theta-u vectors"));
  }

  // ---- Ground truth.
  if (file_set.count("truth.yaml")) {
    ds.truth = ReadTruthYaml(JoinPath(dir, "truth.yaml"));
    if (ds.truth->setup != ds.setup) {
      ds.notes.push_back(std::string("truth.yaml is for ") + ToString(ds.truth->setup) +
                         " but the dataset is loaded as " + ToString(ds.setup));
    }
  }

  // ---- Units: magnitudes a robot cell can have (plausibility.h).
  CheckUnitPlausibility(&ds, ds.robot_reading.translation_scale_to_m,
                        manifest.robot_translation_scale_to_m ? "dataset.yaml robot_poses.translation_unit"
                        : ds.layout == "manifest"             ? ds.robot_reading_source
                                                              : std::string("the ") + ds.layout + " default");

  for (const DatasetSample& s : ds.samples) ds.samples_with_points += s.points.empty() ? 0 : 1;
  for (const DatasetSample& s : ds.samples) ds.samples_with_depth += s.depth_paths.empty() ? 0 : 1;
  ds.depth_scale_m_per_unit = manifest.depth_scale_m_per_unit;
  ds.depth_float_unit_m = manifest.depth_float_unit_m;
  if (ds.samples_with_depth > 0 && !ds.depth_scale_m_per_unit && !ds.depth_float_unit_m) {
    ds.notes.push_back(std::to_string(ds.samples_with_depth) +
                       " samples have depth images but dataset.yaml gives no depth.scale_m_per_unit (16-bit "
                       "images) nor depth.unit (float images): the depth images cannot be read until it does");
  }
  internal::AddLookAlikeNote(dir, files, read_names, expected_names, manifest, ds.camera_path, &ds.notes);
  std::stable_sort(ds.samples.begin(), ds.samples.end(), [](const DatasetSample& a, const DatasetSample& b) {
    return IdValue(a.id) < IdValue(b.id);
  });
  return ds;
}

}  // namespace handeye::io
