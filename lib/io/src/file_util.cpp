#include "handeye/io/file_util.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <system_error>
#include <vector>

#include "handeye/io/error.h"
#include "handeye/io/input_file.h"

namespace handeye::io {
namespace {

std::string ErrnoText(int err) { return std::strerror(err); }

std::string ParentDir(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// The folders of the live DeferredSync instances.
std::mutex deferred_mutex;
std::vector<std::string>& DeferredFolders() {
  static std::vector<std::string> folders;
  return folders;
}

bool SyncDeferred(const std::string& path) {
  const std::lock_guard<std::mutex> lock(deferred_mutex);
  for (const std::string& f : DeferredFolders())
    if (path.size() > f.size() && path.compare(0, f.size(), f) == 0 && path[f.size()] == '/') return true;
  return false;
}

}  // namespace

DeferredSync::DeferredSync(std::string folder) : folder_(std::move(folder)) {
  while (folder_.size() > 1 && folder_.back() == '/') folder_.pop_back();
  const std::lock_guard<std::mutex> lock(deferred_mutex);
  DeferredFolders().push_back(folder_);
}

DeferredSync::~DeferredSync() {
  const std::lock_guard<std::mutex> lock(deferred_mutex);
  auto& folders = DeferredFolders();
  for (auto it = folders.begin(); it != folders.end(); ++it) {
    if (*it == folder_) {
      folders.erase(it);
      break;
    }
  }
}

void DeferredSync::Sync() const {
  const int fd = ::open(folder_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw IoError(folder_, "", "cannot open the folder to flush it to disk: " + ErrnoText(errno));
  if (::syncfs(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw IoError(folder_, "", "flushing the folder to disk failed: " + ErrnoText(err));
  }
  ::close(fd);
}

std::string ReadFileToString(const std::string& path, const std::string& sample_id) {
  return ReadInputFile(path, InputKind::kOther, sample_id);
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const bool deferred = SyncDeferred(path);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw IoError(path, "", "cannot create temporary file " + tmp + ": " + ErrnoText(errno));
  }
  auto fail = [&](const std::string& step, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw IoError(path, "", step + " " + tmp + " failed: " + ErrnoText(err));
  };
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write to", errno);
    }
    written += static_cast<std::size_t>(n);
  }
  if (!deferred && ::fsync(fd) != 0) fail("fsync of", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(path, "", "close of " + tmp + " failed: " + ErrnoText(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(path, "", "rename from " + tmp + " failed: " + ErrnoText(err));
  }
  if (deferred) return;
  // Make the rename itself durable. Best effort: some file systems refuse fsync on a folder.
  const int dir_fd = ::open(ParentDir(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    (void)::fsync(dir_fd);
    ::close(dir_fd);
  }
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

}  // namespace handeye::io
