#pragma once
// One assembly sequence replayed with dynamics on, in one world, task after task: the robot's
// moving links, kinematic bodies, driven along the task's joint path; the part, entering the
// world at its grasp pose, held at the TCP by a grasp; released at the release sample and
// snapped onto its assembled pose (the alignment completion); then the world settled under
// gravity with the arm standing at its last sample. What happened comes back per task
// (grasp, the contacts that began while carrying, release, snap, settle) and as records of
// the joints and of every part's pose over time, for reports, pictures and robot programs.
//
// Parts not yet placed are not in the world: their taught start poses on the table would
// stand in the way of other orders' paths. docs/physics.md ("Dynamic replay") gives the
// choices made and what agrees with validation (sim/validation.h).
//
// Frames: W world, P part, G TCP. Units SI. Times are simulated time from the start of the
// replay, unless said to be trace time (the task's CSV).

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "planner/part_index.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/stability.h"

namespace asmv::sim {

/// Settings of a dynamic replay.
struct DynamicReplayOptions {
  /// The world's time step and gravity, and the settle after each release (thresholds
  /// against the assembled poses); StabilityOptionsFor(scene) when unset.
  std::optional<StabilityOptions> stability;
  /// Records per second of simulated time, at the times k / rate (k = 0, 1, ...). Unset: at
  /// the trace's own samples while a part is carried, and at the trace's mean sample rate
  /// from the release on while the world settles. Either way one more record ends the run.
  std::optional<double> record_rate_hz;
};

/// A pair of bodies that began touching while a part was carried.
struct ReplayContact {
  std::string moving;  ///< the carried part's id, or a robot link's name
  std::string other;   ///< kWorkstationName or a placed part's id (robot links touch parts only)
  bool robot = false;  ///< `moving` is a robot link
  double time_s = 0;   ///< end of the step it began in
  int sample = 0;      ///< the trace sample (of the task's CSV) last passed by then
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< its deepest point then, m
  double depth_m = 0;                                 ///< overlap there, m (0: touching)
  double max_depth_m = 0;  ///< largest overlap of the pair until the release, m
};

/// One task of the sequence as the dynamics made it.
struct DynamicTask {
  int step = 0;             ///< position in the sequence, from 0
  planner::Vertex task{0};  ///< the replay task (vertex k: ReplayResult::tasks[k])
  std::string part;         ///< its part's id
  int grasp_sample = 0;     ///< trace sample (of the task's CSV) of the grasp
  double grasp_time_s = 0;  ///< when the part entered the world, held
  /// The first touch of each pair of the carried part or a robot link with another body
  /// during the carry, by time, then moving, then other. The part resting on the workstation
  /// where it is picked up counts once it has lifted off and touches again.
  std::vector<ReplayContact> contacts;
  int release_sample = 0;     ///< trace sample of the release
  double release_time_s = 0;  ///< when the grasp was released
  /// Where the carried part was at the release, before the snap (the grasp is soft).
  Eigen::Isometry3d X_WP_release = Eigen::Isometry3d::Identity();
  double snap_distance_m = 0;  ///< from X_WP_release to the assembled pose, origins, m
  double snap_angle_rad = 0;   ///< rotation between them, rad
  /// Largest distance and angle during the carry between the part and where the TCP holds it
  /// (the TCP pose times the part-in-TCP pose at the grasp), m and rad.
  double max_hold_error_m = 0;
  double max_hold_error_rad = 0;
  /// The settle after the snap, of every part in the world (id order = entering order),
  /// drift and tilt measured from their assembled poses.
  StabilityResult settle;
  double settle_end_s = 0;  ///< when the settle ended (the next task's grasp)
};

/// The joints and the parts' poses at one time.
struct ReplayRecord {
  double time_s = 0;
  int step = 0;  ///< the task going on (carrying or settling), its position in the sequence
  /// Joint values then, the chain's (rad or m; empty without a robot). At a trace sample,
  /// exactly the kinematic replay's TaskReplay::q of that sample.
  Eigen::VectorXd q;
  /// Every part in the world then, those of steps 0..step in that order. Between physics
  /// steps, interpolated (position linearly, rotation by slerp) between the two steps.
  std::vector<Eigen::Isometry3d> X_WP;
};

/// A dynamic replay of one sequence.
struct DynamicReplayResult {
  std::vector<planner::Vertex> sequence;
  /// The chain's joint names (the columns of the joint records); empty without a robot.
  std::vector<std::string> joint_names;
  bool robot = false;  ///< the robot's links were in the world; otherwise the parts moved alone
  double time_step_s = 0;
  /// One per task done, in sequence order: fewer than the sequence when `stopped`.
  std::vector<DynamicTask> tasks;
  /// A settle diverged: the world has no state worth carrying on from, the replay stopped.
  bool stopped = false;
  std::vector<ReplayRecord> records;  ///< by time
  std::int64_t steps = 0;             ///< physics steps
  double simulated_time_s = 0;
};

/// Replays `sequence` (each task of `replay` once, in any order) with dynamics in a world made
/// from `scene`. `replay` is the kinematic replay of the scene (RunPlanPipeline's, with
/// every task reached). A settle that is not stable is reported and the replay goes on;
/// after a diverged one it stops. Deterministic: the same inputs give the same result, bit
/// for bit. Throws asmv::Error for a sequence that names a task twice, misses one or names
/// one out of range, and for a record rate that is not a positive number; as DynamicsWorld
/// and SettleWorld do for bad bodies or settings.
DynamicReplayResult ReplayWithDynamics(const Scene& scene, const ReplayResult& replay,
                                       std::span<const planner::Vertex> sequence,
                                       const DynamicReplayOptions& options = {});

}  // namespace asmv::sim
