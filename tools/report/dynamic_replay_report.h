#pragma once
// A dynamic replay (sim/dynamic_replay.h) for people and for machines: the timeline of events
// per task as text and as JSON (timeline.json), the joint records (joints.csv) and the
// parts' poses (poses.csv); docs/formats.md gives the files.

#include <optional>
#include <string>
#include <vector>

#include "sim/dynamic_replay.h"
#include "tools/report/planner_report.h"

namespace asmv::report {

/// What the timeline says about its run besides the result.
struct TimelineContext {
  std::string scene;                     ///< the scene file
  std::vector<std::string> part_ids;     ///< the parts in taught order (vertex k: part_ids[k])
  bool taught_order = false;             ///< the sequence is the taught order
  std::vector<std::string> violates;     ///< precedence constraints it breaks, "a before b"
  std::optional<double> record_rate_hz;  ///< as asked (unset: the trace's samples)
};

/// timeline.json: the run (scene, sequence, robot and joints, time step, records), then per
/// task its events in order (grasp, contacts, release, snap, settle), every number exact
/// (shortest round-trip form), SI units.
Json TimelineJson(const sim::DynamicReplayResult& result, const TimelineContext& context);

/// The timeline for people: a header, one line per event (time, step, part, event, what),
/// and a closing line with the settles' verdicts and the simulated time.
std::string TimelineText(const sim::DynamicReplayResult& result, const TimelineContext& context);

/// joints.csv: `time_s,task,part,` and the joint names, then one row per record (task: the
/// position in the sequence of the task going on). Empty without a robot.
std::string JointsCsv(const sim::DynamicReplayResult& result);

/// poses.csv: `time_s,part,x,y,z,qw,qx,qy,qz`, then per record one row per part in the world
/// (metres, unit quaternion with qw >= 0), in the order the parts entered.
std::string PosesCsv(const sim::DynamicReplayResult& result);

}  // namespace asmv::report
