#include "handeye/io/text_scan.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace handeye::io {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
char Lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

void SkipBlanks(std::string_view text, std::size_t* i) {
  while (*i < text.size() && IsBlank(text[*i])) ++*i;
}

// Digits at *i (at most `max_digits`); false when there are none or too many.
bool ScanDigits(std::string_view text, std::size_t* i, std::size_t max_digits, long* value) {
  const std::size_t start = *i;
  long v = 0;
  while (*i < text.size() && IsDigit(text[*i])) {
    if (*i - start >= max_digits) return false;
    v = 10 * v + (text[*i] - '0');
    ++*i;
  }
  *value = v;
  return *i > start;
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (Lower(a[k]) != Lower(b[k])) return false;
  return true;
}

bool AllDigits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!IsDigit(c)) return false;
  return true;
}

}  // namespace

bool ScanBoardSize(std::string_view text, long* cols, long* rows) {
  std::size_t i = 0;
  SkipBlanks(text, &i);
  if (!ScanDigits(text, &i, 18, cols)) return false;
  SkipBlanks(text, &i);
  if (i >= text.size() || (text[i] != 'x' && text[i] != 'X')) return false;
  ++i;
  SkipBlanks(text, &i);
  if (!ScanDigits(text, &i, 18, rows)) return false;
  SkipBlanks(text, &i);
  return i == text.size();
}

bool ScanLength(std::string_view text, std::initializer_list<const char*> units, bool unit_optional, double* value,
                std::string* unit) {
  std::size_t i = 0;
  SkipBlanks(text, &i);
  // The number: sign, digits, one point, digits, then an exponent; validated by strtod below.
  const std::size_t start = i;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  std::size_t digits = 0;
  while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  }
  if (digits == 0 || digits > 40) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < text.size() && (text[j] == '-' || text[j] == '+')) ++j;
    const std::size_t exp_start = j;
    while (j < text.size() && IsDigit(text[j]) && j - exp_start < 6) ++j;
    if (j > exp_start) i = j;  // otherwise the 'e' starts the unit (none of ours does)
  }
  const std::string number(text.substr(start, i - start));
  char* end = nullptr;
  const double v = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size() || !std::isfinite(v)) return false;
  SkipBlanks(text, &i);
  const std::size_t unit_start = i;
  while (i < text.size() && !IsBlank(text[i])) ++i;
  const std::string_view written = text.substr(unit_start, i - unit_start);
  SkipBlanks(text, &i);
  if (i != text.size()) return false;
  bool known = written.empty() && unit_optional;
  for (const char* u : units) known = known || written == u;
  if (!known) return false;
  *value = v;
  if (unit) *unit = std::string(written);
  return true;
}

bool MatchNumbered(std::string_view name, std::string_view prefix, std::string_view suffix, std::string* id,
                   bool icase) {
  if (name.size() < prefix.size() + suffix.size() + 1) return false;
  const std::string_view head = name.substr(0, prefix.size());
  const std::string_view tail = name.substr(name.size() - suffix.size());
  if (icase ? !EqualsIgnoringCase(head, prefix) || !EqualsIgnoringCase(tail, suffix) : head != prefix || tail != suffix)
    return false;
  const std::string_view digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (!AllDigits(digits)) return false;
  if (id) *id = std::string(digits);
  return true;
}

bool MatchNumberedWithExtension(std::string_view name, std::string_view prefix,
                                const std::vector<std::string>& extensions, std::string* id) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string_view::npos) return false;
  const std::string_view ext = name.substr(dot + 1);
  bool known = false;
  for (const std::string& e : extensions) known = known || EqualsIgnoringCase(ext, e);
  return known && MatchNumbered(name.substr(0, dot), prefix, "", id, /*icase=*/true);
}

bool MatchAfterPrefix(std::string_view name, std::string_view marker, std::string_view suffix, std::string* prefix,
                      std::string* id) {
  for (std::size_t at = name.rfind(marker); at != std::string_view::npos; at = at == 0 ? std::string_view::npos : name.rfind(marker, at - 1)) {
    if (MatchNumbered(name.substr(at), marker, suffix, id)) {
      if (prefix) *prefix = std::string(name.substr(0, at));
      return true;
    }
  }
  return false;
}

NamePattern::NamePattern(const std::string& pattern) {
  for (std::size_t i = 0; i < pattern.size();) {
    if (pattern.compare(i, 4, "{id}") == 0) {
      parts_.push_back({"", 1});
      i += 4;
    } else if (pattern.compare(i, 7, "{frame}") == 0) {
      parts_.push_back({"", 2});
      i += 7;
    } else {
      if (parts_.empty() || parts_.back().slot != 0) parts_.push_back({"", 0});
      parts_.back().literal += pattern[i++];
    }
  }
}

bool NamePattern::Match(std::string_view name, std::string* id, std::string* frame) const {
  id->clear();
  frame->clear();
  const std::size_t parts = parts_.size(), len = name.size();
  // Every part takes at least one character: more parts than characters cannot match.
  if (len > kMaxNameLength || parts > len) return false;
  std::vector<std::size_t> digits(len + 1, 0);  // digits[p]: the run of digits starting at p
  for (std::size_t p = len; p-- > 0;) digits[p] = IsDigit(name[p]) ? digits[p + 1] + 1 : 0;
  // ok[k * (len + 1) + p]: parts k.. match name[p..].
  std::vector<char> ok((parts + 1) * (len + 1), 0);
  auto at = [&](std::size_t k, std::size_t p) -> char& { return ok[k * (len + 1) + p]; };
  at(parts, len) = 1;
  std::vector<std::size_t> next(len + 2);  // next[q]: the first q' >= q where parts k + 1.. match
  for (std::size_t k = parts; k-- > 0;) {
    const Part& part = parts_[k];
    next[len + 1] = len + 1;
    for (std::size_t q = len + 1; q-- > 0;) next[q] = at(k + 1, q) ? q : next[q + 1];
    for (std::size_t p = 0; p <= len; ++p) {
      if (part.slot == 0) {
        const std::size_t n = part.literal.size();
        at(k, p) = p + n <= len && name.compare(p, n, part.literal) == 0 && at(k + 1, p + n);
      } else {
        at(k, p) = p < len && next[p + 1] <= p + digits[p];
      }
    }
  }
  if (!at(0, 0)) return false;
  // Each placeholder takes the longest run of digits that lets the rest match.
  std::size_t p = 0;
  for (std::size_t k = 0; k < parts; ++k) {
    const Part& part = parts_[k];
    if (part.slot == 0) {
      p += part.literal.size();
      continue;
    }
    std::size_t n = digits[p];
    while (!at(k + 1, p + n)) --n;
    std::string& value = *(part.slot == 1 ? id : frame);
    if (value.empty()) value = std::string(name.substr(p, n));  // a repeated placeholder: the first
    p += n;
  }
  return true;
}

}  // namespace handeye::io
