#include "handeye/io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>
#include <mutex>
#include <set>
#include <utility>

#include "handeye/io/error.h"

namespace handeye::io {
namespace {

constexpr std::uint64_t kKiB = 1024, kMiB = 1024 * 1024;

struct Log {
  std::mutex mutex;
  std::vector<LoggedInput> entries;
  std::set<std::pair<std::string, bool>> seen;
};

Log& TheLog() {
  static Log log;
  return log;
}

void Record(const std::string& path, bool folder, const struct stat& st) {
  Log& log = TheLog();
  std::lock_guard<std::mutex> lock(log.mutex);
  if (!log.seen.insert({path, folder}).second) return;
  log.entries.push_back({path, folder, static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)});
}

std::string SizeText(std::uint64_t bytes) {
  if (bytes >= kMiB && bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  if (bytes >= kKiB && bytes % kKiB == 0) return std::to_string(bytes / kKiB) + " KiB";
  return std::to_string(bytes) + " bytes";
}

// The message for a file that stat or open refused.
[[noreturn]] void ThrowOpenError(const std::string& path, const std::string& sample_id, int err) {
  switch (err) {
    case ENOENT: throw IoError(path, sample_id, "file does not exist");
    case ENOTDIR: throw IoError(path, sample_id, "file does not exist (a part of its path is not a folder)");
    case EACCES: throw IoError(path, sample_id, "cannot read the file: permission denied");
    case ELOOP: throw IoError(path, sample_id, "cannot read the file: too many levels of symbolic links (a symlink loop?)");
    case ENAMETOOLONG: throw IoError(path, sample_id, "cannot read the file: its name is too long");
    default: throw IoError(path, sample_id, std::string("cannot access the file: ") + std::strerror(err));
  }
}

// Why a file of this mode is not read, or empty for a regular file.
std::string NotRegular(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "is a directory, expected a file";
  if (S_ISFIFO(mode)) return "is a named pipe (FIFO), not a regular file: reading it would wait for a writer";
  if (S_ISCHR(mode)) return "is a character device (such as /dev/zero), not a regular file";
  if (S_ISBLK(mode)) return "is a block device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

void CheckSize(const std::string& path, const std::string& sample_id, InputKind kind, std::uint64_t size) {
  if (size > MaxInputBytes(kind))
    throw IoError(path, sample_id, "is " + std::to_string(size) + " bytes, more than the " + SizeText(MaxInputBytes(kind)) +
                                       " a " + InputKindName(kind) + " can be");
}

// stat() of `path` (following symlinks) that must be a regular file within the limit.
struct stat StatInput(const std::string& path, InputKind kind, const std::string& sample_id) {
  if (path.empty()) throw IoError("(empty file name)", sample_id, "no file name given");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) ThrowOpenError(path, sample_id, errno);
  const std::string why = NotRegular(st.st_mode);
  if (!why.empty()) throw IoError(path, sample_id, why);
  CheckSize(path, sample_id, kind, static_cast<std::uint64_t>(st.st_size));
  return st;
}

}  // namespace

std::uint64_t MaxInputBytes(InputKind kind) {
  switch (kind) {
    case InputKind::kPoseYaml: return 1 * kMiB;
    case InputKind::kManifest: return 1 * kMiB;
    case InputKind::kCameraFile: return 4 * kMiB;
    case InputKind::kTruth: return 64 * kMiB;
    case InputKind::kSmallText: return 64 * kKiB;
    case InputKind::kPoseTable: return 64 * kMiB;
    case InputKind::kPointFile: return 64 * kMiB;
    case InputKind::kResultJson: return 256 * kMiB;
    case InputKind::kImage: return 512 * kMiB;
    case InputKind::kOther: return 256 * kMiB;
  }
  return 256 * kMiB;
}

const char* InputKindName(InputKind kind) {
  switch (kind) {
    case InputKind::kPoseYaml: return "pose file";
    case InputKind::kManifest: return "dataset.yaml";
    case InputKind::kCameraFile: return "camera file";
    case InputKind::kTruth: return "truth.yaml";
    case InputKind::kSmallText: return "file of this kind";
    case InputKind::kPoseTable: return "robot pose table";
    case InputKind::kPointFile: return "point file";
    case InputKind::kResultJson: return "result.json";
    case InputKind::kImage: return "image";
    case InputKind::kOther: return "input file";
  }
  return "input file";
}

std::string ReadInputFile(const std::string& path, InputKind kind, const std::string& sample_id) {
  const struct stat named = StatInput(path, kind, sample_id);
  // O_NONBLOCK: should the name now be a FIFO, open must not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) ThrowOpenError(path, sample_id, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    ThrowOpenError(path, sample_id, err);
  }
  // The file opened is checked too: the name may have been replaced since the stat.
  const std::string why = NotRegular(st.st_mode);
  if (!why.empty() || st.st_dev != named.st_dev || st.st_ino != named.st_ino) {
    ::close(fd);
    throw IoError(path, sample_id, why.empty() ? "changed while it was being opened" : why);
  }
  const std::uint64_t limit = MaxInputBytes(kind);
  std::string content;
  content.resize(static_cast<std::size_t>(std::min<std::uint64_t>(static_cast<std::uint64_t>(st.st_size), limit)) + 1);
  std::size_t used = 0;
  while (true) {
    if (used == content.size()) {
      if (used > limit) break;
      content.resize(std::min<std::size_t>(content.size() * 2, static_cast<std::size_t>(limit) + 1));
    }
    const ssize_t n = ::read(fd, &content[used], content.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw IoError(path, sample_id, std::string("read error: ") + std::strerror(err));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  CheckSize(path, sample_id, kind, used);  // it grew while being read
  content.resize(used);
  Record(path, false, st);
  return content;
}

void CheckInputFile(const std::string& path, InputKind kind, const std::string& sample_id) {
  Record(path, false, StatInput(path, kind, sample_id));
}

void RecordInputFolder(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) Record(dir, true, st);
}

std::vector<LoggedInput> InputLog() {
  Log& log = TheLog();
  std::lock_guard<std::mutex> lock(log.mutex);
  return log.entries;
}

void ClearInputLog() {
  Log& log = TheLog();
  std::lock_guard<std::mutex> lock(log.mutex);
  log.entries.clear();
  log.seen.clear();
}

}  // namespace handeye::io
