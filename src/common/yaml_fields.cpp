#include "librarian/common/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "librarian/common/error.h"

namespace librarian {

YamlFields::YamlFields(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(location(node_) + (path_.empty() ? "document" : path_) + ": expected a mapping of keys to values");
  }
  // keys are plain words, each once: a repeated key would silently hide the other
  if (!node_.IsMap()) return;
  std::vector<std::string> seen;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      throw InputError(location(entry.first) + (path_.empty() ? "document" : path_) + ": a key must be a plain word");
    }
    const std::string key = entry.first.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      throw InputError(location(entry.first) + "key '" + key_path(key) + "' appears twice");
    }
    seen.push_back(key);
  }
}

YamlFields YamlFields::load_file(const std::filesystem::path& file) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) throw InputError(file.string() + ": is a folder, not a file");
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return load_string(text.str(), file.string());
}

YamlFields YamlFields::load_string(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw InputError(file + ": the file is empty");
  return YamlFields(root, file, "");
}

std::string YamlFields::location(const YAML::Node& at) const {
  const YAML::Mark mark = at.Mark();
  if (mark.is_null()) return file_ + ": ";
  return file_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ";
}

std::string YamlFields::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

YAML::Node YamlFields::child(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& entry : node_) {
    if (entry.first.Scalar() == key) return entry.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

void YamlFields::fail(const std::string& key, const std::string& what) const {
  const YAML::Node at = child(key);
  throw InputError(location(at.IsDefined() ? at : node_) + key_path(key) + ": " + what);
}

void YamlFields::allow_only(std::initializer_list<std::string_view> allowed) const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string known;
      for (std::string_view k : allowed) known += (known.empty() ? "" : ", ") + std::string(k);
      throw InputError(location(entry.first) + "unknown key '" + key_path(key) + "' (allowed here: " + known + ")");
    }
  }
}

bool YamlFields::has(const std::string& key) const { return child(key).IsDefined(); }

double YamlFields::number(const std::string& key, double fallback) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined()) return fallback;
  double result = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, result) || !std::isfinite(result)) {
    fail(key, "expected a number");
  }
  return result;
}

double YamlFields::number_in(const std::string& key, double fallback, double lower, double upper) const {
  const double value = number(key, fallback);
  if (has(key)) check_range(key, value, lower, upper);
  return value;
}

int YamlFields::integer_in(const std::string& key, int fallback, int lower, int upper) const {
  const int value = integer(key, fallback);
  if (has(key)) check_range(key, value, lower, upper);
  return value;
}

int YamlFields::integer(const std::string& key, int fallback) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined()) return fallback;
  int result = 0;
  if (!value.IsScalar() || !YAML::convert<int>::decode(value, result)) fail(key, "expected an integer");
  return result;
}

std::string YamlFields::text(const std::string& key, const std::string& fallback) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined()) return fallback;
  if (!value.IsScalar()) fail(key, "expected a string");
  return value.Scalar();
}

std::string YamlFields::plain_name(const std::string& key, const std::string& fallback) const {
  const std::string name = text(key, fallback);
  if (name.empty()) fail(key, "is required");
  for (char c : name) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!plain) fail(key, "'" + name + "' may hold only letters, digits, '_' and '-'");
  }
  return name;
}

bool YamlFields::boolean(const std::string& key, bool fallback) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined()) return fallback;
  bool result = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, result)) fail(key, "expected true or false");
  return result;
}

template <size_t N>
std::array<double, N> YamlFields::numbers(const std::string& key, const std::array<double, N>& fallback) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined()) return fallback;
  if (!value.IsSequence() || value.size() != N) {
    fail(key, "expected a list of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> result{};
  for (size_t i = 0; i < N; ++i) {
    if (!value[i].IsScalar() || !YAML::convert<double>::decode(value[i], result[i]) || !std::isfinite(result[i])) {
      fail(key, "entry " + std::to_string(i + 1) + " is not a number");
    }
  }
  return result;
}

template std::array<double, 2> YamlFields::numbers(const std::string&, const std::array<double, 2>&) const;
template std::array<double, 3> YamlFields::numbers(const std::string&, const std::array<double, 3>&) const;
template std::array<double, 4> YamlFields::numbers(const std::string&, const std::array<double, 4>&) const;
template std::array<double, 7> YamlFields::numbers(const std::string&, const std::array<double, 7>&) const;

YamlFields YamlFields::mapping(const std::string& key, bool required) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined()) {
    if (required) fail(key, "is required");
    return YamlFields(YAML::Node(YAML::NodeType::Map), file_, key_path(key));
  }
  if (!value.IsMap()) fail(key, "expected a mapping of keys to values");
  return YamlFields(value, file_, key_path(key));
}

std::vector<YamlFields> YamlFields::sequence(const std::string& key) const {
  const YAML::Node value = child(key);
  std::vector<YamlFields> items;
  if (!value.IsDefined()) return items;
  if (!value.IsSequence()) fail(key, "expected a list");
  for (size_t i = 0; i < value.size(); ++i) {
    const std::string item_path = key_path(key) + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) {
      throw InputError(location(value[i]) + item_path + ": expected a mapping of keys to values");
    }
    items.emplace_back(value[i], file_, item_path);
  }
  return items;
}

void YamlFields::check_range(const std::string& key, double value, double lower, double upper) const {
  if (value < lower || value > upper) {
    std::ostringstream what;
    what << "value " << value << " is outside [" << lower << ", " << upper << "]";
    fail(key, what.str());
  }
}

}  // namespace librarian
