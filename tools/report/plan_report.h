#pragma once
// The plan pipeline's result (sim/plan_pipeline.h) for people and for machines: the text and
// the JSON that `asmv plan` prints, and the pieces of them that other reports reuse (the
// wording of replay findings, mates, the direct constraints as a precedence file).

#include <string>
#include <vector>

#include "planner/precedence_file.h"
#include "sim/plan_pipeline.h"
#include "sim/replay.h"
#include "tools/report/planner_report.h"

namespace asmv::report {

/// One replay finding in words, e.g. "task 2 (pin): pin collides with block at sample 32
/// (t = 3.2 s), depth 20.000 mm" or "part 'lid': snapped onto block.top, 1.000 mm from its
/// assembled pose".
std::string FindingText(const sim::ReplayFinding& finding);
/// FindingText of each finding, in order.
std::vector<std::string> FindingLines(const std::vector<sim::ReplayFinding>& findings);

/// "part.alignment -> owner.reference (released 2.00 mm, 0.00 deg off)".
std::string MateText(const sim::PlanMate& mate);
/// The mates as a JSON list of {part, alignment_frame, reference_part, reference_frame,
/// release_distance_m, release_angle_rad}.
Json MatesJson(const std::vector<sim::PlanMate>& mates);

/// The direct constraints the geometry gave (the 1-cells the oracle answered), with their
/// reasons and details, as a precedence file's content over the plan's parts.
planner::PrecedenceSpec DirectConstraints(const sim::PlanResult& plan);

/// `asmv plan --json`: the planner's keys (DeductionJson, AddCountJson, sequences) and mates,
/// warnings, sweeps, casts; with `timings`, also timings_s (seconds per phase).
Json PlanJson(const sim::PlanResult& plan, bool timings);
/// Seconds per phase, keyed by phase name in the order run.
Json TimingsJson(const std::vector<sim::PlanPhase>& phases);
/// `asmv plan`: the matrix, the constraints with their evidence, the mates, the warnings, the
/// count and the listed sequences; with `timings`, the wall time of each phase and the
/// number of sweeps and casts.
std::string PlanText(const sim::PlanResult& plan, bool timings);

}  // namespace asmv::report
