#include "io_util.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "handeye/io/file_util.h"
#include "handeye/io/yaml_checks.h"

namespace handeye::io::internal {

YAML::Node LoadYamlFile(const std::string& path, InputKind kind, const std::string& sample_id) {
  return ParseYamlText(ReadInputFile(path, kind, sample_id), path, sample_id);
}

YAML::Node LoadYamlFile(const std::string& path, const std::string& sample_id) {
  return LoadYamlFile(path, InputKind::kOther, sample_id);
}

YAML::Node ParseYamlText(const std::string& text, const std::string& path, const std::string& sample_id) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << "malformed YAML at line " << e.mark.line + 1 << ", column " << e.mark.column + 1 << ": "
       << e.msg;
    throw IoError(path, sample_id, os.str());
  }
  CheckYamlText(text, path, sample_id);
  return root;
}

bool ParseDouble(const std::string& text, double* value) {
  std::string t = text;
  // YAML spellings of the special values.
  if (t == ".nan" || t == ".NaN" || t == ".NAN") t = "nan";
  if (t == ".inf" || t == ".Inf" || t == ".INF" || t == "+.inf") t = "inf";
  if (t == "-.inf" || t == "-.Inf" || t == "-.INF") t = "-inf";
  if (t.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0') return false;
  *value = v;
  return true;
}

double FiniteNumber(const YAML::Node& node, const std::string& file, const std::string& sample_id,
                    const std::string& what) {
  if (!node.IsDefined() || node.IsNull()) throw IoError(file, sample_id, what + " is missing");
  if (!node.IsScalar()) throw IoError(file, sample_id, what + " must be a number, found a list or map");
  double value = 0;
  if (!ParseDouble(node.Scalar(), &value)) {
    throw IoError(file, sample_id, what + " is not a number: '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) {
    throw IoError(file, sample_id, what + " is " + (std::isnan(value) ? "NaN" : "infinite"));
  }
  return value;
}

std::vector<double> FiniteNumbers(const YAML::Node& node, std::size_t n, const std::string& file,
                                  const std::string& sample_id, const std::string& what) {
  if (!node.IsDefined() || node.IsNull()) throw IoError(file, sample_id, what + " is missing");
  if (!node.IsSequence() || node.size() != n) {
    std::ostringstream os;
    os << what << ": expected a list of " << n << " numbers, found ";
    if (node.IsSequence()) {
      os << node.size();
    } else {
      os << (node.IsScalar() ? "a single value" : "a map");
    }
    throw IoError(file, sample_id, os.str());
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < n; ++i) {
    values.push_back(FiniteNumber(node[i], file, sample_id, what + " entry " + std::to_string(i + 1)));
  }
  return values;
}

void RejectUnknownKeys(const YAML::Node& node, std::initializer_list<const char*> allowed,
                       const std::string& file, const std::string& where) {
  if (!node.IsMap()) throw IoError(file, "", where + " must be a map of keys");
  for (const auto& kv : node) {
    // A complex key ("? [a, b]: x") is a list or map: yaml-cpp cannot convert it to text.
    if (!kv.first.IsScalar()) {
      throw IoError(file, "", "a key in " + where + " is a list or map, expected a plain name");
    }
    const std::string key = kv.first.Scalar();
    bool known = false;
    std::string list;
    for (const char* a : allowed) {
      if (key == a) known = true;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!known) {
      throw IoError(file, "", "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
    }
  }
}

std::string QuotedYaml(const std::string& text) {
  YAML::Emitter out;
  out << YAML::DoubleQuoted << text;
  return out.c_str();
}

std::string Basename(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string JoinPath(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  if (!name.empty() && name[0] == '/') return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

}  // namespace handeye::io::internal
