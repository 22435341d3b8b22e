#include "handeye/io/yaml_checks.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <map>
#include <sstream>
#include <vector>

#include "handeye/io/error.h"

namespace handeye::io {
namespace {

// Follows the event stream with a stack of open maps and lists; in a map, items alternate
// between key and value, and every scalar key is remembered with its line.
class DuplicateKeyFinder : public YAML::EventHandler {
 public:
  std::string problem;  // the first one found, empty when none

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ == 2 && problem.empty())
      problem = "a second YAML document starts at line " + std::to_string(mark.line + 1) +
                " ('---'): only the first would be read; keep one document per file";
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    static const std::string kNull = "\x01null";  // one key however null is spelt (~, null, empty)
    Item(mark, &kNull, "~ (null)");
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Item(mark, nullptr, ""); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    Item(mark, &value, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Open(mark, false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Open(mark, true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Frame {
    bool map = false;
    bool expecting_key = true;
    std::string name;                 // "'target'", "the top level", "'data' item 2"
    std::string last_key;             // the key whose value comes next
    int items = 0;                    // list items seen
    std::map<std::string, int> keys;  // key -> 1-based line
  };

  void Item(const YAML::Mark& mark, const std::string* key, const std::string& shown) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (!f.map) {
      ++f.items;
      return;
    }
    if (f.expecting_key) {
      f.last_key = key ? shown : "";
      if (key) {
        const auto [it, inserted] = f.keys.emplace(*key, mark.line + 1);
        if (!inserted && problem.empty()) {
          std::ostringstream os;
          os << "duplicate key '" << shown << "' at line " << mark.line + 1 << " in " << f.name
             << " (first at line " << it->second << "): YAML keeps one and drops the other silently; give each key once";
          problem = os.str();
        }
      }
    }
    f.expecting_key = !f.expecting_key;
  }

  void Open(const YAML::Mark& mark, bool map) {
    std::string name = "the top level";
    if (!stack_.empty()) {
      const Frame& p = stack_.back();
      if (p.map && !p.expecting_key && !p.last_key.empty()) name = "'" + p.last_key + "'";
      else if (!p.map) name = (p.name == "the top level" ? std::string("the list") : p.name) + " item " + std::to_string(p.items + 1);
      else name = "a key of " + p.name;
    }
    Item(mark, nullptr, "");
    Frame f;
    f.map = map;
    f.name = name;
    stack_.push_back(std::move(f));
  }

  void Close() {
    if (!stack_.empty()) stack_.pop_back();
  }

  std::vector<Frame> stack_;
  int documents_ = 0;
};

}  // namespace

void CheckYamlText(const std::string& text, const std::string& path, const std::string& sample_id) {
  std::istringstream in(text);
  DuplicateKeyFinder finder;
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(finder) && finder.problem.empty()) {
    }
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << "malformed YAML at line " << e.mark.line + 1 << ", column " << e.mark.column + 1 << ": " << e.msg;
    throw IoError(path, sample_id, os.str());
  }
  if (!finder.problem.empty()) throw IoError(path, sample_id, finder.problem);
}

}  // namespace handeye::io
