#include "tools/report/sequence_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

#include "tools/base/file_read.h"
#include "tools/base/error.h"
#include "tools/base/utf8.h"
#include "tools/base/yaml_input.h"

namespace asmv::report {
namespace {

std::vector<std::string> SplitIds(std::string_view line) {
  std::vector<std::string> ids;
  std::string current;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',') {
      if (!current.empty()) ids.push_back(std::move(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) ids.push_back(std::move(current));
  return ids;
}

std::vector<std::string> JsonIds(const std::string& line, const std::string& where) {
  nlohmann::json object;
  try {
    object = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (1e999).
    throw Error(where + ": malformed JSON (" + std::string(e.what()) + ")");
  }
  if (!object.is_object() || !object.contains("sequence") || !object["sequence"].is_array()) {
    throw Error(where + ": expected a JSON object with a \"sequence\" array of part ids");
  }
  std::vector<std::string> ids;
  for (const nlohmann::json& id : object["sequence"]) {
    if (!id.is_string()) throw Error(where + ": \"sequence\" must hold part ids (strings)");
    ids.push_back(id.get<std::string>());
  }
  return ids;
}

}  // namespace

std::vector<CandidateSequence> ParseCandidateSequences(std::string_view text,
                                                       const std::string& name,
                                                       const std::vector<std::string>& part_ids) {
  RequireUtf8(text, name);
  std::vector<CandidateSequence> candidates;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = name + ":" + std::to_string(line_number);
    const std::vector<std::string> ids = line[first] == '{' ? JsonIds(line, where) : SplitIds(line);
    CandidateSequence candidate;
    candidate.line = line_number;
    std::vector<bool> seen(part_ids.size(), false);
    for (const std::string& id : ids) {
      const auto it = std::find(part_ids.begin(), part_ids.end(), id);
      if (it == part_ids.end()) {
        std::string message = where + ": unknown part '" + id + "'";
        const std::string hint = NearestWord(id, std::span<const std::string>(part_ids));
        if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
        throw Error(message);
      }
      const int k = static_cast<int>(it - part_ids.begin());
      if (seen[k]) throw Error(where + ": part '" + id + "' appears twice");
      seen[k] = true;
      candidate.parts.push_back(k);
    }
    for (size_t k = 0; k < part_ids.size(); ++k) {
      if (!seen[k]) throw Error(where + ": part '" + part_ids[k] + "' is missing");
    }
    candidates.push_back(std::move(candidate));
  }
  if (candidates.empty()) throw Error(name + ": no sequence in the file");
  return candidates;
}

std::vector<CandidateSequence> ReadCandidateSequences(const std::string& path,
                                                      const std::vector<std::string>& part_ids) {
  const std::optional<std::string> text = ReadFileBytes(path);
  if (!text) throw Error(path + ": cannot open the sequences file");
  return ParseCandidateSequences(*text, path, part_ids);
}

}  // namespace asmv::report
