// Private helpers shared by the io sources (not installed).
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "handeye/geometry/pose.h"
#include "handeye/io/error.h"
#include "handeye/io/input_file.h"

namespace handeye::io::internal {

// Reads a YAML file through the input gate (input_file.h: a regular file within the size limit
// of `kind`) and parses it; syntax errors become IoError with line and column, and a duplicate
// key or a second document is an IoError too (yaml_checks.h).
YAML::Node LoadYamlFile(const std::string& path, InputKind kind, const std::string& sample_id = "");
YAML::Node LoadYamlFile(const std::string& path, const std::string& sample_id = "");  // InputKind::kOther
// Parses YAML text read from `path` (for readers that adjust the text first); checks as above.
YAML::Node ParseYamlText(const std::string& text, const std::string& path, const std::string& sample_id = "");

// Strict number parsing: the whole text must be a number. NaN/inf are parsed (so the caller can
// say "NaN" rather than "not a number"); returns false on anything else.
bool ParseDouble(const std::string& text, double* value);

// A finite number from a YAML scalar; `what` names the value in messages ("'data' entry 4").
double FiniteNumber(const YAML::Node& node, const std::string& file, const std::string& sample_id,
                    const std::string& what);
// A list of exactly `n` finite numbers.
std::vector<double> FiniteNumbers(const YAML::Node& node, std::size_t n, const std::string& file,
                                  const std::string& sample_id, const std::string& what);
// IoError naming the first key of map `node` not in `allowed`.
void RejectUnknownKeys(const YAML::Node& node, std::initializer_list<const char*> allowed,
                       const std::string& file, const std::string& where);

// A YAML double-quoted scalar (one line, escapes included).
std::string QuotedYaml(const std::string& text);

std::string Basename(const std::string& path);
std::string JoinPath(const std::string& dir, const std::string& name);

}  // namespace handeye::io::internal
