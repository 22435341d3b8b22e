#include "handeye/report/result_read.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/input_file.h"

namespace handeye::report {
namespace {

std::string StringField(const nlohmann::json& j, const char* key, const std::string& fallback,
                        const std::string& file) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_string()) throw io::IoError(file, "", std::string("'") + key + "' must be a string");
  return j.at(key).get<std::string>();
}

Pose PoseField(const nlohmann::json& j, const std::string& key, const std::string& file) {
  const std::string where = "'" + key + "'.matrix";
  if (!j.is_object() || !j.contains("matrix")) throw io::IoError(file, "", "'" + key + "' has no 'matrix'");
  const nlohmann::json& m = j.at("matrix");
  if (!m.is_array() || m.size() != 4) throw io::IoError(file, "", where + " must be 4 rows");
  Pose p = Pose::Identity();
  for (int r = 0; r < 4; ++r) {
    const nlohmann::json& row = m.at(static_cast<std::size_t>(r));
    if (!row.is_array() || row.size() != 4) {
      throw io::IoError(file, "", where + " row " + std::to_string(r + 1) + " must be 4 numbers");
    }
    for (int c = 0; c < 4; ++c) {
      const nlohmann::json& v = row.at(static_cast<std::size_t>(c));
      if (!v.is_number()) {
        throw io::IoError(file, "", where + " entry (" + std::to_string(r + 1) + ", " +
                                        std::to_string(c + 1) + ") is not a number");
      }
      const double x = v.get<double>();
      if (!std::isfinite(x)) {
        throw io::IoError(file, "", where + " entry (" + std::to_string(r + 1) + ", " +
                                        std::to_string(c + 1) + ") is not finite");
      }
      p.matrix()(r, c) = x;
    }
  }
  if (p.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw io::IoError(file, "", where + " is not rigid: its last row must be 0 0 0 1");
  }
  std::string why;
  if (!IsRotation(p.linear(), 1e-6, &why)) throw io::IoError(file, "", where + ": " + why);
  return p;
}

}  // namespace

ResultRecord ParseResultJson(const std::string& text, const std::string& file, Setup setup,
                             const std::string& fallback_method) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw io::IoError(file, "", std::string("not a result.json: ") + e.what());
  }
  if (!j.is_object()) throw io::IoError(file, "", "not a result.json: expected a JSON object");
  ResultRecord r;
  r.method = StringField(j, "method", fallback_method, file);
  r.setup = StringField(j, "setup", "", file);
  r.status = StringField(j, "status", "", file);
  r.message = StringField(j, "message", "", file);
  if (j.contains("usable")) {
    if (!j.at("usable").is_boolean()) throw io::IoError(file, "", "'usable' must be true or false");
    r.usable = j.at("usable").get<bool>();
  }
  if (r.usable) {
    const std::string key = setup == Setup::kEyeInHand ? "flange_from_cam" : "base_from_cam";
    if (!j.contains(key)) {
      throw io::IoError(file, "", "no '" + key + "' (the result is for " +
                                      (r.setup.empty() ? "?" : r.setup) + ", the dataset is " +
                                      ToString(setup) + ")");
    }
    r.camera_mount = PoseField(j.at(key), key, file);
    const std::string target_key = setup == Setup::kEyeInHand ? "base_from_target" : "flange_from_target";
    if (j.contains(target_key)) r.target_mount = PoseField(j.at(target_key), target_key, file);
  }
  r.input = StringField(j, "input", "", file);
  r.dataset = StringField(j, "dataset", "", file);
  r.tool_version = StringField(j, "tool_version", "", file);
  return r;
}

ResultRecord ReadResultJson(const std::string& path, Setup setup, const std::string& fallback_method) {
  return ParseResultJson(io::ReadInputFile(path, io::InputKind::kResultJson), path, setup, fallback_method);
}

}  // namespace handeye::report

namespace handeye::report {

ResultRecord ReadResultJsonInItsSetup(const std::string& path, const std::string& fallback_method) {
  const std::string text = io::ReadFileToString(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw io::IoError(path, "", std::string("not a result.json: ") + e.what());
  }
  if (!j.is_object() || !j.contains("setup") || !j.at("setup").is_string())
    throw io::IoError(path, "", "not a result.json: no 'setup' (eye-in-hand or eye-to-hand)");
  const std::string name = j.at("setup").get<std::string>();
  const std::optional<Setup> setup = ParseSetup(name);
  if (!setup) throw io::IoError(path, "", "'setup' is '" + name + "', expected eye-in-hand or eye-to-hand");
  return ParseResultJson(text, path, *setup, fallback_method);
}

}  // namespace handeye::report
