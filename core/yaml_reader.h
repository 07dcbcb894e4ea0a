#pragma once

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace cogrec {

// Reads one YAML mapping strictly. Every error is an InputError of one line:
//   "worlds/room.yaml: tables[1].size_m: must be 3 positive numbers, got [0.6, -0.6, 0.73]".
// Call Finish() once every key has been read: a key that nobody asked for is an error that lists
// the valid keys.
class YamlReader {
 public:
  // Parses `path`; throws InputError when it cannot be read or is not valid YAML.
  static YamlReader LoadFile(const std::string& path);

  YamlReader(YAML::Node node, std::string file, std::string key_path);

  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }
  // "file: key.path.key" for messages about `key` of this mapping.
  std::string Where(const std::string& key = "") const;

  bool Has(const std::string& key) const;

  double Number(const std::string& key) const;
  double Number(const std::string& key, double fallback) const;
  double PositiveNumber(const std::string& key) const;
  double PositiveNumber(const std::string& key, double fallback) const;
  double NonNegativeNumber(const std::string& key, double fallback) const;
  int Integer(const std::string& key, int fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  // One of `valid`; the error lists them.
  std::string Choice(const std::string& key, const std::vector<std::string>& valid,
                     const std::string& fallback) const;
  // Exactly `count` numbers; with `positive`, each must be > 0.
  std::vector<double> Numbers(const std::string& key, std::size_t count,
                              bool positive = false) const;
  std::vector<double> Numbers(const std::string& key, std::size_t count,
                              const std::vector<double>& fallback, bool positive = false) const;
  // A non-empty list of numbers of any length; `fallback` when the key is absent.
  std::vector<double> NumberList(const std::string& key, const std::vector<double>& fallback) const;
  // A non-empty list of non-empty strings; `fallback` when the key is absent.
  std::vector<std::string> StringList(const std::string& key,
                                      const std::vector<std::string>& fallback) const;
  // A path relative to this file's folder, resolved; must exist.
  std::string ExistingPath(const std::string& key) const;

  // A nested mapping (required, or absent -> empty mapping).
  YamlReader Map(const std::string& key) const;
  YamlReader OptionalMap(const std::string& key) const;
  // A sequence of mappings; absent -> empty unless `required`.
  std::vector<YamlReader> MapList(const std::string& key, bool required = false) const;

  // Throws when this mapping has keys that were never asked for.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& rule) const;

 private:
  YAML::Node Get(const std::string& key) const;
  YAML::Node Require(const std::string& key) const;
  double ToNumber(const YAML::Node& value, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string key_path_;
  mutable std::set<std::string> known_keys_;
};

// Renders a YAML node on one line, for "got ..." in messages.
std::string YamlOneLine(const YAML::Node& node);

}  // namespace cogrec
