#include "sim/plan_pipeline.h"

#include <chrono>
#include <utility>

#include "planner/assembly_tree.h"
#include "sim/sweep_oracle.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

}  // namespace

void RequireUsableReplay(const ReplayResult& replay, const Scene& scene,
                         const std::string& trace_path) {
  for (const TaskReplay& task : replay.tasks) {
    const std::string name =
        trace_path + ": task " + std::to_string(task.part_index) + " (" + task.part + ")";
    if (!task.unreachable.empty()) {
      std::string list;
      for (size_t k = 0; k < task.unreachable.size() && k < 5; ++k) {
        list += (k ? ", " : "") + std::to_string(task.unreachable[k].index) +
                " (t = " + Fixed(task.unreachable[k].t_s, 3) + " s)";
      }
      if (task.unreachable.size() > 5) list += ", ...";
      throw Error(name + ": " + std::to_string(task.unreachable.size()) +
                  " sample(s) unreachable by the robot: " + list);
    }
    if (task.mates.empty()) {
      const int release = task.first_sample + static_cast<int>(task.X_WP.size()) - 2;
      std::string message = name + ": the release at sample " + std::to_string(release) +
                            " (t = " + Fixed(task.time_s.back(), 3) +
                            " s) lines up with no free reference frame within " +
                            Fixed(scene.physics.alignment_distance_m * 1000, 1) + " mm and " +
                            Fixed(scene.physics.alignment_angle_rad * 180 / kPi, 1) + " deg";
      if (task.miss && !task.miss->reference_frame.empty()) {
        message += "; nearest: " + task.part + "." + task.miss->alignment_frame + " to " +
                   task.miss->reference_owner_name + "." + task.miss->reference_frame + ", " +
                   Fixed(task.miss->distance_m * 1000, 2) + " mm and " +
                   Fixed(task.miss->angle_rad * 180 / kPi, 2) + " deg apart";
      } else {
        message += " (the part has no alignment frame, or every reference frame is taken)";
      }
      throw Error(message);
    }
  }
}

PlanResult RunPlanPipeline(const PlanRequest& request) {
  PlanResult result;
  PhaseClock clock(result.timings);
  result.scene =
      request.scene ? request.scene : std::make_shared<const Scene>(LoadScene(SceneFilePath(request.scene_path)));
  const Scene& scene = *result.scene;
  if (scene.trace_path.empty()) {
    throw Error(scene.path + ": the scene names no trace (key 'trace')");
  }
  if (scene.robot) result.robot_model = scene.robot->model;
  clock.Done("scene");

  TraceLoadOptions trace_options;
  for (const ScenePart& part : scene.parts) trace_options.known_parts.push_back(part.id);
  if (scene.robot) trace_options.max_finger_opening_m = scene.robot->gripper_opening_m;
  result.trace = LoadTrace(scene.trace_path, trace_options);
  clock.Done("trace");

  ReplayOptions replay_options;
  replay_options.decomposition = request.options.decomposition;
  replay_options.threads = request.options.threads;
  replay_options.part_shapes =
      SceneCollisionShapes(scene, replay_options.decomposition, request.options.decomposition_jobs);
  clock.Done("collision shapes");

  result.replay = Replay(scene, result.trace, replay_options);
  RequireUsableReplay(result.replay, scene, scene.trace_path);
  clock.Done("replay");

  // The oracle asks about later parts only; validation judges placements against every other
  // part, the robot's links too, and has the plan make those sweeps once for both.
  PairSweepOptions sweep_options;
  sweep_options.robot = request.options.sweep_all_pairs || request.options.robot_sweeps;
  sweep_options.later_parts_only = !request.options.sweep_all_pairs;
  sweep_options.threads = request.options.threads;
  auto sweeps = std::make_shared<const PairSweeps>(SweepPairs(scene, result.replay, sweep_options));
  SweepOracle oracle(result.replay, *sweeps, request.options.robot_sweeps);
  if (request.options.sweep_all_pairs) result.pair_sweeps = std::move(sweeps);
  result.sweeps = oracle.sweeps();
  result.casts = oracle.casts();
  clock.Done("sweeps");

  const int n = static_cast<int>(result.replay.tasks.size());
  planner::DeductionOptions deduction_options;
  deduction_options.check_all = request.options.check_all;
  result.deduction = planner::Deduce(n, oracle, deduction_options);
  clock.Done("deduction");

  result.graph = result.deduction.Graph();
  result.count = planner::CountSequences(result.graph);
  const planner::AssemblyTree tree(result.graph);
  const int limit = request.options.sequence_limit;
  auto cursor = tree.Begin();
  while (!cursor.done() && (limit == 0 || static_cast<int>(result.sequences.size()) < limit)) {
    result.sequences.emplace_back(cursor.sequence().begin(), cursor.sequence().end());
    if (!cursor.Next()) break;
  }
  clock.Done("sequences");

  for (const TaskReplay& task : result.replay.tasks) {
    result.parts.push_back(task.part);
    for (const Mate& mate : task.mates) result.mates.push_back({task.part_index, task.part, mate});
  }
  result.warnings = ReplayFindings(result.replay);
  return result;
}

}  // namespace asmv::sim
