#include "lookalike.h"

#include <cctype>
#include <filesystem>

#include "handeye/io/text_scan.h"

namespace handeye::io::internal {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool Has(const std::string& lower, const char* word) { return lower.find(word) != std::string::npos; }

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// A name that a user meant as a sample file: it names a pose, image, point or depth file, or has
// the extension of an image.
bool LooksLikeSampleFile(const std::string& name) {
  const std::string l = Lower(name);
  if (l.empty() || l[0] == '.') return false;  // hidden: .handeye-output, editor files
  for (const char* ext : {".png", ".jpg", ".jpeg", ".bmp", ".pgm", ".ppm", ".tif", ".tiff"})
    if (EndsWith(l, ext)) return true;
  for (const char* word : {"pose_", "pose-", "image", "points_", "depth", "undistort"})
    if (Has(l, word)) return true;
  return false;
}

// The name as shown in the note: quoted when it has blanks or bytes outside printable ASCII.
std::string Shown(const std::string& name) {
  bool plain = true;
  for (unsigned char c : name) plain = plain && c > 0x20 && c < 0x7F;
  return plain ? name : "'" + name + "'";
}

// A hint for the usual slips.
std::string Why(const std::string& name) {
  const std::string l = Lower(name);
  if (EndsWith(l, ".yml")) return " (.yml: the layout reads .yaml)";
  for (const char* tail : {".bak", "~", ".orig", ".old", ".tmp", ".swp"})
    if (EndsWith(l, tail)) return " (a backup copy?)";
  for (unsigned char c : name)
    if (c >= 0x80) return " (the id must be ASCII digits 0-9)";
  for (std::size_t i = 0; i + 1 < name.size(); ++i)
    if (name[i] == '_' && (name[i + 1] == '-' || name[i + 1] == '+' || name[i + 1] == ' ')) return " (the id must be digits only)";
  for (char c : name)
    if (c == ' ' || c == '\t') return " (blanks in the name)";
  return "";
}

}  // namespace

std::string LookAlikeNote(const std::string& dir, const std::vector<std::string>& files, const std::set<std::string>& read,
                          const std::string& expected) {
  std::vector<std::string> found;
  for (const std::string& f : files) {
    if (read.count(f) || !LooksLikeSampleFile(f)) continue;
    std::error_code ec;
    if (std::filesystem::is_directory(std::filesystem::path(dir) / f, ec)) continue;
    found.push_back(Shown(f) + Why(f));
  }
  if (found.empty()) return "";
  std::string list;
  for (std::size_t k = 0; k < found.size() && k < 10; ++k) list += (k ? ", " : "") + found[k];
  if (found.size() > 10) list += " and " + std::to_string(found.size() - 10) + " more";
  return std::to_string(found.size()) + " file" + (found.size() == 1 ? " looks" : "s look") +
         " like sample files but " + (found.size() == 1 ? "is" : "are") + " not read (the layout reads " + expected +
         "): " + list;
}

void AddLookAlikeNote(const std::string& dir, const std::vector<std::string>& files, std::set<std::string> read,
                      const std::string& expected, const Manifest& manifest, const std::string& camera_path,
                      std::vector<std::string>* notes) {
  for (const char* f : {"dataset.yaml", "truth.yaml", "intrinsics.yaml", "chessboard-data.txt", "squaresize.txt", "RobotPosesVec.txt"})
    read.insert(f);
  if (!camera_path.empty()) read.insert(std::filesystem::path(camera_path).filename().string());
  for (const std::string& pattern : {manifest.image_pattern, manifest.depth_pattern}) {
    if (pattern.empty() || pattern.find('/') != std::string::npos) continue;
    const NamePattern p(pattern);
    std::string id, frame;
    for (const std::string& f : files)
      if (p.Match(f, &id, &frame)) read.insert(f);
  }
  const std::string note = LookAlikeNote(dir, files, read, expected);
  if (!note.empty()) notes->push_back(note);
}

}  // namespace handeye::io::internal
