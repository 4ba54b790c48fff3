#pragma once
// The precedence oracle from geometry: mates found at release, and swept convex casts of
// each taught motion against the parts at their final poses.
//
// PC(Pi, Pj) holds directly when
//   (a) mate: Pj was snapped onto a reference frame of Pi (i = 0: of the workstation);
//   (b) part-sweep: Pi's swept path, from grasp to final pose, passes through Pj at Pj's
//       final pose deeper than the touch tolerance (Pi could not be inserted once Pj is in
//       place);
//   (c) robot-sweep (when enabled): a moving robot link (arm or gripper) passes through Pj's
//       final pose during Pi's task.
// The first that holds is the answer; its evidence (the frames, or the sample, time,
// contact point and depth of the sweep) comes with it.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "planner/oracle.h"
#include "sim/pair_sweeps.h"
#include "sim/replay.h"
#include "sim/scene.h"

namespace asmv::sim {

struct SweepOracleOptions {
  bool robot_sweeps = false;  ///< also (c)
  /// Worker threads for the sweeps, each with a world of its own (0: hardware threads).
  /// The answers do not depend on it.
  int threads = 0;
};

/// Implements planner::GeometricOracle over a replay. All sweeps are made on construction
/// (one per taught task, and one per task and robot link with robot sweeps), in parallel; the
/// oracle then keeps the answers and each task's part and mates, and refers to neither
/// `scene` nor `replay` (either may be a temporary).
class SweepOracle : public planner::GeometricOracle {
 public:
  SweepOracle(const Scene& scene, const ReplayResult& replay, const SweepOracleOptions& options = {});
  /// The oracle over sweeps made already (SweepPairs), of every task against at least every
  /// later part, with the robot's links when `robot_sweeps`. The first hit of a part does not
  /// depend on which other parts a path was swept against: the answers are those of the
  /// oracle's own sweeps. casts() and sweeps() count those of `sweeps`.
  SweepOracle(const ReplayResult& replay, const PairSweeps& sweeps, bool robot_sweeps);

  planner::DirectAnswer Check(planner::PartIndex i, planner::PartIndex j) override;

  /// Number of convex casts made (for reports and benchmarks).
  long casts() const { return casts_; }
  /// Number of sweeps made (paths swept against every later part).
  int sweeps() const { return sweeps_; }

 private:
  // What Check needs of each task (taught order).
  struct TaskMates {
    std::string part;
    std::vector<Mate> mates;
  };
  std::vector<TaskMates> tasks_;
  // First hit of Pj by Pi's motion (part) or by a robot link during Pi's task, keyed (i, j).
  std::map<std::pair<planner::PartIndex, planner::PartIndex>, planner::SweepHit> part_hits_;
  std::map<std::pair<planner::PartIndex, planner::PartIndex>, planner::SweepHit> robot_hits_;
  bool robot_sweeps_ = false;
  long casts_ = 0;
  int sweeps_ = 0;
};

}  // namespace asmv::sim
