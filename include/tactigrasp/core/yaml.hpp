#pragma once
// Reading YAML with errors that name the file and the field. A YamlDoc keeps the file
// name; every lookup goes through a YamlNode that knows its path ("dofs[2].joints").
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "tactigrasp/core/error.hpp"

namespace tg {

class YamlNode {
 public:
  YamlNode(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  /// The child `key`; throws tg::Error naming file and field when it is missing.
  YamlNode operator[](const std::string& key) const;
  /// Element `i` of a sequence.
  YamlNode operator[](std::size_t i) const;
  bool has(const std::string& key) const;
  std::size_t size() const;  ///< elements of a sequence; throws if not a sequence
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_map() const { return node_.IsMap(); }
  /// Keys of a map, in file order.
  std::vector<std::string> keys() const;

  /// The value as T; throws tg::Error "FILE: field PATH: expected <what>, got '...'".
  template <typename T>
  T as(const char* expected = nullptr) const {
    try {
      return node_.as<T>();
    } catch (const YAML::Exception&) {
      fail(std::string("expected ") + (expected ? expected : type_name<T>()));
    }
  }
  /// The child's value, or `fallback` when the key is absent.
  template <typename T>
  T get(const std::string& key, const T& fallback) const {
    return has(key) ? (*this)[key].template as<T>() : fallback;
  }
  /// A finite number (rejects NaN and Inf).
  double as_finite() const;
  /// A sequence of exactly `n` finite numbers (n = 0: any length).
  std::vector<double> as_numbers(std::size_t n = 0) const;

  [[noreturn]] void fail(const std::string& message) const;
  /// Throws naming the line of the first key of this map not in `allowed` (catches
  /// misspelt optional fields, which would otherwise be ignored silently).
  void check_keys(const std::vector<std::string>& allowed) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const YAML::Node& raw() const { return node_; }

 private:
  template <typename T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) return "a number";
    else if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) return "an integer";
    else if constexpr (std::is_same_v<T, bool>) return "true or false";
    else if constexpr (std::is_same_v<T, std::string>) return "a string";
    else return "a value of another type";
  }
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// Parse a YAML file; syntax errors and missing files throw tg::Error with file and line.
YamlNode load_yaml_file(const std::string& path);
/// Parse YAML text; `name` stands for the file in messages.
YamlNode load_yaml_string(const std::string& text, const std::string& name);

}  // namespace tg
