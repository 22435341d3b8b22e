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

// While an instance lives, WriteFileAtomic skips the fsync of each file (and of its folder) for the
// paths below `folder`. For a folder nobody sees yet (a staged output folder), Sync() makes every
// file in it durable at once, with one syncfs() of its file system, instead of two fsyncs per file
// (5000 pose files: 20000 fsyncs, about 90 s on a disk that takes 4.5 ms for one).
class DeferredSync {
 public:
  explicit DeferredSync(std::string folder);
  ~DeferredSync();
  DeferredSync(const DeferredSync&) = delete;
  DeferredSync& operator=(const DeferredSync&) = delete;
  // Flushes the folder's file system to disk; IoError naming the folder when that fails.
  void Sync() const;

 private:
  std::string folder_;
};

// Text for XML or HTML element content and attribute values: & < > " escaped.
std::string XmlEscape(const std::string& text);

// Shortest decimal text that reads back to exactly the same double ("0.1", "-0", "1e-300").
std::string FormatDouble(double value);

}  // namespace handeye::io
