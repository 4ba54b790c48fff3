#include "sim/stability.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

void CheckPositive(double value, const char* name) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw Error(std::string("stability options: ") + name + " must be positive, got " +
                Shortest(value));
  }
}

double TiltDeg(const Eigen::Isometry3d& X_start, const Eigen::Isometry3d& X_now) {
  const Eigen::Matrix3d R = X_start.linear().transpose() * X_now.linear();
  // The angle from the trace (exact enough for the thresholds, and never NaN from a
  // rounded trace slightly outside [-1, 3]).
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::acos(c) * kDegPerRad;
}

Eigen::AlignedBox3d DefaultWorkspace(const DynamicsWorld& world, const StabilityOptions& options) {
  Eigen::AlignedBox3d box;
  for (RigidBodyId id = 0; id < world.BodyCount(); ++id) {
    if (world.Kind(id) != RigidBodyKind::kKinematic) box.extend(world.Bounds(id));
  }
  box.min().array() -= options.workspace_margin_m;
  box.max().array() += options.workspace_margin_m;
  return box;
}

std::string Quoted(const std::string& name) { return "'" + name + "'"; }

// Collision shapes that overlap deeper than this at the start of a settle are named in the
// cause of its verdict: a convex decomposition's pieces reach into free space by at most
// its concavity threshold (0.05 mm by default), and exact contacts overlap by rounding only
// (the shipped scenes' parts by at most 0.0004 mm), so a deeper overlap is the collision
// model's, and the solver pushes it apart from the first step.
constexpr double kNotedStartOverlapM = 0.05e-3;

// The deepest overlap of each body with another one after the first step of a settle (the
// overlaps it started with), and with which body.
struct StartOverlap {
  double depth_m = 0;
  RigidBodyId with = -1;
};

std::vector<StartOverlap> StartOverlaps(const DynamicsWorld& world) {
  std::vector<StartOverlap> overlaps(world.BodyCount());
  for (const BodyContact& contact : world.Contacts()) {
    const double depth = contact.points.front().depth_m;
    for (const auto& [body, other] : {std::pair{contact.a, contact.b}, {contact.b, contact.a}}) {
      if (depth > overlaps[body].depth_m) overlaps[body] = {depth, other};
    }
  }
  return overlaps;
}

// How fast a body may seem to move over a rest window of `window_s` and still be at rest:
// a body at rest at the window's start that accelerates uniformly at a shows a mean speed
// of a window_s / 2 between the window's halves, and in the `remaining_s` from the window's
// start to the end of the settle it moves a remaining_s^2 / 2 and reaches a remaining_s.
// The largest a keeping both within `budget` (of the threshold not yet used) and
// `rest_speed`; zero when the budget is spent.
double AtRestSpeed(double budget, double rest_speed, double remaining_s, double window_s) {
  if (!(budget > 0)) return 0;
  const double a = std::min(2 * budget / (remaining_s * remaining_s), rest_speed / remaining_s);
  return 0.5 * a * window_s;
}

// The speeds of a body between the mean pose of the older half of its last states `ring`
// and the mean pose of the newer half (the state after n steps at n % ring.size(), n =
// `steps` >= ring.size() - 1): {m/s, rad/s}. Rotations are averaged as rotation vectors from
// the window's first pose (all small while it rests).
std::pair<double, double> HalfWindowSpeeds(const std::vector<RigidBodyState>& ring, size_t steps,
                                           double dt) {
  const size_t count = ring.size();
  const size_t half = count / 2;
  const auto at = [&](size_t j) -> const RigidBodyState& {
    return ring[(steps + 1 + j) % count];  // j = 0: the oldest
  };
  const Eigen::Matrix3d R_first_inv = at(0).X_WP.linear().transpose();
  Eigen::Vector3d p_old = Eigen::Vector3d::Zero(), p_new = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_old = Eigen::Vector3d::Zero(), r_new = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < half; ++j) {
    for (const bool newer : {false, true}) {
      const RigidBodyState& s = at(newer ? count - half + j : j);
      const Eigen::AngleAxisd turn(R_first_inv * s.X_WP.linear());
      (newer ? p_new : p_old) += s.p_WCm;
      (newer ? r_new : r_old) += turn.angle() * turn.axis();
    }
  }
  // Sums of `half` states each, the halves' centres count - half steps apart.
  const double span_s = static_cast<double>(count - half) * dt * static_cast<double>(half);
  return {(p_new - p_old).norm() / span_s, (r_new - r_old).norm() / span_s};
}

// True when body `b`, whose last states are `ring` (as for HalfWindowSpeeds), sleeps or
// rests (StabilityOptions::stop_when_at_rest) with `remaining_s` from the window's start to
// the end of the settle.
bool RestsOverWindow(const std::vector<RigidBodyState>& ring, size_t steps, double dt,
                     const BodyDrift& b, double remaining_s, const StabilityOptions& options) {
  const RigidBodyState& now = ring[steps % ring.size()];
  if (now.sleeping) return true;
  // Slow on average over the window as the verdict measures it (so that it finds the motion
  // died out) ...
  const RigidBodyState& first = ring[(steps + 1) % ring.size()];
  const double window_s = static_cast<double>(ring.size() - 1) * dt;
  if ((now.p_WCm - first.p_WCm).norm() > options.rest_speed_m_s * window_s ||
      TiltDeg(first.X_WP, now.X_WP) * kRadPerDeg > options.rest_angular_speed_rad_s * window_s) {
    return false;
  }
  // ... and between the window's halves too slow to reach a threshold by the end.
  const auto [speed, angular_speed] = HalfWindowSpeeds(ring, steps, dt);
  return speed <= AtRestSpeed(options.max_drift_m - b.max_drift_m, options.rest_speed_m_s,
                              remaining_s, window_s) &&
         angular_speed <= AtRestSpeed((options.max_tilt_deg - b.max_tilt_deg) * kRadPerDeg,
                                      options.rest_angular_speed_rad_s, remaining_s, window_s);
}

// "; its collision shapes started 1.855 mm deep in those of '2', which the settle pushes
// apart" for `body`'s start overlap (its shapes called `shapes`), or nothing when it is
// shallower than kNotedStartOverlapM.
std::string StartOverlapNote(const DynamicsWorld& world, const std::vector<StartOverlap>& overlaps,
                             RigidBodyId body, const std::string& shapes) {
  const StartOverlap& overlap = overlaps[body];
  if (!(overlap.depth_m > kNotedStartOverlapM)) return "";
  return "; " + shapes + " started " + Fixed(overlap.depth_m * kMmPerM, 3) +
         " mm deep in those of " + Quoted(world.Name(overlap.with)) +
         ", which the settle pushes apart";
}

}  // namespace

const char* StabilityVerdictName(StabilityVerdict verdict) {
  switch (verdict) {
    case StabilityVerdict::kStable:
      return "stable";
    case StabilityVerdict::kUnstable:
      return "unstable";
    case StabilityVerdict::kDiverged:
      return "diverged";
  }
  return "?";
}

StabilityResult SettleWorld(DynamicsWorld& world, const StabilityOptions& options) {
  return SettleWorld(world, options, SettleWatch{});
}

StabilityResult SettleWorld(DynamicsWorld& world, const StabilityOptions& options,
                            const SettleWatch& watch) {
  CheckPositive(options.settle_time_s, "settle_time_s");
  CheckPositive(options.max_drift_m, "max_drift_m");
  CheckPositive(options.max_tilt_deg, "max_tilt_deg");
  CheckPositive(options.rest_speed_m_s, "rest_speed_m_s");
  CheckPositive(options.rest_angular_speed_rad_s, "rest_angular_speed_rad_s");
  CheckPositive(options.rest_window_s, "rest_window_s");
  if (!(options.energy_tolerance_height_m >= 0) || !(options.workspace_margin_m >= 0)) {
    throw Error(
        "stability options: energy_tolerance_height_m and workspace_margin_m must not "
        "be negative");
  }

  StabilityResult result;
  result.time_step_s = world.settings().time_step_s;
  std::vector<RigidBodyState> start;
  std::vector<bool> referenced;  // measured from a reference pose, not from the start
  double total_mass_kg = 0;
  for (RigidBodyId id = 0; id < world.BodyCount(); ++id) {
    if (world.Kind(id) != RigidBodyKind::kDynamic) continue;
    BodyDrift drift;
    drift.body = id;
    drift.name = world.Name(id);
    result.bodies.push_back(drift);
    RigidBodyState from = world.State(id);
    referenced.push_back(id < static_cast<int>(watch.X_WP_reference.size()) &&
                         watch.X_WP_reference[id].has_value());
    if (referenced.back()) {
      // The centre of mass where it would be at the reference pose.
      const Eigen::Vector3d p_PCm = from.X_WP.inverse() * from.p_WCm;
      from.X_WP = *watch.X_WP_reference[id];
      from.p_WCm = from.X_WP * p_PCm;
    }
    start.push_back(from);
    total_mass_kg += world.Mass(id);
  }

  DivergenceLimits limits;
  limits.workspace_W =
      options.workspace_W ? *options.workspace_W : DefaultWorkspace(world, options);
  const double g = world.settings().gravity_m_s2.norm();
  const double v = options.rest_speed_m_s;
  limits.max_energy_J = world.MechanicalEnergy() +
                        total_mass_kg * (g * options.energy_tolerance_height_m + 0.5 * v * v);

  const double t0 = world.time_s();
  const double dt = world.settings().time_step_s;
  const auto steps = std::max<std::int64_t>(1, std::llround(options.settle_time_s / dt));
  // Each body's states over the last rest window, a ring: the state after n steps is at
  // n % (window_steps + 1) (the start at every place before they are written).
  const auto window_steps =
      static_cast<size_t>(std::max<std::int64_t>(1, std::llround(options.rest_window_s / dt)));
  const double full_window_s = static_cast<double>(window_steps) * dt;
  std::vector<std::vector<RigidBodyState>> window(result.bodies.size());
  std::vector<StartOverlap> start_overlaps;
  for (size_t i = 0; i < result.bodies.size(); ++i) window[i].assign(window_steps + 1, start[i]);
  for (std::int64_t k = 0; k < steps; ++k) {
    world.Step();
    ++result.steps;
    if (result.steps == 1) start_overlaps = StartOverlaps(world);
    if ((result.divergence = world.CheckDivergence(limits))) break;
    if (watch.after_step) watch.after_step(world);
    for (size_t i = 0; i < result.bodies.size(); ++i) {
      BodyDrift& b = result.bodies[i];
      const RigidBodyState s = world.State(b.body);
      window[i][static_cast<size_t>(result.steps) % (window_steps + 1)] = s;
      b.drift_m = (s.p_WCm - start[i].p_WCm).norm();
      b.tilt_deg = TiltDeg(start[i].X_WP, s.X_WP);
      b.max_drift_m = std::max(b.max_drift_m, b.drift_m);
      b.max_tilt_deg = std::max(b.max_tilt_deg, b.tilt_deg);
      if (!b.moved && (b.drift_m > options.max_drift_m || b.tilt_deg > options.max_tilt_deg)) {
        b.moved = true;
        b.moved_at_s = world.time_s() - t0;
        if (result.first_moved < 0 || b.moved_at_s < result.bodies[result.first_moved].moved_at_s) {
          result.first_moved = static_cast<int>(i);
        }
      }
    }
    if (options.stop_when_asleep && world.AllAsleep()) break;
    // Not before two rest windows: a body that falls asleep (after a rest window below the
    // sleeping thresholds) has done so by then, and a settle that ends asleep ends so.
    if (options.stop_when_at_rest && static_cast<size_t>(result.steps) >= 2 * window_steps) {
      const double remaining_s = options.settle_time_s - (world.time_s() - t0) + full_window_s;
      bool resting = true;
      for (size_t i = 0; i < result.bodies.size() && resting; ++i) {
        resting = RestsOverWindow(window[i], static_cast<size_t>(result.steps), dt,
                                  result.bodies[i], remaining_s, options);
      }
      if (resting) break;
    }
  }
  result.simulated_time_s = world.time_s() - t0;
  result.all_asleep = world.AllAsleep();
  // The window's first state, after (taken - window_steps) steps, or the start when fewer
  // were taken (its place is still unwritten then).
  const size_t taken = static_cast<size_t>(result.steps);
  const double window_s = static_cast<double>(std::min(taken, window_steps)) * dt;
  bool still_moving = false;
  for (size_t i = 0; i < result.bodies.size(); ++i) {
    const RigidBodyState s = world.State(result.bodies[i].body);
    const double speed = s.v_WCm.norm();
    if (result.fastest < 0 || speed > result.max_end_speed_m_s) {
      result.max_end_speed_m_s = speed;
      result.fastest = static_cast<int>(i);
    }
    result.max_end_angular_speed_rad_s =
        std::max(result.max_end_angular_speed_rad_s, s.w_WP.norm());
    const RigidBodyState& before = window[i][(taken + 1) % (window_steps + 1)];
    const double mean_speed = (s.p_WCm - before.p_WCm).norm() / window_s;
    const double mean_angular_speed = TiltDeg(before.X_WP, s.X_WP) * kRadPerDeg / window_s;
    const bool fast_now =
        speed > options.rest_speed_m_s || s.w_WP.norm() > options.rest_angular_speed_rad_s;
    const bool fast_on_average = mean_speed > options.rest_speed_m_s ||
                                 mean_angular_speed > options.rest_angular_speed_rad_s;
    if (s.sleeping) continue;
    result.max_window_speed_m_s = std::max(result.max_window_speed_m_s, mean_speed);
    result.max_window_angular_speed_rad_s =
        std::max(result.max_window_angular_speed_rad_s, mean_angular_speed);
    still_moving = still_moving || (fast_now && fast_on_average);
  }

  const std::string at = " after " + Fixed(result.simulated_time_s, 3) + " s";
  if (result.divergence) {
    result.verdict = StabilityVerdict::kDiverged;
    result.cause = "the simulation diverged" + at + " (time step " + Shortest(result.time_step_s) +
                   " s): " + result.divergence->description;
    RigidBodyId deepest = 0;
    for (RigidBodyId id = 0; id < world.BodyCount(); ++id) {
      // A part, never the table: only dynamic bodies are pushed apart.
      if (world.Kind(id) != RigidBodyKind::kDynamic) continue;
      if (world.Kind(deepest) != RigidBodyKind::kDynamic ||
          start_overlaps[id].depth_m > start_overlaps[deepest].depth_m) {
        deepest = id;
      }
    }
    result.cause += StartOverlapNote(world, start_overlaps, deepest,
                                     "the collision shapes of " + Quoted(world.Name(deepest)));
  } else if (result.first_moved >= 0) {
    const BodyDrift& b = result.bodies[result.first_moved];
    result.verdict = StabilityVerdict::kUnstable;
    result.cause = Quoted(b.name) + " moved first, at " + Fixed(b.moved_at_s, 3) +
                   " s, and ended " + Fixed(b.drift_m * kMmPerM, 3) + " mm and " +
                   Fixed(b.tilt_deg, 3) + " deg from its " +
                   (referenced[result.first_moved] ? watch.reference_name : std::string("start"));
    result.cause += StartOverlapNote(world, start_overlaps, b.body, "its collision shapes");
  } else if (still_moving) {
    result.verdict = StabilityVerdict::kUnstable;
    result.cause = "the motion had not died out" + at + ": speeds up to " +
                   Significant(result.max_end_speed_m_s, 3) + " m/s and " +
                   Significant(result.max_end_angular_speed_rad_s, 3) + " rad/s (fastest " +
                   Quoted(result.bodies[result.fastest].name) + "), " +
                   Significant(result.max_window_speed_m_s, 3) + " m/s and " +
                   Significant(result.max_window_angular_speed_rad_s, 3) + " rad/s over the last " +
                   Shortest(window_s) + " s";
  }
  return result;
}

StabilityResult Settle(const std::vector<StaticBodySpec>& statics,
                       const std::vector<DynamicBodySpec>& bodies,
                       const StabilityOptions& options) {
  DynamicsWorld world(options.dynamics);
  for (const StaticBodySpec& s : statics) world.AddStaticBody(s);
  for (const DynamicBodySpec& b : bodies) world.AddDynamicBody(b);
  return SettleWorld(world, options);
}

}  // namespace asmv::sim
