// What YAML itself lets slip: yaml-cpp keeps the first of two equal keys in a map and drops the
// second without a word, and reads only the first document of a file ("---" starts another).
// Either would silently ignore part of a file the user wrote, so every YAML file handeye reads is
// checked for both.
//
// How to use it: YAML readers in lib/io parse through internal::LoadYamlFile or
// internal::ParseYamlText (src/io_util.h), which read through the input gate (input_file.h) and
// call CheckYamlText; nothing else is needed. A reader elsewhere that parses YAML text itself
// calls CheckYamlText(text, path) after its parser accepted the text.
#pragma once

#include <string>

namespace handeye::io {

// IoError naming `path` (and `sample_id`) for the first duplicate key of any map (its line, the
// line of the first one, and the map it is in) or for a second document (its line). The check
// runs on the event stream, so aliases are not expanded: linear in the text. A syntax error is
// reported as "malformed YAML at line L, column C", as the readers do.
void CheckYamlText(const std::string& text, const std::string& path, const std::string& sample_id = "");

}  // namespace handeye::io
