#pragma once
// Reading YAML input files with messages that name the file, line and column. Shared by the
// precedence file (planner), scene files and traces (sim), and tool inputs.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

namespace asmv {

/// A parsed YAML file that remembers its path, so every message can name it.
class YamlFile {
 public:
  /// Parses `path`. Throws asmv::Error naming the file (and line, for a syntax error) when
  /// the file cannot be read, is not valid UTF-8 or is not valid YAML.
  static YamlFile Load(const std::string& path);
  /// Parses `text` as if it were the contents of a file called `name` (for tests).
  static YamlFile Parse(std::string_view text, const std::string& name);

  const YAML::Node& root() const { return root_; }
  const std::string& path() const { return path_; }

  /// "path:line:column" of `node` (1-based), or just the path when the node has no mark.
  std::string Where(const YAML::Node& node) const;
  /// Throws asmv::Error "path:line:column: message".
  [[noreturn]] void Fail(const YAML::Node& node, std::string_view message) const;

  /// `node[key]`, which must exist. Throws naming the map and the missing key.
  YAML::Node Required(const YAML::Node& map, const char* key) const;
  /// `node` converted to T. Throws naming the node and the expected type.
  template <typename T>
  T As(const YAML::Node& node, const char* what) const;
  /// Throws on a key of `map` that is not in `known`, suggesting the nearest known key.
  void RejectUnknownKeys(const YAML::Node& map,
                         std::initializer_list<std::string_view> known) const;

 private:
  YamlFile(YAML::Node root, std::string path) : root_(std::move(root)), path_(std::move(path)) {}
  YAML::Node root_;
  std::string path_;
};

/// The entry of `candidates` with the smallest edit distance to `word` (empty if none is
/// within half the word's length), for "did you mean" hints.
std::string NearestWord(std::string_view word, std::initializer_list<std::string_view> candidates);
std::string NearestWord(std::string_view word, std::span<const std::string_view> candidates);
std::string NearestWord(std::string_view word, std::span<const std::string> candidates);

template <typename T>
T YamlFile::As(const YAML::Node& node, const char* what) const {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    Fail(node, std::string("expected ") + what);
  }
}

}  // namespace asmv
