#pragma once
/// @file
/// Strict reading of YAML configuration: every error names the file, the key and the line.

#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>

namespace librarian {

/// A YAML mapping read field by field. Unknown keys, wrong types and values out of range
/// throw InputError("<file>:<line>:<column>: <path>: <what>").
class YamlFields {
 public:
  /// `path` names the mapping in messages ("robot.view"); empty for the document root.
  YamlFields(YAML::Node node, std::string file, std::string path);

  /// Parses a whole document. @throws InputError for a missing file or a YAML syntax error,
  /// with its line.
  static YamlFields load_file(const std::filesystem::path& file);
  /// Parses text; `file` is the name used in messages.
  static YamlFields load_string(const std::string& text, const std::string& file);

  /// Rejects any key not in `allowed`.
  void allow_only(std::initializer_list<std::string_view> allowed) const;

  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  /// A number that must lie in [lower, upper] (checked when present).
  double number_in(const std::string& key, double fallback, double lower, double upper) const;
  int integer_in(const std::string& key, int fallback, int lower, int upper) const;
  int integer(const std::string& key, int fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  /// A name that goes into generated files (MJCF): letters, digits, '_' and '-' only.
  std::string plain_name(const std::string& key, const std::string& fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  /// A sequence of exactly N numbers.
  template <size_t N>
  std::array<double, N> numbers(const std::string& key, const std::array<double, N>& fallback) const;
  /// A nested mapping (must exist when `required`; an absent one reads as empty).
  YamlFields mapping(const std::string& key, bool required = false) const;
  /// Each element of a sequence of mappings.
  std::vector<YamlFields> sequence(const std::string& key) const;

  /// Throws InputError at `key`'s position (or the mapping's if absent) with `what`.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// Throws unless lower <= value <= upper.
  void check_range(const std::string& key, double value, double lower, double upper) const;

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

 private:
  std::string location(const YAML::Node& at) const;
  std::string key_path(const std::string& key) const;
  YAML::Node child(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace librarian
