#pragma once
// Validation of assembly sequences by physics: for each placement of a part p onto a
// subassembly S, is p's taught path clear of S, can the robot make the task with S in
// place, and does S + p stand under gravity? Stability depends on which parts are present,
// not on the order they came in, so each distinct subassembly is settled once and each
// placement (S, p) judged once; a sequence's verdict is its first failing placement
// (planner/first_failure.h).
//
// Frames: W world, P part. Units SI.

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "planner/first_failure.h"
#include "planner/part_set.h"
#include "planner/precedence_graph.h"
#include "planner/subassembly_lattice.h"
#include "robots/kinematics.h"
#include "sim/pair_sweeps.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/stability.h"

namespace asmv::sim {

/// The verdict on a placement, and on a sequence (that of its first failing placement).
/// The values are the planner's step outcome classes (0 succeeds).
enum class Verdict : planner::StepOutcome {
  kValid = 0,
  kUnreachable = 1,  ///< the robot cannot reach a sample of the task (whatever the order)
  kBlocked = 2,      ///< the part's path, or the robot's motion, runs into a placed part
  kUnstable = 3,     ///< the subassembly with the part does not stand under gravity
  kDiverged = 4,     ///< the settling simulation failed: no verdict on stability
};
inline constexpr int kFailureVerdicts = 4;

/// "valid", "unreachable", "blocked", "unstable", "diverged".
const char* VerdictName(Verdict verdict);

/// Where a moving body met a placed part.
struct BlockingContact {
  std::string moving;    ///< the placed part's id, or the robot link's name
  std::string obstacle;  ///< id of the part already in place
  bool robot = false;    ///< the robot (arm or gripper), not the part, ran into it
  int sample = 0;        ///< trace sample of the task where the overlap starts
  double time_s = 0;
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  double depth_m = 0;
};

/// The judgement of one placement of a part onto a subassembly.
struct PlacementCheck {
  Verdict verdict = Verdict::kValid;
  /// One sentence, empty when valid. A placement blocked by its part's path also says how
  /// deep the part's collision shapes reach into the obstacle's mesh at their assembled poses,
  /// when deeper than the touch tolerance (the collision model's overlap, not the path's).
  std::string cause;
  std::optional<BlockingContact> contact;      ///< kBlocked
  std::vector<robots::PathEvent> unreachable;  ///< kUnreachable: trace samples
  /// kUnstable, kDiverged: the settle of before + part (shared with other placements that
  /// build the same subassembly).
  std::shared_ptr<const StabilityResult> stability;
};

/// Settings of a validation.
struct ValidationOptions {
  /// Settling of subassemblies; StabilityOptionsFor(scene) by default.
  std::optional<StabilityOptions> stability;
  /// Check the robot's arm and gripper against the placed parts.
  bool robot = true;
  /// Worker threads for the sweeps and the settles (each with worlds of its own); results
  /// do not depend on it.
  int jobs = 1;
  /// The sweeps of every task against every other part (not later parts only), the robot's
  /// links too when `robot`, made already (PlanResult::pair_sweeps with
  /// PlanOptions::sweep_all_pairs); none: the validator makes them.
  std::shared_ptr<const PairSweeps> pair_sweeps;
  /// Called after each settle finishes, with the number done and the number to do, from
  /// the thread that called Settle() or Prepare() (never from a worker).
  std::function<void(size_t done, size_t total)> progress;
  /// Called with each subassembly as soon as it is settled (completion order, which
  /// depends on timing), from the thread that called Settle() or Prepare(): for journals
  /// that let an
  /// interrupted run resume.
  std::function<void(const planner::PartSet& parts, const StabilityResult& result)> on_settled;
};

/// The scene's physics section as settle options: time step, gravity, settle time,
/// thresholds.
StabilityOptions StabilityOptionsFor(const Scene& scene);

/// The scene's workstation as a static body named kWorkstationName: its table box, or its
/// mesh, with its friction.
StaticBodySpec WorkstationBody(const Scene& scene);

/// The part of replay task `task` (vertex k: replay.tasks[k]) as a dynamic body named by its
/// id, with its collision shapes, mass properties and friction, at its assembled (final,
/// snapped) pose.
DynamicBodySpec AssembledPartBody(const Scene& scene, const ReplayResult& replay,
                                  planner::Vertex task);

/// The bodies of subassembly `parts` at their assembled (final, snapped) poses:
/// `statics` becomes the workstation, `bodies` one dynamic body per part (in vertex order,
/// named by part id, shapes from `replay.part_shapes`).
void SubassemblyBodies(const Scene& scene, const ReplayResult& replay,
                       const planner::PartSet& parts, std::vector<StaticBodySpec>& statics,
                       std::vector<DynamicBodySpec>& bodies);

/// A subassembly's settle and where its parts ended.
struct SettledSubassembly {
  StabilityResult result;
  std::vector<planner::Vertex> parts;  ///< the subassembly's tasks, in vertex order
  /// X_WP of each of `parts` (same order, which is also result.bodies') at the end of the
  /// settle, m.
  std::vector<Eigen::Isometry3d> X_WP_end;
};

/// Settles subassembly `parts` from their assembled (final, snapped) poses on the
/// workstation, as SequenceValidator does (the same bodies, world and options, so the same
/// result bit for bit), and reads where each part ended: the state a failing placement
/// leaves, for pictures. Throws asmv::Error as sim::Settle does.
SettledSubassembly SettleSubassembly(const Scene& scene, const ReplayResult& replay,
                                     const planner::PartSet& parts,
                                     const StabilityOptions& options);

/// The verdict of one sequence.
struct SequenceVerdict {
  Verdict verdict = Verdict::kValid;
  int step = -1;   ///< 0-based index of the first failing placement, -1 when valid
  int part = -1;   ///< the task (vertex) placed at that step, -1 when valid
  const PlacementCheck* check = nullptr;  ///< the failing placement's judgement
  /// Constraints of the precedence graph the sequence breaks (vertex pairs before -> after),
  /// empty for a feasible sequence.
  std::vector<planner::Edge> violates;
};

/// Counters of the work this validator did (settles adopted from earlier runs excluded).
struct ValidationStats {
  size_t subassemblies_settled = 0;
  long casts = 0;  ///< convex casts of the pair sweeps (made here or given, robot's included)
  int sweeps = 0;                ///< paths swept in them
  size_t placements_judged = 0;  ///< placements judged here (not adopted)
};

/// Judges placements and sequences of a replayed scene. Sweeps every task against every
/// other part once on construction (unless given those sweeps); settles each subassembly at
/// most once.
class SequenceValidator {
 public:
  /// `replay` must be a usable replay of `scene` (every task reached and mated);
  /// `graph` the precedence graph from it (vertex k = task k, part P(k+1)).
  SequenceValidator(std::shared_ptr<const Scene> scene,
                    std::shared_ptr<const ReplayResult> replay, planner::PrecedenceGraph graph,
                    ValidationOptions options = {});

  int part_count() const { return static_cast<int>(replay_->tasks.size()); }
  const planner::PrecedenceGraph& graph() const { return graph_; }

  /// The subassemblies the given sequences pass through that are not settled yet, sorted
  /// by their bits, each once. Sequences may break precedence constraints.
  std::vector<planner::PartSet> Unsettled(
      std::span<const std::vector<planner::Vertex>> sequences) const;
  /// The subassemblies of `lattice` not settled yet, sorted by their bits.
  std::vector<planner::PartSet> Unsettled(const planner::SubassemblyLattice& lattice) const;
  /// Settles `sets` in parallel (`jobs` threads), skipping those settled already.
  void Settle(const std::vector<planner::PartSet>& sets);
  /// Settle(Unsettled(sequences)) and Settle(Unsettled(lattice)).
  void Prepare(std::span<const std::vector<planner::Vertex>> sequences);
  void Prepare(const planner::SubassemblyLattice& lattice);

  /// The judgement of placing `part` onto `before` (settled on demand when not prepared).
  const PlacementCheck& Check(const planner::PartSet& before, planner::Vertex part);
  /// The verdict of `sequence` (every part once, in any order).
  SequenceVerdict Judge(std::span<const planner::Vertex> sequence);
  /// The step outcome of every transition of `lattice`, for planner::CountByFirstFailure.
  std::vector<planner::StepOutcome> Outcomes(const planner::SubassemblyLattice& lattice);

  /// The settle of `parts` at their assembled poses, when done.
  std::shared_ptr<const StabilityResult> Settled(const planner::PartSet& parts) const;
  /// Every subassembly settled so far, by its parts' bits.
  const std::map<std::vector<uint64_t>, std::shared_ptr<const StabilityResult>>& settled() const {
    return settled_;
  }
  /// Makes `result` the settle of `parts` (results kept from an earlier run).
  void Adopt(const planner::PartSet& parts, std::shared_ptr<const StabilityResult> result);

  /// Keeps `check` as the judgement of placing `part` onto `before` (judged elsewhere, with
  /// `check.stability` the settle of before + part when unstable or diverged): Check() takes
  /// it instead of judging, and only then is it among checks().
  void AdoptCheck(const planner::PartSet& before, planner::Vertex part, PlacementCheck check);

  /// Every placement judged so far, by (the subassembly's parts' bits, the part).
  const std::map<std::pair<std::vector<uint64_t>, int>, PlacementCheck>& checks() const {
    return checks_;
  }

  const ValidationStats& stats() const { return stats_; }

 private:
  std::vector<planner::PartSet> Unsettled(std::vector<planner::PartSet> sets) const;
  std::shared_ptr<const StabilityResult> SettleOne(const planner::PartSet& parts) const;

  std::shared_ptr<const Scene> scene_;
  std::shared_ptr<const ReplayResult> replay_;
  planner::PrecedenceGraph graph_;
  ValidationOptions options_;
  StabilityOptions stability_;
  PairSweeps hits_;
  std::map<std::vector<uint64_t>, std::shared_ptr<const StabilityResult>> settled_;
  std::map<std::pair<std::vector<uint64_t>, int>, PlacementCheck> checks_;
  std::map<std::pair<std::vector<uint64_t>, int>, PlacementCheck> adopted_checks_;
  ValidationStats stats_;
};

/// A sequence checked on its own, without the lattice: one dynamics world in which the parts
/// are placed one by one at their assembled poses; each placement's path and robot motion is
/// swept against the placed parts where they stand at that moment, and the world is settled
/// after each placement, carrying on from where the previous settle left it. Slower than the
/// validator; the two must agree (a test shows it). `check` of the result is null.
SequenceVerdict ReplaySequence(const Scene& scene, const ReplayResult& replay,
                               std::span<const planner::Vertex> sequence,
                               const ValidationOptions& options = {});

}  // namespace asmv::sim
