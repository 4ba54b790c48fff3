#pragma once
// The plan pipeline as one call: scene -> trace -> collision shapes -> replay -> sweep
// oracle -> deduction -> precedence graph, count and first sequences. `asmv plan` prints its
// result; validation, reports and batch runs take the same result as data.
//
// Frames and units as in sim/replay.h; times in seconds.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "parts/convex_decomposition.h"
#include "planner/deduction.h"
#include "planner/precedence_graph.h"
#include "planner/sequence_count.h"
#include "robots/robot_model.h"
#include "sim/alignment.h"
#include "sim/pair_sweeps.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/trace.h"

namespace asmv::sim {

struct PlanOptions {
  /// Ask the geometry about every cell, even those inferable (planner::DeductionOptions).
  bool check_all = false;
  /// Also derive constraints from the arm and gripper sweeping a later part's final pose.
  bool robot_sweeps = false;
  /// Sweep every task's part and the robot's links against every other part, what validation
  /// judges placements with (PlanResult::pair_sweeps), and take the oracle's answers from
  /// those sweeps (the same answers) instead of sweeping against the later parts only.
  bool sweep_all_pairs = false;
  /// Sweep worker threads (0: one per core); the result does not depend on it.
  int threads = 0;
  /// How many sequences of the assembly tree to list, first in tree order (0: all of them).
  int sequence_limit = 10;
  /// For parts whose collision geometry is decomposed from the mesh; the caller chooses the
  /// cache (DecompositionOptions::cache_dir; empty: none).
  parts::DecompositionOptions decomposition;
  /// Threads decomposing the parts' meshes, one mesh each (0: one per core); the result
  /// does not depend on it.
  int decomposition_jobs = 1;
};

/// What to plan: a scene file, or a scene already loaded.
struct PlanRequest {
  /// The scene file, or a folder holding scene.yaml; read when `scene` is null.
  std::string scene_path;
  /// A loaded scene, used as it is instead of reading scene_path.
  std::shared_ptr<const Scene> scene;
  PlanOptions options;
};

/// Wall time of one phase of the pipeline.
struct PlanPhase {
  std::string
      name;  ///< "scene", "trace", "collision shapes", "replay", "sweeps", "deduction", "sequences"
  double wall_s = 0;
};

/// Records the wall time of consecutive phases into `phases`, in the order run: each Done()
/// closes the phase that began at the previous one (or at construction).
class PhaseClock {
 public:
  explicit PhaseClock(std::vector<PlanPhase>& phases) : phases_(phases) {}
  void Done(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    phases_.push_back({name, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<PlanPhase>& phases_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// A mate made at the release of a task.
struct PlanMate {
  int part_index = 0;  ///< k of the released part Pk
  std::string part;    ///< its id
  Mate mate;
};

/// Everything the pipeline made, for reports and later stages.
struct PlanResult {
  std::shared_ptr<const Scene> scene;
  Trace trace;
  /// The scene's robot model, read once with the scene (null when the scene has no robot).
  std::shared_ptr<const robots::RobotModel> robot_model;
  /// The replay of the trace, with each part's collision shapes (replay.part_shapes), the
  /// robot as it moved, and per task the grasp, the paths, mates and collisions.
  ReplayResult replay;
  /// Part ids in taught order: parts[k - 1] is Pk.
  std::vector<std::string> parts;
  /// The deduction matrix; its `answers` are the oracle's, with their evidence.
  planner::DeductionResult deduction;
  planner::PrecedenceGraph graph{0, {}};
  planner::SequenceCount count;
  /// The first sequences of the assembly tree (PlanOptions::sequence_limit), as graph
  /// vertices (vertex v is part P(v+1)).
  std::vector<std::vector<planner::Vertex>> sequences;
  /// Every mate, task by task in taught order.
  std::vector<PlanMate> mates;
  /// What the replay met that did not stop it (ReplayFindings), for reports to word.
  std::vector<ReplayFinding> warnings;
  int sweeps = 0;  ///< sweeps the oracle made (with sweep_all_pairs: all of them)
  long casts = 0;  ///< convex casts the oracle made (likewise)
  /// With PlanOptions::sweep_all_pairs: every task against every other part, robot too.
  std::shared_ptr<const PairSweeps> pair_sweeps;
  /// Wall time per phase, in the order run.
  std::vector<PlanPhase> timings;
};

/// Runs the pipeline. Throws asmv::Error for a scene or trace that cannot be read (naming
/// the file), a scene that names no trace, a trace that does not teach every part once, and
/// a replay that is not usable (RequireUsableReplay).
PlanResult RunPlanPipeline(const PlanRequest& request);

/// The verdict on a replay: throws asmv::Error naming `trace_path`, the task and its part
/// when a task has samples the robot cannot reach (up to five listed, by trace sample index
/// and time) or when its release lines up with no free reference frame within the scene's
/// tolerances (naming the nearest pair of frames). Constraints resting on such a replay
/// would rest on a motion the robot cannot make or a part left nowhere.
void RequireUsableReplay(const ReplayResult& replay, const Scene& scene,
                         const std::string& trace_path);

}  // namespace asmv::sim
