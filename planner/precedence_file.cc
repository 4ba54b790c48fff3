#include "planner/precedence_file.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "planner/part_index.h"
#include "tools/base/error.h"
#include "tools/base/yaml_input.h"

namespace asmv::planner {
namespace {

constexpr std::string_view kWorkstationName = "workstation";

Reason ParseReason(const YamlFile& file, const YAML::Node& node) {
  const std::string name = file.As<std::string>(node, "a reason");
  for (Reason r : {Reason::kMate, Reason::kPartSweep, Reason::kRobotSweep, Reason::kGiven}) {
    if (name == ReasonName(r)) return r;
  }
  file.Fail(node,
            "unknown reason '" + name + "' (expected mate, part-sweep, robot-sweep or given)");
}

PrecedenceSpec ReadSpec(const YamlFile& file) {
  const YAML::Node& root = file.root();
  if (!root.IsMap()) file.Fail(root, "expected a map with 'parts' and 'direct'");
  file.RejectUnknownKeys(root, {"version", "parts", "direct"});
  if (root["version"] && file.As<int>(root["version"], "an integer version") != 1) {
    file.Fail(root["version"], "unsupported version (this asmv reads version 1)");
  }
  PrecedenceSpec spec;
  const YAML::Node parts = file.Required(root, "parts");
  if (!parts.IsSequence() || parts.size() == 0)
    file.Fail(parts, "expected a non-empty list of part names");
  if (parts.size() > static_cast<size_t>(kMaxParts)) {
    file.Fail(parts, std::to_string(parts.size()) + " parts, more than the " +
                         std::to_string(kMaxParts) + " a product may have");
  }
  std::map<std::string, PartIndex> index;
  for (const YAML::Node& part : parts) {
    const std::string name = file.As<std::string>(part, "a part name");
    if (name.empty()) file.Fail(part, "empty part name");
    if (name == kWorkstationName)
      file.Fail(part, "'workstation' is reserved for P0 and cannot be a part");
    if (!index.emplace(name, PartIndex(static_cast<int>(spec.parts.size()) + 1)).second) {
      file.Fail(part, "duplicate part '" + name + "'");
    }
    spec.parts.push_back(name);
  }

  auto lookup = [&](const YAML::Node& node, bool allow_workstation) -> PartIndex {
    const std::string name = file.As<std::string>(node, "a part name");
    if (name == kWorkstationName) {
      if (!allow_workstation)
        file.Fail(node, "the workstation can only come first in a constraint");
      return kWorkstation;
    }
    const auto found = index.find(name);
    if (found == index.end()) file.Fail(node, "unknown part '" + name + "' (not in 'parts')");
    return found->second;
  };

  const YAML::Node direct = root["direct"];
  if (direct && !direct.IsNull()) {
    if (!direct.IsSequence()) file.Fail(direct, "expected a list of constraints [before, after]");
    for (const YAML::Node& entry : direct) {
      StatedConstraint c;
      c.where = file.Where(entry);
      YAML::Node before;
      YAML::Node after;
      if (entry.IsSequence()) {
        if (entry.size() != 2) file.Fail(entry, "expected a pair [before, after]");
        before = entry[0];
        after = entry[1];
      } else if (entry.IsMap()) {
        file.RejectUnknownKeys(entry, {"before", "after", "reason", "detail"});
        before = file.Required(entry, "before");
        after = file.Required(entry, "after");
        if (entry["reason"]) c.reason = ParseReason(file, entry["reason"]);
        if (entry["detail"]) c.detail = file.As<std::string>(entry["detail"], "a string");
      } else {
        file.Fail(entry, "expected a pair [before, after] or a map with 'before' and 'after'");
      }
      c.before = lookup(before, true);
      c.after = lookup(after, false);
      if (c.before == c.after)
        file.Fail(entry, "part '" + spec.Name(c.after) + "' cannot come before itself");
      spec.direct.push_back(std::move(c));
    }
  }

  if (const auto cycle = spec.Graph().FindCycle()) {
    std::string names;
    for (Vertex v : *cycle) names += (names.empty() ? "" : " -> ") + spec.Name(PartOf(v));
    file.Fail(direct, "the constraints form a cycle: " + names);
  }
  return spec;
}

}  // namespace

std::string PrecedenceSpec::Name(PartIndex part) const {
  return part.is_workstation() ? std::string(kWorkstationName) : parts[part.value() - 1];
}

PrecedenceGraph PrecedenceSpec::Graph() const {
  std::vector<Edge> edges;
  for (const StatedConstraint& c : direct) {
    if (!c.before.is_workstation()) edges.push_back({VertexOf(c.before), VertexOf(c.after)});
  }
  return PrecedenceGraph(static_cast<int>(parts.size()), edges);
}

void PrecedenceSpec::RequireTaughtOrderFeasible() const {
  for (const StatedConstraint& c : direct) {
    if (c.before > c.after) {
      throw Error(c.where + ": '" + Name(c.before) + "' before '" + Name(c.after) +
                  "' contradicts the taught order in 'parts' (the deduction matrix needs the "
                  "taught order to be feasible)");
    }
  }
}

PrecedenceSpec LoadPrecedenceFile(const std::string& path) {
  return ReadSpec(YamlFile::Load(path));
}

PrecedenceSpec ParsePrecedence(std::string_view text, const std::string& name) {
  return ReadSpec(YamlFile::Parse(text, name));
}

std::string FormatPrecedence(const PrecedenceSpec& spec) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "version" << YAML::Value << 1;
  out << YAML::Key << "parts" << YAML::Value << YAML::Flow << spec.parts;
  out << YAML::Key << "direct" << YAML::Value << YAML::BeginSeq;
  for (const StatedConstraint& c : spec.direct) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "before" << YAML::Value
        << spec.Name(c.before) << YAML::Key << "after" << YAML::Value << spec.Name(c.after)
        << YAML::Key << "reason" << YAML::Value << ReasonName(c.reason);
    if (!c.detail.empty()) out << YAML::Key << "detail" << YAML::Value << c.detail;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

DirectAnswer StatedOracle::Check(PartIndex i, PartIndex j) {
  for (const StatedConstraint& c : spec_.direct) {
    if (c.before == i && c.after == j) return {true, c.reason, c.detail, std::nullopt};
  }
  return {};
}

}  // namespace asmv::planner
