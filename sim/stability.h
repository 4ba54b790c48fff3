#pragma once
// Stability of a set of bodies under gravity: settle them from their assembled poses in a
// dynamics world and say whether they stayed put.
//
// Every dynamic body is compared with its pose at the start: its drift is how far its
// centre of mass moved (m), its tilt the angle of its rotation since (deg). A body moved
// when either exceeded its threshold at any step. The verdict is `stable` when no body
// moved and the motion has died out by the end (every body asleep, or slower than the
// rest speeds), `unstable` otherwise, and `diverged` when the simulation itself failed
// (non-finite state, energy gained, a body thrown out of the workspace): a diverged
// simulation is never reported as stable.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/bullet/dynamics_world.h"

namespace asmv::sim {

/// Outcome of a settle.
enum class StabilityVerdict { kStable, kUnstable, kDiverged };

/// "stable", "unstable", "diverged".
const char* StabilityVerdictName(StabilityVerdict verdict);

/// Settings of a settle (documented defaults).
struct StabilityOptions {
  /// The world's time step and gravity, for Settle(); SettleWorld() uses its world's.
  DynamicsSettings dynamics;
  /// Simulated time to settle for, s.
  double settle_time_s = 1.0;
  /// Stop as soon as every dynamic body sleeps (nothing can move any more).
  bool stop_when_asleep = true;
  /// Stop as soon as every dynamic body rests, once two rest windows have passed (a body
  /// that falls asleep has done so by then): it sleeps, or its mean pose over the newer half
  /// of the last `rest_window_s` is so close to its mean pose over the older half that even
  /// a body starting from rest at the window's start with the constant acceleration this
  /// shows would stay within the drift and tilt thresholds (what it has left of them) and
  /// under the rest speeds until `settle_time_s` is over, and it is slow on average over
  /// the window as the verdict measures it. Stopping then gives the verdict the whole
  /// settle time would. The means take out the step-to-step tremble of a part hanging below
  /// its support (a pendulum on its pin never sleeps), which moves it nowhere
  /// (docs/physics.md).
  bool stop_when_at_rest = true;
  /// A body moved when its centre of mass drifted more than this from the start, m.
  double max_drift_m = 1e-3;
  /// A body moved when it turned more than this from the start, deg.
  double max_tilt_deg = 1.0;
  /// The motion has died out when every body is asleep or slower than these at the end:
  /// its centre of mass, m/s, and its rotation, rad/s. At 1 mm/s a body would need the
  /// whole settle time to drift the 1 mm threshold.
  double rest_speed_m_s = 1e-3;
  double rest_angular_speed_rad_s = 1e-2;
  /// ... where a body still moves when it is faster than a rest speed both at the last
  /// step and on average over the last `rest_window_s` of the settle (the distance its
  /// centre of mass moved, or the angle it turned, divided by the window; the whole settle
  /// when it is shorter). Contacts that carry a part hanging below them (a pendulum on its
  /// pin) pass its weight between their points from one step to the next, which gives it
  /// speeds above the rest speeds that reverse every few steps and move it nowhere. The
  /// window is as long as a body must stay slow to fall asleep.
  double rest_window_s = 0.1;
  /// The box every centre of mass must stay in (W, m). Unset: the workstation box, i.e.
  /// the box around the static bodies and the dynamic bodies at the start, grown by
  /// `workspace_margin_m` on every side. A body below the workstation has passed through
  /// it (a step too long for its speed), or fallen off it.
  std::optional<Eigen::AlignedBox3d> workspace_W;
  double workspace_margin_m = 0.1;
  /// The energy allowance: the mechanical energy may exceed its start value by at most
  /// the energy of lifting every body by this height and setting it moving at the rest
  /// speed. Without driven bodies a settle can only lose energy; pushing overlapping
  /// bodies apart is the one way it gains some.
  double energy_tolerance_height_m = 1e-3;
};

/// How one dynamic body moved.
struct BodyDrift {
  RigidBodyId body = -1;
  std::string name;
  double drift_m = 0;   ///< centre of mass from its start, at the end, m
  double tilt_deg = 0;  ///< rotation from the start pose, at the end, deg
  /// Largest drift and tilt over the whole settle.
  double max_drift_m = 0;
  double max_tilt_deg = 0;
  bool moved = false;     ///< exceeded a threshold at some step
  double moved_at_s = 0;  ///< time of the first step it exceeded one (when moved)
};

/// What a settle found.
struct StabilityResult {
  StabilityVerdict verdict = StabilityVerdict::kStable;
  /// One sentence: why the verdict (for unstable and diverged), empty for stable. When the
  /// body that moved first (for diverged, the body overlapping deepest) started overlapping
  /// another body deeper than 0.05 mm, the sentence names that overlap: the collision model's,
  /// which the solver pushes apart (docs/physics.md, "Overlaps at the start").
  std::string cause;
  /// The dynamic bodies in id order.
  std::vector<BodyDrift> bodies;
  /// Index in `bodies` of the body that moved first (ties: the lower index), or -1.
  int first_moved = -1;
  /// Largest linear (centre of mass) and angular speed of any body at the end, and the
  /// index in `bodies` of the body with the largest linear speed (-1 when none).
  double max_end_speed_m_s = 0;
  double max_end_angular_speed_rad_s = 0;
  int fastest = -1;
  /// Largest mean linear and angular speed over the last rest window
  /// (StabilityOptions::rest_window_s) of any body awake at the end, m/s and rad/s.
  double max_window_speed_m_s = 0;
  double max_window_angular_speed_rad_s = 0;
  bool all_asleep = false;  ///< every dynamic body sleeps at the end
  double simulated_time_s = 0;
  std::int64_t steps = 0;
  /// The settings the settle ran with, for the report of a diverged simulation.
  double time_step_s = 0;
  /// The divergence, when the verdict is diverged.
  std::optional<Divergence> divergence;
};

/// Settles the dynamic bodies of `world` from their present poses (taken as the start):
/// steps until `options.settle_time_s` has been simulated, until everything sleeps (with
/// stop_when_asleep) or rests (with stop_when_at_rest), or until the simulation diverges.
/// Kinematic bodies are not moved.
/// Throws asmv::Error for a non-positive settle time or threshold.
StabilityResult SettleWorld(DynamicsWorld& world, const StabilityOptions& options = {});

/// What a settle inside a longer simulation measures against, and who watches it step by
/// step (a replay that records the world while it settles).
struct SettleWatch {
  /// By body id: the pose to measure a dynamic body's drift and tilt from (its assembled
  /// pose, say, when it may have been pushed before the settle); a body without one, or past
  /// the end, is measured from its pose at the start. A body already past a threshold counts
  /// as moved at the first step.
  std::vector<std::optional<Eigen::Isometry3d>> X_WP_reference;
  /// What the reference poses are, for the cause: "... ended 2 mm and 1 deg from its
  /// <reference_name>".
  std::string reference_name = "reference pose";
  /// Called after every step that did not diverge, with the world.
  std::function<void(const DynamicsWorld&)> after_step;
};

/// SettleWorld with drift and tilt measured from `watch.X_WP_reference` and
/// `watch.after_step` called after each step. Same verdict rules and errors.
StabilityResult SettleWorld(DynamicsWorld& world, const StabilityOptions& options,
                            const SettleWatch& watch);

/// Settles `bodies` at their poses on `statics` (the workstation) in a fresh world made
/// with `options.dynamics`. Throws asmv::Error as DynamicsWorld and SettleWorld do.
StabilityResult Settle(const std::vector<StaticBodySpec>& statics,
                       const std::vector<DynamicBodySpec>& bodies,
                       const StabilityOptions& options = {});

}  // namespace asmv::sim
