#pragma once
// Swept convex casts of each taught task against the other parts at their final poses:
// where the part's path, and each moving robot link's path, first overlaps each part. The
// precedence oracle asks about later parts only; validation about every other part (in
// another order than the taught one, any part may already be in place).

#include <Eigen/Geometry>

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "planner/oracle.h"
#include "sim/replay.h"
#include "sim/scene.h"

namespace asmv::sim {

struct PairSweepOptions {
  /// Sweep the robot's moving links too (not only the carried part).
  bool robot = false;
  /// Only the parts taught after the task's part (the oracle's question); otherwise every
  /// other part.
  bool later_parts_only = true;
  /// Worker threads, each with a collision world of its own (0: hardware threads). The
  /// result does not depend on it.
  int threads = 0;
};

/// First overlaps, keyed (i, j) by task indices (task i moving, part of task j in place).
struct PairSweeps {
  std::map<std::pair<int, int>, planner::SweepHit> part;   ///< task i's part through part j
  std::map<std::pair<int, int>, planner::SweepHit> robot;  ///< the earliest over the links
  long casts = 0;  ///< convex casts made
  int sweeps = 0;  ///< paths swept
  bool with_robot = false;        ///< made with PairSweepOptions::robot
  bool later_parts_only = false;  ///< made with PairSweepOptions::later_parts_only
};

/// Sweeps every task of `replay` (taught order) against the other parts of `scene` at their
/// final poses. Contacts no deeper than the scene's touch tolerance do not count.
PairSweeps SweepPairs(const Scene& scene, const ReplayResult& replay,
                      const PairSweepOptions& options = {});

/// First overlaps of task `task`'s motion (its part, and with `robot` the moving links)
/// with the parts given poses in `X_WP_present` (one per task; nullopt: not in place), keyed
/// by task index; `sweeps` and `casts` count what was made. For replays where parts stand
/// where settling left them, not at their final poses.
PairSweeps SweepTaskAgainst(const Scene& scene, const ReplayResult& replay, int task,
                            const std::vector<std::optional<Eigen::Isometry3d>>& X_WP_present,
                            bool robot);

}  // namespace asmv::sim
