#include "core/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/input_error.h"

namespace cogrec {
namespace {

std::string JoinKeys(const std::set<std::string>& keys) {
  std::string out;
  for (const auto& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

}  // namespace

std::string YamlOneLine(const YAML::Node& node) {
  YAML::Emitter emitter;
  emitter.SetMapFormat(YAML::Flow);
  emitter.SetSeqFormat(YAML::Flow);
  emitter << node;
  std::string text = emitter.c_str();
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  return text.empty() ? "nothing" : text;
}

YamlReader YamlReader::LoadFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path + ": cannot read: no such file");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path + ": must be a YAML mapping at the top level");
  return YamlReader(root, path, "");
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string key_path)
    : node_(std::move(node)), file_(std::move(file)), key_path_(std::move(key_path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(Where() + ": must be a mapping, got " + YamlOneLine(node_));
  }
  // yaml-cpp keeps one of a repeated key's values without a word: a second `kinect:` block would
  // be ignored.
  if (node_ && node_.IsMap()) {
    std::map<std::string, int> lines;
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      const int line = entry.first.Mark().line + 1;
      if (const auto [first, inserted] = lines.emplace(key, line); !inserted) {
        Fail(key, "given twice (lines " + std::to_string(first->second) + " and " +
                      std::to_string(line) + ")");
      }
    }
  }
}

std::string YamlReader::Where(const std::string& key) const {
  std::string path = key_path_;
  if (!key.empty()) path += (path.empty() ? "" : ".") + key;
  return file_ + ": " + (path.empty() ? "(top level)" : path);
}

void YamlReader::Fail(const std::string& key, const std::string& rule) const {
  throw InputError(Where(key) + ": " + rule);
}

bool YamlReader::Has(const std::string& key) const {
  known_keys_.insert(key);
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node YamlReader::Get(const std::string& key) const {
  known_keys_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node value = node_[key];
  // `key: ~` reads as absent; a default-constructed YAML::Node would count as present.
  if (value && value.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return value;
}

YAML::Node YamlReader::Require(const std::string& key) const {
  YAML::Node value = Get(key);
  if (!value) Fail(key, "is required but missing");
  return value;
}

double YamlReader::ToNumber(const YAML::Node& value, const std::string& key) const {
  if (!value.IsScalar()) Fail(key, "must be a number, got " + YamlOneLine(value));
  double number = 0.0;
  if (!YAML::convert<double>::decode(value, number) || !std::isfinite(number)) {
    Fail(key, "must be a number, got " + YamlOneLine(value));
  }
  return number;
}

double YamlReader::Number(const std::string& key) const { return ToNumber(Require(key), key); }

double YamlReader::Number(const std::string& key, double fallback) const {
  YAML::Node value = Get(key);
  return value ? ToNumber(value, key) : fallback;
}

double YamlReader::PositiveNumber(const std::string& key) const {
  const double number = Number(key);
  if (!(number > 0.0)) Fail(key, "must be a positive number, got " + YamlOneLine(Get(key)));
  return number;
}

double YamlReader::PositiveNumber(const std::string& key, double fallback) const {
  if (!Has(key)) return fallback;
  return PositiveNumber(key);
}

double YamlReader::NonNegativeNumber(const std::string& key, double fallback) const {
  const double number = Number(key, fallback);
  if (number < 0.0) Fail(key, "must be zero or positive, got " + YamlOneLine(Get(key)));
  return number;
}

int YamlReader::Integer(const std::string& key, int fallback) const {
  YAML::Node value = Get(key);
  if (!value) return fallback;
  int integer = 0;
  if (!value.IsScalar() || !YAML::convert<int>::decode(value, integer)) {
    Fail(key, "must be a whole number, got " + YamlOneLine(value));
  }
  return integer;
}

bool YamlReader::Bool(const std::string& key, bool fallback) const {
  YAML::Node value = Get(key);
  if (!value) return fallback;
  bool flag = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, flag)) {
    Fail(key, "must be true or false, got " + YamlOneLine(value));
  }
  return flag;
}

std::string YamlReader::String(const std::string& key) const {
  YAML::Node value = Require(key);
  if (!value.IsScalar()) Fail(key, "must be a string, got " + YamlOneLine(value));
  return value.Scalar();
}

std::string YamlReader::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

std::string YamlReader::Choice(const std::string& key, const std::vector<std::string>& valid,
                               const std::string& fallback) const {
  const std::string value = String(key, fallback);
  for (const auto& v : valid) {
    if (v == value) return value;
  }
  std::string list;
  for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
  Fail(key, "unknown value '" + value + "' (valid: " + list + ")");
}

std::vector<double> YamlReader::Numbers(const std::string& key, std::size_t count,
                                        bool positive) const {
  YAML::Node value = Require(key);
  const std::string rule = "must be " + std::to_string(count) + (positive ? " positive" : "") +
                           " numbers, got " + YamlOneLine(value);
  if (!value.IsSequence() || value.size() != count) Fail(key, rule);
  std::vector<double> numbers;
  for (const auto& item : value) {
    double number = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, number) ||
        !std::isfinite(number) || (positive && !(number > 0.0))) {
      Fail(key, rule);
    }
    numbers.push_back(number);
  }
  return numbers;
}

std::vector<double> YamlReader::Numbers(const std::string& key, std::size_t count,
                                        const std::vector<double>& fallback,
                                        bool positive) const {
  return Has(key) ? Numbers(key, count, positive) : fallback;
}

std::vector<double> YamlReader::NumberList(const std::string& key,
                                           const std::vector<double>& fallback) const {
  YAML::Node value = Get(key);
  if (!value) return fallback;
  const std::string rule = "must be a non-empty list of numbers, got " + YamlOneLine(value);
  if (!value.IsSequence() || value.size() == 0) Fail(key, rule);
  std::vector<double> numbers;
  for (const auto& item : value) {
    double number = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, number) || !std::isfinite(number)) {
      Fail(key, rule);
    }
    numbers.push_back(number);
  }
  return numbers;
}

std::vector<std::string> YamlReader::StringList(const std::string& key,
                                                const std::vector<std::string>& fallback) const {
  YAML::Node value = Get(key);
  if (!value) return fallback;
  const std::string rule = "must be a non-empty list of names, got " + YamlOneLine(value);
  if (!value.IsSequence() || value.size() == 0) Fail(key, rule);
  std::vector<std::string> names;
  for (const auto& item : value) {
    if (!item.IsScalar() || item.Scalar().empty()) Fail(key, rule);
    names.push_back(item.Scalar());
  }
  return names;
}

std::string YamlReader::ExistingPath(const std::string& key) const {
  const std::string relative = String(key);
  namespace fs = std::filesystem;
  const fs::path resolved =
      fs::path(relative).is_absolute() ? fs::path(relative)
                                       : fs::path(file_).parent_path() / relative;
  // The error_code overload: a name the file system refuses (too long, found by
  // fuzz/scenario_loader_fuzz) is a file not found, not a filesystem_error.
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) {
    Fail(key, "file not found: " + resolved.lexically_normal().string());
  }
  return resolved.lexically_normal().string();
}

YamlReader YamlReader::Map(const std::string& key) const {
  YAML::Node value = Require(key);
  if (!value.IsMap()) Fail(key, "must be a mapping, got " + YamlOneLine(value));
  return YamlReader(value, file_, key_path_.empty() ? key : key_path_ + "." + key);
}

YamlReader YamlReader::OptionalMap(const std::string& key) const {
  YAML::Node value = Get(key);
  if (value && !value.IsMap()) Fail(key, "must be a mapping, got " + YamlOneLine(value));
  return YamlReader(value ? value : YAML::Node(YAML::NodeType::Map), file_,
                    key_path_.empty() ? key : key_path_ + "." + key);
}

std::vector<YamlReader> YamlReader::MapList(const std::string& key, bool required) const {
  YAML::Node value = required ? Require(key) : Get(key);
  std::vector<YamlReader> items;
  if (!value) return items;
  if (!value.IsSequence()) Fail(key, "must be a list, got " + YamlOneLine(value));
  const std::string base = key_path_.empty() ? key : key_path_ + "." + key;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item_path = base + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) {
      throw InputError(file_ + ": " + item_path + ": must be a mapping, got " +
                       YamlOneLine(value[i]));
    }
    items.emplace_back(value[i], file_, item_path);
  }
  return items;
}

void YamlReader::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (known_keys_.count(key) == 0) {
      Fail(key, "unknown key (valid keys here: " + JoinKeys(known_keys_) + ")");
    }
  }
}

}  // namespace cogrec
