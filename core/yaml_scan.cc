#include "core/yaml_scan.h"

#include <cstdint>
#include <map>
#include <utility>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include "core/error.h"

namespace heliadapt {
namespace {

/// Follows the events of one document: a stack of open collections (for the dotted path and
/// the keys seen per mapping) and the expanded size of every anchored node.
class ScanHandler : public YAML::EventHandler {
 public:
  ScanHandler(std::string file, const YamlScanLimits& limits) : file_(std::move(file)), limits_(limits) {}

  void OnDocumentStart(const YAML::Mark& mark) override { document_line_ = Line(mark); }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor, "~", true); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    Leaf(mark, anchor, value, true);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto found = anchors_.find(anchor);
    // yaml-cpp rejects an alias to an unknown anchor before it gets here.
    const std::uint64_t size = found == anchors_.end() ? 1 : found->second.size;
    const bool is_text = found != anchors_.end() && found->second.is_scalar;
    if (ExpectingKey() && !is_text) KeyNotText(mark);
    Value(mark, is_text ? found->second.text : "", size);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor, false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor, true);
  }
  void OnMapEnd() override { Close(); }

  int document_line() const { return document_line_; }

 private:
  struct Frame {
    bool is_map = false;
    bool expecting_key = true;  // maps: the next node is a key
    std::string path;           // dotted path of this collection
    std::string key;            // maps: the key whose value comes next
    std::size_t index = 0;      // sequences: the next element's index
    std::map<std::string, std::pair<int, int>> key_lines;  // key -> (line, column), 1-based
    YAML::anchor_t anchor = YAML::NullAnchor;
    std::uint64_t count_at_start = 0;
  };
  struct Anchored {
    std::uint64_t size = 1;
    bool is_scalar = false;
    std::string text;
  };

  static int Line(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }
  bool ExpectingKey() const { return !stack_.empty() && stack_.back().is_map && stack_.back().expecting_key; }

  std::string ChildPath() const {
    if (stack_.empty()) return "";
    const Frame& top = stack_.back();
    if (top.is_map) return top.path.empty() ? top.key : top.path + "." + top.key;
    return top.path + "[" + std::to_string(top.index) + "]";
  }

  [[noreturn]] void KeyNotText(const YAML::Mark& mark) const {
    throw InputError(file_, Line(mark), stack_.back().path, "a key must be a text value, not a mapping or list");
  }

  void Count(const YAML::Mark& mark, std::uint64_t size) {
    count_ += size;
    if (count_ > limits_.max_values) {
      std::ostringstream problem;
      problem << "the file holds more than " << limits_.max_values
              << " values once its aliases (*name) are expanded; a configuration this large is not supported"
              << " (an alias repeats the whole anchored node, so nested aliases multiply)";
      throw InputError(file_, Line(mark), ChildPath(), problem.str());
    }
  }

  // A scalar, null or alias of `size` values: as a key it is checked for repetition; as a
  // value it completes its parent's entry.
  void Value(const YAML::Mark& mark, const std::string& text, std::uint64_t size) {
    if (ExpectingKey()) {
      Count(mark, size);
      Frame& top = stack_.back();
      const int line = Line(mark);
      const auto [where, inserted] = top.key_lines.emplace(text, std::pair<int, int>(line, mark.column + 1));
      if (!inserted) {
        std::ostringstream problem;
        problem << "duplicate key '" << text << "' ";
        if (where->second.first == line) {
          problem << "twice on line " << line << " (columns " << where->second.second << " and " << mark.column + 1
                  << ")";
        } else {
          problem << "at lines " << where->second.first << " and " << line;
        }
        problem << ": YAML keeps only one of them; give each key once";
        throw InputError(file_, line, top.path.empty() ? text : top.path + "." + text, problem.str());
      }
      top.key = text;
      top.expecting_key = false;
      return;
    }
    Count(mark, size);
    Completed();
  }

  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& text, bool is_scalar) {
    if (anchor != YAML::NullAnchor) anchors_[anchor] = Anchored{1, is_scalar, text};
    Value(mark, text, 1);
  }

  void Open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    if (ExpectingKey()) KeyNotText(mark);
    if (static_cast<int>(stack_.size()) >= limits_.max_depth) {
      throw InputError(file_, Line(mark), ChildPath(),
                       "nested more than " + std::to_string(limits_.max_depth) + " levels deep");
    }
    Count(mark, 1);
    Frame frame;
    frame.is_map = is_map;
    frame.path = ChildPath();
    frame.anchor = anchor;
    frame.count_at_start = count_ - 1;
    stack_.push_back(std::move(frame));
  }

  void Close() {
    const Frame frame = std::move(stack_.back());
    stack_.pop_back();
    if (frame.anchor != YAML::NullAnchor) anchors_[frame.anchor] = Anchored{count_ - frame.count_at_start, false, ""};
    Completed();
  }

  // The current entry of the innermost collection is complete.
  void Completed() {
    if (stack_.empty()) return;
    Frame& top = stack_.back();
    if (top.is_map) {
      top.expecting_key = true;
    } else {
      ++top.index;
    }
  }

  std::string file_;
  YamlScanLimits limits_;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, Anchored> anchors_;
  std::uint64_t count_ = 0;
  int document_line_ = 0;
};

}  // namespace

void ScanYaml(const std::string& text, const std::string& file_label, const YamlScanLimits& limits) {
  std::istringstream stream(text);
  try {
    YAML::Parser parser(stream);
    ScanHandler first(file_label, limits);
    parser.HandleNextDocument(first);
    ScanHandler second(file_label, limits);
    if (parser.HandleNextDocument(second)) {
      throw InputError(file_label, second.document_line(), "",
                       "a second YAML document starts here ('---'): a configuration is one document; "
                       "remove the '---' line or merge the documents");
    }
  } catch (const YAML::Exception& error) {
    throw InputError(file_label, error.mark.is_null() ? 0 : error.mark.line + 1, "",
                     "YAML syntax error: " + error.msg);
  }
}

}  // namespace heliadapt
