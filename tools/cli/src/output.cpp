#include "output.h"

#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "common.h"
#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/input_file.h"
#include "output_marker.h"

namespace handeye::cli {
namespace {

namespace fs = std::filesystem;

struct Id {
  std::uint64_t dev = 0, ino = 0;
  bool valid = false;
  bool operator==(const Id& o) const { return valid && o.valid && dev == o.dev && ino == o.ino; }
};

Id IdOf(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return {};
  return {static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino), true};
}

// `path` absolute, with every symlink of its existing part resolved, `.`/`..` and trailing
// slashes removed.
fs::path Resolve(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (ec) throw InputError(what + ": cannot resolve it: " + ec.message());
  fs::path c = fs::weakly_canonical(abs, ec);
  if (ec) throw InputError(what + ": cannot resolve it: " + ec.message());
  c = c.lexically_normal();
  while (!c.has_filename() && c != c.root_path()) c = c.parent_path();
  return c;
}

// True when `inner` is `outer` or lies below it (by path components).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// The longest existing prefix of `p`.
fs::path ExistingPrefix(fs::path p) {
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  return p;
}

// The devices and inodes of `p` (when it exists) and of every folder above it.
std::set<std::pair<std::uint64_t, std::uint64_t>> ChainIds(const fs::path& p) {
  std::set<std::pair<std::uint64_t, std::uint64_t>> ids;
  for (fs::path q = ExistingPrefix(p);; q = q.parent_path()) {
    const Id id = IdOf(q);
    if (id.valid) ids.insert({id.dev, id.ino});
    if (q.empty() || q == q.parent_path()) break;
  }
  return ids;
}

struct InputRef {
  fs::path path;
  Id id;
  bool folder = false, result = false;
  std::string what;
};

std::vector<InputRef> AllInputs(const RunInputs& inputs) {
  std::vector<InputRef> refs;
  std::set<std::string> seen;
  for (const RunInputs::Entry& e : inputs.entries()) {
    if (e.path.empty()) continue;  // its reader names the problem
    InputRef r;
    r.path = Resolve(e.path, e.what + " " + e.path);
    r.id = IdOf(r.path);
    r.folder = e.folder;
    r.result = e.result;
    r.what = (e.folder ? "the folder " : "the file ") + e.path + " (" + e.what + ")";
    if (seen.insert(r.path.string()).second) refs.push_back(r);
  }
  for (const io::LoggedInput& l : io::InputLog()) {
    InputRef r;
    std::error_code ec;
    r.path = fs::weakly_canonical(fs::absolute(l.path, ec), ec).lexically_normal();
    if (ec) continue;
    r.id = {l.device, l.inode, true};
    r.folder = l.folder;
    r.what = (l.folder ? "the input folder " : "the input file ") + l.path + " (read by this run)";
    if (seen.insert(r.path.string()).second) refs.push_back(r);
  }
  return refs;
}

// Rule 1: a name the file system can hold.
void CheckName(const std::string& out) {
  if (out.empty()) throw InputError("--out is empty: give the folder or file to write");
  if (out.size() >= PATH_MAX)
    throw InputError("--out is " + std::to_string(out.size()) + " bytes long, more than a path can be (" +
                     std::to_string(PATH_MAX - 1) + ")");
  for (const fs::path& part : fs::path(out)) {
    const std::string s = part.string();
    if (s.size() > NAME_MAX)
      throw InputError("--out " + out.substr(0, 60) + "...: the name '" + s.substr(0, 40) + "...' is " +
                       std::to_string(s.size()) + " bytes, more than the " + std::to_string(NAME_MAX) +
                       " a file name can be");
  }
}

// Rules 2 and 3: the message of the first conflict with an input or a protected folder, or "".
std::string Conflict(const fs::path& target, bool file_output, const RunInputs& inputs) {
  const std::string out = "--out " + target.string();
  const Id tid = IdOf(target);
  std::error_code ec;
  const bool is_dir = fs::is_directory(target, ec);
  const auto around = ChainIds(target);  // the target and the folders above it
  std::map<std::string, bool> holds_target;  // folder -> the target is it or a folder above it
  auto below_target = [&](const fs::path& dir) {
    if (!tid.valid || !is_dir) return false;
    std::vector<std::string> walked;
    bool found = false;
    for (fs::path p = dir;; p = p.parent_path()) {
      const auto it = holds_target.find(p.string());
      if (it != holds_target.end()) {
        found = it->second;
        break;
      }
      walked.push_back(p.string());
      if (IdOf(p) == tid) {
        found = true;
        break;
      }
      if (p.empty() || p == p.parent_path()) break;
    }
    for (const std::string& w : walked) holds_target[w] = found;
    return found;
  };
  for (const InputRef& in : AllInputs(inputs)) {
    if (target == in.path || (tid.valid && tid == in.id))
      return out + " is " + in.what + ": handeye never writes over its inputs; choose another " +
             (file_output ? "file" : "folder");
    if (IsWithin(in.path, target) || below_target(in.path.parent_path()))
      return out + " contains " + in.what + ": replacing it would delete an input; choose a " +
             (file_output ? "file" : "folder") + " outside the inputs";
    if (in.folder && (IsWithin(target, in.path) || (in.id.valid && around.count({in.id.dev, in.id.ino})))) {
      if (file_output && in.result && !marker::EnclosingOutputFolder(target.string()).empty()) continue;
      return out + " lies inside " + in.what + ": handeye does not write into its inputs; choose a " +
             (file_output ? "file" : "folder") + " outside them";
    }
  }
  if (file_output) return "";
  if (target == target.root_path()) return out + " is the file-system root";
  const char* home = std::getenv("HOME");
  std::vector<std::pair<fs::path, std::string>> kept;
  if (home && *home) kept.push_back({fs::weakly_canonical(home, ec), "your home folder"});
  kept.push_back({fs::current_path(ec), "the working folder"});
  for (const auto& [dir, name] : kept) {
    if (dir.empty()) continue;
    if (IsWithin(dir, target) || below_target(dir))
      return out + " is " + name + " (" + dir.string() + ") or a folder above it: give a new folder for the results";
  }
  return "";
}

// Rule 4 and the rest; throws InputError. Returns the resolved target.
fs::path CheckOutput(const OutputFlags& flags, const RunInputs& inputs, bool file_output) {
  CheckName(flags.out);
  const fs::path target = Resolve(flags.out, "--out " + flags.out);
  const std::string conflict = Conflict(target, file_output, inputs);
  if (!conflict.empty()) throw InputError(conflict);
  const std::string out = "--out " + flags.out;
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) {
    struct stat link {};
    if (::lstat(flags.out.c_str(), &link) == 0 && S_ISLNK(link.st_mode))
      throw InputError(out + " is a symbolic link to " + target.string() + ", which does not exist: give a real " +
                       (file_output ? "file name" : "folder"));
    return target;
  }
  if (file_output) {
    if (S_ISDIR(st.st_mode)) throw InputError(out + " is a folder; give the file to write");
    if (!S_ISREG(st.st_mode))
      throw InputError(out + " is not a regular file (a device, FIFO or socket): handeye never writes there");
    // Another name of the same file may be an input somewhere: a file with hard links is never
    // replaced (the rename would leave the other names with the old content, the user with two).
    if (st.st_nlink > 1)
      throw InputError(out + " has " + std::to_string(st.st_nlink - 1) + " other hard link(s): handeye never replaces such a file; choose another file");
    if (!flags.force && !marker::IsHandeyeFile(target.string()))
      throw InputError(out + " exists and was not written by handeye; pass --force to replace it, or choose another file");
    return target;
  }
  if (!S_ISDIR(st.st_mode)) throw InputError(out + " exists and is not a folder; handeye replaces only folders there");
  // Folders that are never replaced, --force or not: shared ones (sticky bit, like /tmp), mount
  // points, and folders of another user.
  struct stat up {};
  const bool mount = ::stat(target.parent_path().c_str(), &up) == 0 && up.st_dev != st.st_dev;
  if ((st.st_mode & S_ISVTX) || mount || st.st_uid != ::geteuid())
    throw InputError(out + " is " + (st.st_mode & S_ISVTX ? "a shared folder (sticky bit, like /tmp)" : mount ? "a mount point" : "another user's folder") +
                     ": handeye never replaces it; give a new folder for the results");
  const std::string why = marker::WhyNotReplaceable(target.string());
  if (!why.empty() && !flags.force)
    throw InputError(out + ": " + why + ". Pass --force to replace it (everything in it is deleted), or choose another folder");
  return target;
}

void MakeParent(const fs::path& target) {
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw InputError("--out: cannot create the folder " + target.parent_path().string() + ": " + ec.message());
}

}  // namespace

void OutputFlags::Register(CLI::App* sub, const std::string& command_name, const std::string& help, bool required) {
  command = command_name;
  option = sub->add_option("--out", out, help);
  if (required) option->required();
  sub->add_flag("--force", force,
                "Replace --out even when it is not an earlier handeye output (its content is deleted); never an input");
}

bool OutputFlags::given() const { return option != nullptr && option->count() > 0; }

void RunInputs::AddFolder(const std::string& path, const std::string& what) { entries_.push_back({path, what, true, false}); }
void RunInputs::AddFile(const std::string& path, const std::string& what) { entries_.push_back({path, what, false, false}); }
void RunInputs::AddResultFolder(const std::string& path, const std::string& what) {
  entries_.push_back({path, what, true, true});
}

namespace {

// Makes the rename of `path` durable. Best effort: some file systems refuse fsync on a folder.
void SyncParent(const std::string& path) {
  const int fd = ::open(fs::path(path).parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

void CheckFolderOutput(const OutputFlags& flags, const RunInputs& inputs) { CheckOutput(flags, inputs, false); }
void CheckFileOutput(const OutputFlags& flags, const RunInputs& inputs) { CheckOutput(flags, inputs, true); }

OutputFolder::OutputFolder(const OutputFlags& flags, const RunInputs& inputs) : flags_(flags), inputs_(inputs) {
  const fs::path target = CheckOutput(flags_, inputs_, false);
  final_ = target.string();
  MakeParent(target);
  std::string name = target.filename().string();
  if (name.size() > 200) name.resize(200);
  staged_ = (target.parent_path() / ("." + name + ".staged." + std::to_string(::getpid()))).string();
  std::error_code ec;
  fs::remove_all(staged_, ec);
  fs::create_directory(staged_, ec);
  if (ec) throw InputError("--out " + flags_.out + ": cannot create " + staged_ + ": " + ec.message());
  deferred_ = std::make_unique<io::DeferredSync>(staged_);
}

OutputFolder::~OutputFolder() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staged_, ec);
  }
}

void OutputFolder::Commit() {
  marker::WriteMarker(staged_, marker::ListFolder(staged_), flags_.command);
  CheckOutput(flags_, inputs_, false);  // the folder may have changed while the run worked
  try {
    deferred_->Sync();
  } catch (const io::IoError& e) {
    throw InputError("--out " + flags_.out + ": " + e.what());
  }
  const std::string out = "--out " + flags_.out;
  if (::renameat2(AT_FDCWD, staged_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;  // staged_ now holds the earlier content
    SyncParent(final_);
    std::error_code ec;
    fs::remove_all(staged_, ec);
    return;
  }
  const int err = errno;
  std::error_code ec;
  if (err == ENOENT) {
    if (::rename(staged_.c_str(), final_.c_str()) != 0)
      throw InputError(out + ": cannot put the results in place: " + std::strerror(errno));
    committed_ = true;
    SyncParent(final_);
    return;
  }
  if (err != EINVAL && err != ENOSYS && err != ENOTSUP)
    throw InputError(out + ": cannot put the results in place: " + std::strerror(err));
  // No atomic exchange on this file system: two renames, the earlier results put back on failure.
  const std::string old = staged_ + ".old";
  if (::rename(final_.c_str(), old.c_str()) != 0)
    throw InputError(out + ": cannot replace it: " + std::strerror(errno));
  if (::rename(staged_.c_str(), final_.c_str()) != 0) {
    const int e2 = errno;
    (void)::rename(old.c_str(), final_.c_str());
    throw InputError(out + ": cannot write it: " + std::strerror(e2));
  }
  committed_ = true;
  SyncParent(final_);
  fs::remove_all(old, ec);
}

OutputFile::OutputFile(const OutputFlags& flags, const RunInputs& inputs) : flags_(flags), inputs_(inputs) {
  final_ = CheckOutput(flags_, inputs_, true).string();
}

void OutputFile::Write(const std::string& content) {
  if (content.find(kOutputSignature) == std::string::npos)
    throw std::logic_error("output file content without the handeye-output signature");
  CheckOutput(flags_, inputs_, true);
  MakeParent(final_);
  io::WriteFileAtomic(final_, content);
  marker::AddToEnclosingMarker(final_, flags_.command);
}

}  // namespace handeye::cli
