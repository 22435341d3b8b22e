// Whole-file reads and crash-safe writes.
#pragma once

#include <string>

namespace handeye::io {

// ReadInputFile(path, InputKind::kOther, sample_id) (input_file.h): a regular file of at most
// 256 MiB, read completely and recorded in the input log. Readers of a known kind call
// ReadInputFile with their kind, for its tighter limit.
std::string ReadFileToString(const std::string& path, const std::string& sample_id = "");

// Writes `content` to `path.tmp.<pid>` in the same folder, fsyncs it, renames it onto `path`, and
// fsyncs the folder. On any failure the temporary file is removed, `path` keeps its old content (or
// stays absent), and IoError says which step failed and why (strerror).
void WriteFileAtomic(const std::string& path, const std::string& content);

// Text for XML or HTML element content and attribute values: & < > " escaped.
std::string XmlEscape(const std::string& text);

// Shortest decimal text that reads back to exactly the same double ("0.1", "-0", "1e-300").
std::string FormatDouble(double value);

}  // namespace handeye::io
