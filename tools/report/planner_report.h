#pragma once
// Planner results for people (tables in the paper's layout) and for machines (JSON with
// the documented keys: parts, matrix, geometric_checks, inferred, constraints,
// sequence_count, sequences). Shared by `asmv matrix`, `asmv sequences` and the plan report
// (tools/report/plan_report.h).

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "planner/deduction.h"
#include "planner/sequence_count.h"

namespace asmv::report {

using Json = nlohmann::ordered_json;

/// The deduction matrix as in the paper's Tables 1 and 2 (rows P0..P(n-1), columns
/// P1..Pn), followed by the legend Pk = part name and the check and inference counts.
std::string MatrixTable(const planner::DeductionResult& deduction,
                        const std::vector<std::string>& parts);
/// One line per constraint: direct ones with reason and evidence, implied ones with the
/// part they go through.
std::string ConstraintList(const planner::DeductionResult& deduction,
                           const std::vector<std::string>& parts);
/// "10" or "between 1200 and 4500 (the lattice ... exceeds ...)".
std::string CountText(const planner::SequenceCount& count);
/// A sequence (graph vertices) as part names separated by spaces.
std::string SequenceText(std::span<const planner::Vertex> sequence,
                         const std::vector<std::string>& parts);

/// `parts`, `matrix`, `geometric_checks`, `inferred`, `constraints`.
Json DeductionJson(const planner::DeductionResult& deduction,
                   const std::vector<std::string>& parts);
/// Adds `sequence_count` (decimal string, or null when only bounds are known) and, when
/// not exact, `sequence_count_bounds` [lower, upper] and `sequence_count_note`.
void AddCountJson(const planner::SequenceCount& count, Json& out);
/// A sequence (graph vertices) as a list of part names.
Json SequenceJson(std::span<const planner::Vertex> sequence, const std::vector<std::string>& parts);

}  // namespace asmv::report
