#include "output_marker.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <sstream>
#include <vector>

#include "commands.h"
#include "handeye/io/file_util.h"
#include "output.h"

namespace handeye::cli::marker {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kMaxMarkerBytes = 16u << 20;
constexpr const char* kFirstLine = "handeye-output 1";

// Reads at most `limit` bytes of a regular file (never blocks on a FIFO); nullopt otherwise.
std::optional<std::string> ReadBounded(const std::string& path, std::uint64_t limit, bool whole) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || (whole && static_cast<std::uint64_t>(st.st_size) > limit)) {
    ::close(fd);
    return std::nullopt;
  }
  std::string text(static_cast<std::size_t>(std::min<std::uint64_t>(static_cast<std::uint64_t>(st.st_size), limit)), '\0');
  std::size_t used = 0;
  while (used < text.size()) {
    const ssize_t n = ::read(fd, &text[used], text.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(used);
  return text;
}

// A path in the marker: one line, so '%' and newlines are escaped.
std::string Escape(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '%') out += "%25";
    else if (c == '\n') out += "%0A";
    else if (c == '\r') out += "%0D";
    else out += c;
  }
  return out;
}

std::string Unescape(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size()) {
      const std::string code = text.substr(i + 1, 2);
      if (code == "25") { out += '%'; i += 2; continue; }
      if (code == "0A") { out += '\n'; i += 2; continue; }
      if (code == "0D") { out += '\r'; i += 2; continue; }
    }
    out += text[i];
  }
  return out;
}

std::string Hex(std::uint64_t v) {
  std::ostringstream os;
  os << std::hex << v;
  return os.str();
}

}  // namespace

std::optional<FileEntry> Fingerprint(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return std::nullopt;
  }
  FileEntry e;
  e.checksum = 14695981039346656037ull;
  std::vector<unsigned char> buffer(1 << 16);
  while (true) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) break;
    for (ssize_t i = 0; i < n; ++i) {
      e.checksum ^= buffer[static_cast<std::size_t>(i)];
      e.checksum *= 1099511628211ull;
    }
    e.size += static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  return e;
}

Listing ListFolder(const std::string& dir) {
  Listing listing;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    const std::string rel = fs::relative(it->path(), dir, ec).generic_string();
    if (rel == kOutputMarkerFile) continue;
    if (const auto f = Fingerprint(it->path().string())) listing[rel] = *f;
  }
  return listing;
}

std::optional<Listing> ReadMarker(const std::string& dir) {
  const auto text = ReadBounded((fs::path(dir) / kOutputMarkerFile).string(), kMaxMarkerBytes, true);
  if (!text) return std::nullopt;
  std::istringstream in(*text);
  std::string line;
  if (!std::getline(in, line) || line != kFirstLine) return std::nullopt;
  Listing listing;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string size, sum;
    if (!(ls >> size >> sum)) return std::nullopt;
    std::string rest;
    std::getline(ls, rest);
    if (rest.size() < 2 || rest[0] != ' ') return std::nullopt;
    FileEntry e;
    try {
      std::size_t used = 0;
      e.size = std::stoull(size, &used);
      if (used != size.size()) return std::nullopt;
      e.checksum = std::stoull(sum, &used, 16);
      if (used != sum.size()) return std::nullopt;
    } catch (const std::exception&) {
      return std::nullopt;
    }
    listing[Unescape(rest.substr(1))] = e;
  }
  return listing;
}

void WriteMarker(const std::string& dir, const Listing& listing, const std::string& command) {
  std::ostringstream os;
  os << kFirstLine << "\n"
     << "# Written by handeye " << command << " (handeye " << Version() << "). handeye replaces this folder whole\n"
     << "# when it is given as --out again, as long as it holds only the files listed here, unchanged;\n"
     << "# a file added or changed since makes it ask for --force. Lines: size, FNV-1a checksum, path.\n";
  for (const auto& [path, e] : listing) os << e.size << " " << Hex(e.checksum) << " " << Escape(path) << "\n";
  io::WriteFileAtomic((fs::path(dir) / kOutputMarkerFile).string(), os.str());
}

std::string WhyNotReplaceable(const std::string& dir) {
  std::error_code ec;
  if (fs::is_empty(dir, ec) && !ec) return "";
  const std::optional<Listing> listed = ReadMarker(dir);
  if (!listed) {
    const bool has_marker = fs::exists(fs::symlink_status(fs::path(dir) / kOutputMarkerFile, ec));
    return has_marker ? std::string("it is not empty and its ") + kOutputMarkerFile + " is not a handeye marker"
                      : std::string("it is not empty and not a handeye output (no ") + kOutputMarkerFile + " file)";
  }
  std::vector<std::string> foreign;
  std::size_t count = 0;
  auto add = [&](const std::string& what) {
    if (++count <= 5) foreign.push_back(what);
  };
  for (fs::recursive_directory_iterator it(dir, ec), end; it != end; it.increment(ec)) {
    if (ec) {
      add("a part it cannot list (" + ec.message() + ")");
      break;
    }
    const std::string rel = fs::relative(it->path(), dir, ec).generic_string();
    const fs::file_status s = it->symlink_status(ec);
    if (fs::is_directory(s)) continue;
    if (rel == kOutputMarkerFile) continue;
    if (!fs::is_regular_file(s)) {
      add(rel + " (not a file handeye writes)");
      continue;
    }
    const auto entry = listed->find(rel);
    if (entry == listed->end()) {
      add(rel + " (not written by handeye)");
      continue;
    }
    const auto now = Fingerprint(it->path().string());
    if (!now || now->size != entry->second.size || now->checksum != entry->second.checksum)
      add(rel + " (changed since handeye wrote it)");
  }
  if (count == 0) return "";
  std::string list;
  for (const std::string& f : foreign) list += (list.empty() ? "" : ", ") + f;
  if (count > foreign.size()) list += " and " + std::to_string(count - foreign.size()) + " more";
  return "it is a handeye output but holds " + list;
}

bool IsHandeyeFile(const std::string& path) {
  const auto text = ReadBounded(path, 1u << 20, false);
  return text && text->find(kOutputSignature) != std::string::npos;
}

std::string EnclosingOutputFolder(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  for (int up = 0; up < 4 && !dir.empty(); ++up) {
    std::error_code ec;
    if (fs::is_regular_file(dir / kOutputMarkerFile, ec) && ReadMarker(dir.string())) return dir.string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return "";
}

void AddToEnclosingMarker(const std::string& file, const std::string& command) {
  const std::string dir = EnclosingOutputFolder(file);
  if (dir.empty()) return;
  std::optional<Listing> listing = ReadMarker(dir);
  const auto f = Fingerprint(file);
  if (!listing || !f) return;
  std::error_code ec;
  (*listing)[fs::relative(file, dir, ec).generic_string()] = *f;
  // The folder keeps the name of the command that made it.
  std::string maker = command;
  if (const auto text = ReadBounded((fs::path(dir) / kOutputMarkerFile).string(), kMaxMarkerBytes, true)) {
    const std::string lead = "# Written by handeye ";
    const std::size_t at = text->find(lead);
    if (at != std::string::npos) {
      const std::size_t end = text->find(" (", at + lead.size());
      if (end != std::string::npos && end - at - lead.size() < 64) maker = text->substr(at + lead.size(), end - at - lead.size());
    }
  }
  WriteMarker(dir, *listing, maker);
}

}  // namespace handeye::cli::marker
