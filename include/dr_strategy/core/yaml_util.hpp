#pragma once
// Reading YAML with errors that name the file, the field path and the value.
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dr_strategy/core/error.hpp"

namespace drs::core {

/// A YAML node together with where it came from ("file.yaml: a.b[2]"), for error messages.
class YamlField {
 public:
  /// Loads `path`; throws ConfigError naming the file if it is missing or not valid YAML.
  static YamlField loadFile(const std::string& path);
  /// Parses `text` as a document called `name`; throws ConfigError if it is not valid YAML.
  static YamlField parse(const std::string& text, const std::string& name);
  /// Wraps an existing node with its file name and path.
  YamlField(YAML::Node node, std::string file, std::string path);

  /// True if the map has `key`.
  bool has(const std::string& key) const;
  /// The child `key`; throws ConfigError "missing field" if absent.
  YamlField operator[](const std::string& key) const;
  /// The i-th element of a sequence; throws if out of range or not a sequence.
  YamlField operator[](size_t i) const;
  /// Number of elements of a sequence (throws if not a sequence).
  size_t size() const;
  /// Keys of a map, in file order (throws if not a map).
  std::vector<std::string> keys() const;
  /// True if the node is a sequence.
  bool isSequence() const { return node_.IsSequence(); }
  /// True if the node is a map.
  bool isMap() const { return node_.IsMap(); }

  /// Converts to T (int, double, bool, std::string, std::vector<double|int|std::string>);
  /// throws ConfigError naming the field, the expected type and the value on failure.
  template <typename T>
  T as() const;
  /// The child `key` as T, or `fallback` if the key is absent (a present but bad value throws).
  template <typename T>
  T get(const std::string& key, const T& fallback) const {
    return has(key) ? (*this)[key].as<T>() : fallback;
  }

  /// Throws ConfigError naming the first key of this map that is not in `allowed` (and listing
  /// the allowed ones), so that a misspelt field is never silently ignored.
  void onlyKeys(const std::set<std::string>& allowed) const;
  /// Throws ConfigError for this field with `msg` and the field's value.
  [[noreturn]] void fail(const std::string& msg) const;
  /// "file: path" for messages.
  std::string where() const;
  /// The raw node.
  const YAML::Node& node() const { return node_; }
  /// The file name.
  const std::string& file() const { return file_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

template <> int YamlField::as<int>() const;
template <> double YamlField::as<double>() const;
template <> bool YamlField::as<bool>() const;
template <> std::string YamlField::as<std::string>() const;
template <> std::vector<int> YamlField::as<std::vector<int>>() const;
template <> std::vector<double> YamlField::as<std::vector<double>>() const;
template <> std::vector<std::string> YamlField::as<std::vector<std::string>>() const;

}  // namespace drs::core
