#include "tools/base/file_read.h"
#include "tools/base/yaml_input.h"

#include <algorithm>
#include <vector>

#include "tools/base/error.h"
#include "tools/base/utf8.h"

namespace asmv {
namespace {

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

YamlFile YamlFile::Load(const std::string& path) {
  const std::optional<std::string> text = ReadFileBytes(path);
  if (!text) throw Error(path + ": cannot open file");
  return Parse(*text, path);
}

YamlFile YamlFile::Parse(std::string_view text, const std::string& name) {
  RequireUtf8(text, name);  // YAML is Unicode text, and its names end up in JSON
  try {
    YAML::Node root = YAML::Load(std::string(text));
    return YamlFile(std::move(root), name);
  } catch (const YAML::ParserException& e) {
    throw Error(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": invalid YAML: " + e.msg);
  }
}

std::string YamlFile::Where(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return path_;
  return path_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

void YamlFile::Fail(const YAML::Node& node, std::string_view message) const {
  throw Error(Where(node) + ": " + std::string(message));
}

YAML::Node YamlFile::Required(const YAML::Node& map, const char* key) const {
  if (!map.IsMap()) Fail(map, std::string("expected a map with key '") + key + "'");
  YAML::Node value = map[key];
  if (!value.IsDefined() || value.IsNull()) Fail(map, std::string("missing key '") + key + "'");
  return value;
}

void YamlFile::RejectUnknownKeys(const YAML::Node& map,
                                 std::initializer_list<std::string_view> known) const {
  if (!map.IsMap()) Fail(map, "expected a map");
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string message = "unknown key '" + key + "'";
    const std::string hint = NearestWord(key, known);
    if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
    Fail(entry.first, message);
  }
}

std::string NearestWord(std::string_view word, std::initializer_list<std::string_view> candidates) {
  return NearestWord(word, std::span<const std::string_view>(candidates.begin(), candidates.size()));
}

std::string NearestWord(std::string_view word, std::span<const std::string> candidates) {
  std::vector<std::string_view> views(candidates.begin(), candidates.end());
  return NearestWord(word, std::span<const std::string_view>(views));
}

std::string NearestWord(std::string_view word, std::span<const std::string_view> candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(1, word.size() / 2) + 1;
  for (std::string_view candidate : candidates) {
    const size_t distance = EditDistance(word, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = std::string(candidate);
    }
  }
  return best;
}

}  // namespace asmv
