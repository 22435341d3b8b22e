// Reading the pose files a robot_poses: / target_poses: block names: one table with a row per
// sample, or one file per sample (pose_source.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/pose_source.h"
#include "handeye/io/text_scan.h"
#include "io_util.h"

namespace handeye::io {
namespace {

namespace fs = std::filesystem;

struct Field {
  std::string text;
  int column = 0;  // 1-based
};
struct Row {
  int line = 0;  // 1-based
  std::vector<Field> fields;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string Unquote(const std::string& s) {
  if (s.size() >= 2 && ((s.front() == '"' && s.back() == '"') || (s.front() == '\'' && s.back() == '\'')))
    return s.substr(1, s.size() - 2);
  return s;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsNumber(const std::string& s) {
  double v = 0;
  return internal::ParseDouble(s, &v);
}

// Lines without '#' comments and blank lines, split into fields by `delimiter` ("" = detected
// from the first line: semicolon, else comma, else whitespace).
std::vector<Row> SplitRows(const std::string& text, std::string delimiter) {
  std::vector<Row> rows;
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (Trim(line).empty()) continue;
    if (delimiter.empty()) {
      delimiter = line.find(';') != std::string::npos ? "semicolon" : line.find(',') != std::string::npos ? "comma" : "whitespace";
    }
    Row row;
    row.line = n;
    if (delimiter == "whitespace") {
      std::istringstream ls(line);
      for (std::string tok; ls >> tok;) row.fields.push_back({Unquote(tok), static_cast<int>(row.fields.size()) + 1});
    } else {
      const char d = delimiter == "comma" ? ',' : delimiter == "semicolon" ? ';' : '\t';
      std::size_t start = 0;
      while (true) {
        const std::size_t end = line.find(d, start);
        const std::string f = Trim(line.substr(start, end == std::string::npos ? std::string::npos : end - start));
        row.fields.push_back({Unquote(f), static_cast<int>(row.fields.size()) + 1});
        if (end == std::string::npos) break;
        start = end + 1;
      }
      // A trailing delimiter ("1,2,3,") adds no value.
      if (row.fields.size() > 1 && row.fields.back().text.empty()) row.fields.pop_back();
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

bool LooksLikeHeader(const Row& row) {
  return std::any_of(row.fields.begin(), row.fields.end(), [](const Field& f) { return !IsNumber(f.text); });
}

// 0-based field index of `ref` in a row with the header `names` (empty when there is none).
std::size_t Resolve(const ColumnRef& ref, const std::vector<std::string>& names, const std::string& file,
                    const std::string& block_key) {
  if (ref.index > 0) return static_cast<std::size_t>(ref.index - 1);
  if (names.empty())
    throw IoError(file, "", block_key + " names column " + ref.Text() + ", but the file has no header row: give columns by number (1 = first)");
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == ref.name) return i;
  std::size_t found = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (Lower(names[i]) == Lower(ref.name)) {
      if (found != names.size())
        throw IoError(file, "", block_key + " column " + ref.Text() + " matches two header columns (case differs): name it exactly");
      found = i;
    }
  }
  if (found != names.size()) return found;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw IoError(file, "", block_key + " column " + ref.Text() + " is not in the header (" + list + ")");
}

std::string ColumnLabel(int column, const std::vector<std::string>& names) {
  std::string s = "column " + std::to_string(column);
  if (column >= 1 && static_cast<std::size_t>(column) <= names.size()) s += " ('" + names[static_cast<std::size_t>(column - 1)] + "')";
  return s;
}

double ParseValue(const Field& f, int line, const std::vector<std::string>& names, const std::string& file,
                  const std::string& id) {
  double v = 0;
  const std::string where = "line " + std::to_string(line) + ", " + ColumnLabel(f.column, names);
  if (!internal::ParseDouble(f.text, &v)) {
    if (f.text.find(',') != std::string::npos)
      throw IoError(file, id, where + ": '" + f.text + "' is not a number (a decimal comma? use 'delimiter: semicolon' "
                                      "only when the file uses '.' for decimals)");
    throw IoError(file, id, where + ": '" + f.text + "' is not a number");
  }
  if (!std::isfinite(v)) throw IoError(file, id, where + ": value is " + std::string(std::isnan(v) ? "NaN" : "infinite"));
  return v;
}

// Converts a record; the error names the lines and columns of the values at fault.
void ConvertRecord(const PoseReading& reading, const PoseTolerances& tol, const std::vector<std::string>& names,
                   PoseRecord* rec) {
  PoseValueError error;
  if (PoseFromValues(reading, rec->values, &rec->pose, &error, tol)) return;
  std::string where;
  if (rec->values.size() == reading.ValueCount()) {
    const int l0 = rec->lines[error.first_value], l1 = rec->lines[error.last_value];
    const int c0 = rec->columns[error.first_value], c1 = rec->columns[error.last_value];
    where = "line " + std::to_string(l0) + (l1 != l0 ? "-" + std::to_string(l1) : "") + ", ";
    where += c0 == c1 && l0 == l1 ? ColumnLabel(c0, names) : "columns " + std::to_string(c0) + "-" + std::to_string(c1);
  } else {
    where = "line " + std::to_string(rec->line);
  }
  throw IoError(rec->file, rec->id, where + ": " + error.reason + " (read as " + reading.Describe() + ")");
}

std::vector<PoseRecord> ReadTable(const std::string& dir, const PoseSourceSpec& spec, const PoseReading& reading,
                                  const PoseTolerances& tol) {
  const std::string key = std::string(BlockName(spec.role)) + ".table";
  const std::string file = internal::JoinPath(dir, spec.table);
  std::vector<Row> rows = SplitRows(ReadInputFile(file, InputKind::kPoseTable), spec.delimiter);
  std::vector<std::string> names;
  if (!rows.empty() && spec.header.value_or(LooksLikeHeader(rows.front()))) {
    for (const Field& f : rows.front().fields) names.push_back(f.text);
    rows.erase(rows.begin());
  }
  if (rows.empty()) throw IoError(file, "", "no pose rows (" + key + " is empty or has only a header)");
  std::optional<std::size_t> id_col;
  if (spec.id_column) id_col = Resolve(*spec.id_column, names, file, std::string(BlockName(spec.role)) + ".id_column");
  std::vector<std::size_t> cols;
  for (const ColumnRef& c : spec.columns) cols.push_back(Resolve(c, names, file, std::string(BlockName(spec.role)) + ".columns"));
  if (cols.empty()) {
    for (std::size_t i = 0; i < rows.front().fields.size(); ++i)
      if (!id_col || i != *id_col) cols.push_back(i);
    if (cols.size() != reading.ValueCount()) {
      throw IoError(file, "", "line " + std::to_string(rows.front().line) + " has " + std::to_string(cols.size()) +
                                  " value columns but " + reading.Describe() + " needs " + std::to_string(reading.ValueCount()) +
                                  ": choose them with '" + BlockName(spec.role) + ".columns'");
    }
  }
  std::vector<PoseRecord> out;
  std::map<unsigned long long, int> seen;  // id value -> line
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& row = rows[k];
    PoseRecord rec;
    rec.file = file;
    rec.line = row.line;
    rec.source = file + " line " + std::to_string(row.line);
    const std::size_t need = std::max(id_col ? *id_col + 1 : 0, *std::max_element(cols.begin(), cols.end()) + 1);
    if (row.fields.size() < need)
      throw IoError(file, std::to_string(k + 1), "line " + std::to_string(row.line) + " has " + std::to_string(row.fields.size()) +
                                                     " columns, the pose needs column " + std::to_string(need));
    if (id_col) {
      const Field& f = row.fields[*id_col];
      if (f.text.empty() || f.text.size() > 18 ||
          !std::all_of(f.text.begin(), f.text.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        throw IoError(file, "", "line " + std::to_string(row.line) + ", " + ColumnLabel(f.column, names) + ": sample id '" + f.text +
                                    "' is not a number (ids are the digits of the image names)");
      rec.id = f.text;
    } else {
      rec.id = std::to_string(k + 1);
    }
    const unsigned long long value = std::stoull(rec.id);
    const auto [it, inserted] = seen.emplace(value, row.line);
    if (!inserted)
      throw IoError(file, rec.id, "line " + std::to_string(row.line) + ": sample " + rec.id + " again (first on line " +
                                      std::to_string(it->second) + ")");
    for (std::size_t c : cols) {
      rec.values.push_back(ParseValue(row.fields[c], row.line, names, file, rec.id));
      rec.columns.push_back(row.fields[c].column);
      rec.lines.push_back(row.line);
    }
    ConvertRecord(reading, tol, names, &rec);
    out.push_back(std::move(rec));
  }
  return out;
}

std::vector<PoseRecord> ReadFiles(const std::string& dir, const PoseSourceSpec& spec, const PoseReading& reading,
                                  const PoseTolerances& tol) {
  const std::string key = std::string(BlockName(spec.role)) + ".files";
  const std::size_t slash = spec.files.rfind('/');
  const std::string folder = slash == std::string::npos ? "" : spec.files.substr(0, slash);
  const std::string name = slash == std::string::npos ? spec.files : spec.files.substr(slash + 1);
  const std::size_t at = name.find("{id}");
  if (at == std::string::npos)
    throw IoError(internal::JoinPath(dir, "dataset.yaml"), "", "'" + key + "' '" + spec.files + "' needs {id} in its file name");
  const std::string name_prefix = name.substr(0, at), name_suffix = name.substr(at + 4);
  const std::string folder_path = folder.empty() ? dir : internal::JoinPath(dir, folder);
  std::error_code ec;
  if (!fs::is_directory(folder_path, ec))
    throw IoError(internal::JoinPath(dir, "dataset.yaml"), "", "'" + key + "' '" + spec.files + "': folder " + folder_path + " does not exist");
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(folder_path, ec)) found.push_back(e.path().filename().string());
  std::sort(found.begin(), found.end());
  std::map<unsigned long long, std::string> by_value;
  std::vector<PoseRecord> out;
  for (const std::string& f : found) {
    std::string id;
    if (!MatchNumbered(f, name_prefix, name_suffix, &id)) continue;
    const std::string file = internal::JoinPath(folder_path, f);
    if (id.size() > 18) throw IoError(file, id, "sample id has too many digits");
    const auto [it, inserted] = by_value.emplace(std::stoull(id), f);
    if (!inserted) throw IoError(file, id, "duplicate pose file id: " + f + " and " + it->second + " both give sample " + id);
    std::vector<Row> rows = SplitRows(ReadInputFile(file, InputKind::kPoseTable, id), spec.delimiter);
    std::vector<std::string> names;
    if (!rows.empty() && spec.header.value_or(LooksLikeHeader(rows.front()))) {
      for (const Field& fl : rows.front().fields) names.push_back(fl.text);
      rows.erase(rows.begin());
    }
    if (rows.empty()) throw IoError(file, id, "no pose values (the file is empty or has only a header)");
    PoseRecord rec;
    rec.id = id;
    rec.file = file;
    rec.line = rows.front().line;
    rec.source = file;
    std::vector<const Field*> all;
    std::vector<int> all_lines;
    for (const Row& r : rows)
      for (const Field& fl : r.fields) {
        all.push_back(&fl);
        all_lines.push_back(r.line);
      }
    std::vector<std::size_t> pick;
    if (!spec.columns.empty()) {
      if (!names.empty() && rows.size() > 1)
        throw IoError(file, id, "has a header and " + std::to_string(rows.size()) + " value lines: '" + std::string(BlockName(spec.role)) +
                                    ".columns' can name header columns only in a file of one value line");
      for (const ColumnRef& c : spec.columns) {
        const std::size_t i = Resolve(c, names, file, std::string(BlockName(spec.role)) + ".columns");
        if (i >= all.size())
          throw IoError(file, id, "column " + c.Text() + " is beyond the " + std::to_string(all.size()) + " values of the file");
        pick.push_back(i);
      }
    } else {
      for (std::size_t i = 0; i < all.size(); ++i) pick.push_back(i);
    }
    for (std::size_t i : pick) {
      rec.values.push_back(ParseValue(*all[i], all_lines[i], names, file, id));
      rec.columns.push_back(all[i]->column);
      rec.lines.push_back(all_lines[i]);
    }
    if (rec.values.size() != reading.ValueCount())
      throw IoError(file, id, "has " + std::to_string(rec.values.size()) + " values but " + reading.Describe() + " needs " +
                                  std::to_string(reading.ValueCount()) +
                                  (spec.columns.empty() ? ": choose them with '" + std::string(BlockName(spec.role)) + ".columns'" : ""));
    ConvertRecord(reading, tol, names, &rec);
    out.push_back(std::move(rec));
  }
  if (out.empty()) throw IoError(internal::JoinPath(dir, "dataset.yaml"), "", "'" + key + "' '" + spec.files + "' matches no file in " + folder_path);
  std::sort(out.begin(), out.end(), [](const PoseRecord& a, const PoseRecord& b) { return std::stoull(a.id) < std::stoull(b.id); });
  return out;
}

}  // namespace

std::vector<PoseRecord> ReadPoseSource(const std::string& dataset_dir, const PoseSourceSpec& spec, const PoseReading& reading,
                                       const PoseTolerances& tolerances) {
  if (!spec.table.empty()) return ReadTable(dataset_dir, spec, reading, tolerances);
  if (!spec.files.empty()) return ReadFiles(dataset_dir, spec, reading, tolerances);
  throw IoError(internal::JoinPath(dataset_dir, "dataset.yaml"), "",
                std::string("'") + BlockName(spec.role) + "' names no pose file: give 'table' or 'files'");
}

}  // namespace handeye::io
