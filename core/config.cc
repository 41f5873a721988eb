#include "core/config.h"

#include "core/suggest.h"
#include "core/input_file.h"
#include "core/yaml_scan.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace heliadapt {

struct ConfigNode::State {
  std::string file;
  std::filesystem::path directory;
  YAML::Node root;
  nlohmann::json resolved;
  // Map path -> keys a reader asked for (whether present or not).
  std::map<std::string, std::set<std::string>> expected_keys;
};

namespace {

nlohmann::json ToJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json object = nlohmann::json::object();
      for (const auto& entry : node) object[entry.first.Scalar()] = ToJson(entry.second);
      return object;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json array = nlohmann::json::array();
      for (const auto& element : node) array.push_back(ToJson(element));
      return array;
    }
    case YAML::NodeType::Scalar: {
      const std::string& text = node.Scalar();
      if (node.Tag() == "!") return text;  // quoted: always a string
      bool flag;
      if (YAML::convert<bool>::decode(node, flag) && text != "0" && text != "1") return flag;
      long long integer;
      if (YAML::convert<long long>::decode(node, integer)) return integer;
      double number;
      if (YAML::convert<double>::decode(node, number) && std::isfinite(number)) return number;
      return text;
    }
    default:
      return nullptr;
  }
}

std::string JoinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<State> state, YAML::Node node, std::string path,
                       nlohmann::json::json_pointer pointer)
    : state_(std::move(state)), node_(std::move(node)), path_(std::move(path)),
      pointer_(std::move(pointer)) {}

ConfigNode ConfigNode::Parse(const std::string& text, const std::string& file_label) {
  if (text.size() > kMaxConfigBytes) {
    throw InputError(file_label, 0, "", "is " + std::to_string(text.size()) +
                                            " bytes: a configuration file is limited to 4 MiB");
  }
  // Duplicate keys, further documents and alias expansion are checked on the event stream
  // first: the Node API below hides the first two and expands aliases without a bound.
  ScanYaml(text, file_label);
  auto state = std::make_shared<State>();
  state->file = file_label;
  state->directory = std::filesystem::path(file_label).parent_path();
  try {
    state->root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(file_label, error.mark.is_null() ? 0 : error.mark.line + 1, "",
                     "YAML syntax error: " + error.msg);
  }
  if (!state->root.IsMap()) {
    throw InputError(file_label, 1, "", "expected a YAML mapping of keys to values at the top level");
  }
  state->resolved = ToJson(state->root);
  return ConfigNode(state, state->root, "", nlohmann::json::json_pointer());
}

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& path) {
  return Parse(ReadInputFile(path, "configuration file"), path.string());
}

const std::string& ConfigNode::file() const { return state_->file; }
std::filesystem::path ConfigNode::directory() const { return state_->directory; }
int ConfigNode::line() const { return node_.Mark().is_null() ? 0 : node_.Mark().line + 1; }
const nlohmann::json& ConfigNode::Resolved() const { return state_->resolved; }

InputError ConfigNode::Error(const std::string& key, const std::string& problem) const {
  int line_number = line();
  if (!key.empty() && node_.IsMap()) {
    for (const auto& entry : node_) {
      if (entry.first.Scalar() == key) {
        line_number = entry.first.Mark().line + 1;
        break;
      }
    }
  }
  return InputError(state_->file, line_number, key.empty() ? path_ : JoinPath(path_, key), problem);
}

void ConfigNode::MarkUsed(const std::string& key) const { state_->expected_keys[path_].insert(key); }

bool ConfigNode::Has(const std::string& key) const {
  MarkUsed(key);
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (node_.IsMap()) {
    for (const auto& entry : node_) keys.push_back(entry.first.Scalar());
  }
  return keys;
}

ConfigNode ConfigNode::ChildUnchecked(const std::string& key) const {
  return ConfigNode(state_, node_[key], JoinPath(path_, key), pointer_ / key);
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  if (!node_.IsMap()) throw Error("", "expected a mapping with key '" + key + "'");
  if (!Has(key)) {
    std::string problem = "missing required key '" + key + "'";
    const std::set<std::string>& known = state_->expected_keys[path_];
    for (const auto& entry : node_) {
      const std::string present = entry.first.Scalar();
      // A present key that some reader already asked for is not a misspelling of this one.
      if (known.count(present) == 0 && EditDistance(present, key) <= 2) {
        problem += " (found '" + present + "' at line " + std::to_string(entry.first.Mark().line + 1) +
                   ": misspelt?)";
        throw InputError(state_->file, entry.first.Mark().line + 1, JoinPath(path_, present), problem);
      }
    }
    throw Error("", problem);
  }
  return ChildUnchecked(key);
}

std::optional<ConfigNode> ConfigNode::OptionalChild(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return ChildUnchecked(key);
}

std::vector<ConfigNode> ConfigNode::Elements() const {
  if (!node_.IsSequence()) throw Error("", "expected a list");
  std::vector<ConfigNode> elements;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    elements.push_back(ConfigNode(state_, node_[i], path_ + "[" + std::to_string(i) + "]",
                                  pointer_ / i));
  }
  return elements;
}

void ConfigNode::RecordDefault(const std::string& key, nlohmann::json value) const {
  if (state_->resolved.contains(pointer_) && state_->resolved[pointer_].is_object()) {
    state_->resolved[pointer_][key] = std::move(value);
  }
}

template <>
double ConfigNode::As<double>() const {
  double value;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, value)) {
    throw Error("", "expected a number, found '" + (node_.IsScalar() ? node_.Scalar() : "a non-scalar") + "'");
  }
  if (!std::isfinite(value)) throw Error("", "expected a finite number");
  return value;
}

template <>
int ConfigNode::As<int>() const {
  int value;
  if (!node_.IsScalar() || !YAML::convert<int>::decode(node_, value)) {
    throw Error("", "expected an integer, found '" + (node_.IsScalar() ? node_.Scalar() : "a non-scalar") + "'");
  }
  return value;
}

template <>
bool ConfigNode::As<bool>() const {
  bool value;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) {
    throw Error("", "expected true or false");
  }
  return value;
}

template <>
std::string ConfigNode::As<std::string>() const {
  if (!node_.IsScalar()) throw Error("", "expected a text value");
  return node_.Scalar();
}

template <>
std::vector<double> ConfigNode::As<std::vector<double>>() const {
  std::vector<double> values;
  for (const ConfigNode& element : Elements()) values.push_back(element.As<double>());
  return values;
}

template <>
std::vector<std::string> ConfigNode::As<std::vector<std::string>>() const {
  std::vector<std::string> values;
  for (const ConfigNode& element : Elements()) values.push_back(element.As<std::string>());
  return values;
}

namespace {
std::string FormatNumber(double value) {
  std::ostringstream stream;
  stream << value;
  return stream.str();
}
}  // namespace

double ConfigNode::GetInRange(const std::string& key, double lo, double hi,
                              const std::string& expected) const {
  const double value = Get<double>(key);
  if (!(value >= lo && value <= hi)) {
    throw Error(key, "value " + FormatNumber(value) + " is out of range: expected " + expected);
  }
  return value;
}

double ConfigNode::GetInRange(const std::string& key, double default_value, double lo, double hi,
                              const std::string& expected) const {
  if (!Has(key)) {
    RecordDefault(key, default_value);
    return default_value;
  }
  return GetInRange(key, lo, hi, expected);
}

std::string ConfigNode::GetChoice(const std::string& key,
                                  const std::vector<std::string>& choices) const {
  const std::string value = Get<std::string>(key);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::string list;
    for (const auto& choice : choices) list += (list.empty() ? "" : ", ") + choice;
    throw Error(key, "unknown value '" + value + "': expected one of " + list);
  }
  return value;
}

std::string ConfigNode::GetChoice(const std::string& key, const std::vector<std::string>& choices,
                                  const std::string& default_value) const {
  if (!Has(key)) {
    RecordDefault(key, default_value);
    return default_value;
  }
  return GetChoice(key, choices);
}

std::filesystem::path ConfigNode::GetPath(const std::string& key) const {
  std::filesystem::path path = Get<std::string>(key);
  if (path.is_relative()) path = directory() / path;
  return path.lexically_normal();
}

namespace {
void CheckNode(const YAML::Node& node, const std::string& path, const std::string& file,
               const std::map<std::string, std::set<std::string>>& expected) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckNode(node[i], path + "[" + std::to_string(i) + "]", file, expected);
    }
    return;
  }
  if (!node.IsMap()) return;
  const auto found = expected.find(path);
  // A map nobody opened was never read: its parent key is reported (or it is the root).
  const std::set<std::string> none;
  const std::set<std::string>& known = found == expected.end() ? none : found->second;
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    if (known.count(key) == 0) {
      std::string problem = "unknown key '" + key + "'";
      std::string best;
      std::size_t best_distance = 3;
      for (const auto& candidate : known) {
        const std::size_t distance = EditDistance(key, candidate);
        if (distance < best_distance) best_distance = distance, best = candidate;
      }
      if (!best.empty()) problem += " (did you mean '" + best + "'?)";
      if (!known.empty()) {
        std::string list;
        for (const auto& candidate : known) list += (list.empty() ? "" : ", ") + candidate;
        problem += "; expected keys here: " + list;
      }
      throw InputError(file, entry.first.Mark().line + 1, JoinPath(path, key), problem);
    }
    CheckNode(entry.second, JoinPath(path, key), file, expected);
  }
}
}  // namespace

void ConfigNode::CheckAllKeysUsed() const {
  CheckNode(state_->root, "", state_->file, state_->expected_keys);
}

}  // namespace heliadapt
