#pragma once
// Validation results as JSON: the rows of sequences.jsonl and lattice.jsonl, summary.json,
// and the journal an interrupted run resumes from (docs/formats.md, "Validation results").

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "planner/part_set.h"
#include "sim/stability.h"
#include "sim/validation.h"

namespace asmv::report {

using Json = nlohmann::ordered_json;

/// A settle's result, every number exactly (shortest round-trip form).
Json StabilityJson(const sim::StabilityResult& result);
/// The inverse of StabilityJson. Throws asmv::Error naming `where` when `json` is not one.
sim::StabilityResult StabilityFromJson(const Json& json, const std::string& where);

/// The evidence of a failing placement: the colliding pair (blocked), the unreachable
/// samples, or the moved parts (unstable, diverged).
Json EvidenceJson(const sim::PlacementCheck& check);
/// The failing placement of a SequenceRowJson row, read back: its verdict, cause and
/// colliding pair (the settle and the unreachable samples are not carried back). Throws
/// asmv::Error naming `where` when the row is not one or is valid.
sim::PlacementCheck FailingCheckFromRow(const Json& row, const std::string& where);

/// One row of sequences.jsonl. `rank` is a decimal string, or nullopt for a candidate that
/// is not in the assembly tree; `part_ids` the scene's parts in taught order; `violates` the
/// broken constraints worded for people (candidates only).
Json SequenceRowJson(const std::optional<std::string>& rank, const std::vector<planner::Vertex>& sequence,
                     const sim::SequenceVerdict& verdict, const std::vector<std::string>& part_ids,
                     const std::optional<std::vector<std::string>>& violates);

/// One placement row of lattice.jsonl: `{"placement": {"onto": [ids of before], "part",
/// "verdict", "cause"}}` (cause null when valid).
Json PlacementJson(const planner::PartSet& before, planner::Vertex part,
                   const sim::PlacementCheck& check, const std::vector<std::string>& part_ids);

/// One line of the settle journal and of lattice.jsonl's subassembly rows: the parts (ids)
/// and the settle.
Json SubassemblyJson(const planner::PartSet& parts, const sim::StabilityResult& result,
                     const std::vector<std::string>& part_ids);
/// Reads a SubassemblyJson line back. Throws asmv::Error naming `where`.
std::pair<planner::PartSet, sim::StabilityResult> SubassemblyFromJson(
    const Json& json, const std::vector<std::string>& part_ids, const std::string& where);

}  // namespace asmv::report
