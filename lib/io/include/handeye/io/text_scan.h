// Hand-written scanners for the short texts handeye parses: board sizes ("9x6"), lengths with a
// unit ("26.2mm") and the names of sample files ("pose_fPe_12.yaml", "{id}_{frame}.png"). Each is
// one pass over its input with no recursion, so a 30 000-character flag or a 26 kB line is
// refused at once; std::regex, which recurses once per character matched, overflowed the stack on
// them. Nothing in handeye uses std::regex.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace handeye::io {

// "9x6", " 9 X 6 ": two decimal integers joined by x or X, blanks allowed around each. False for
// anything else, and for a number of more than 18 digits (no overflow).
bool ScanBoardSize(std::string_view text, long* cols, long* rows);

// A decimal number ("0.0262", "-3", ".5", "2e-2") and then, after optional blanks, one of `units`
// (exactly as written) or, when `unit_optional`, nothing; blanks around all of it. False for
// anything else, including NaN, infinity and hexadecimal. *unit gets the unit ("" when none).
bool ScanLength(std::string_view text, std::initializer_list<const char*> units, bool unit_optional, double* value,
                std::string* unit);

// `name` == prefix + digits + suffix (`icase`: prefix and suffix compared ignoring ASCII case).
// *id gets the digits.
bool MatchNumbered(std::string_view name, std::string_view prefix, std::string_view suffix, std::string* id,
                   bool icase = false);

// `name` == <anything> + marker + digits + suffix, the marker taken at its last occurrence that
// fits (a greedy "(.*)marker(\d+)suffix"). *prefix gets <anything>, *id the digits.
bool MatchAfterPrefix(std::string_view name, std::string_view marker, std::string_view suffix, std::string* prefix,
                      std::string* id);

// `name` == prefix + digits + "." + one of `extensions`, all of it compared ignoring ASCII case.
bool MatchNumberedWithExtension(std::string_view name, std::string_view prefix,
                                const std::vector<std::string>& extensions, std::string* id);

// A file-name pattern of dataset.yaml `files:` ("img_{id}.png", "d{id}_{frame}.png"): literal
// text with {id} and {frame} placeholders, each matching one or more digits. Match() returns
// whether `name` matches, with the digits of each placeholder ("" for {frame} when the pattern
// has none). Placeholders next to each other split the digits as a greedy regex would. The
// match is a table over (part, position), without recursion: at most (parts + 1) x (name + 1)
// entries and O(parts x name x digits) steps whatever the pattern, and names longer than
// kMaxNameLength never match (dataset.yaml checks that a pattern has {id} once and {frame} at
// most once; the class does not rely on it).
class NamePattern {
 public:
  static constexpr std::size_t kMaxNameLength = 4096;
  explicit NamePattern(const std::string& pattern);
  bool Match(std::string_view name, std::string* id, std::string* frame) const;

 private:
  struct Part {
    std::string literal;  // empty for a placeholder
    int slot = 0;         // 1: {id}, 2: {frame}
  };
  std::vector<Part> parts_;
};

}  // namespace handeye::io
