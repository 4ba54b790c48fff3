#include "sim/dynamic_replay.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "sim/alignment.h"
#include "sim/bullet/dynamics_world.h"
#include "sim/validation.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

// Times this close are the same instant: far below any time step, far above the rounding
// of sums of steps.
constexpr double kSameTime_s = 1e-9;

Eigen::Isometry3d Between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double f) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = a.translation() + f * (b.translation() - a.translation());
  X.linear() = Eigen::Quaterniond(a.linear())
                   .slerp(f, Eigen::Quaterniond(b.linear()))
                   .normalized()
                   .toRotationMatrix();
  return X;
}

double AngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

// Throws unless `sequence` names every task of `replay` once.
void CheckSequence(const ReplayResult& replay, std::span<const planner::Vertex> sequence) {
  const int n = static_cast<int>(replay.tasks.size());
  std::vector<bool> seen(n, false);
  for (planner::Vertex v : sequence) {
    if (v.value() < 0 || v.value() >= n) {
      throw Error("dynamic replay: sequence names task " + std::to_string(v.value()) +
                  ", but the replay has " + std::to_string(n) + " tasks");
    }
    if (seen[v.value()]) {
      throw Error("dynamic replay: sequence names " + replay.tasks[v.value()].part + " twice");
    }
    seen[v.value()] = true;
  }
  for (int k = 0; k < n; ++k) {
    if (!seen[k]) throw Error("dynamic replay: sequence misses " + replay.tasks[k].part);
  }
}

// The trace's mean sample rate over every task's carry, Hz (0 when no task has two samples).
double TraceRate(const ReplayResult& replay) {
  double duration = 0;
  long intervals = 0;
  for (const TaskReplay& task : replay.tasks) {
    const int release = static_cast<int>(task.time_s.size()) - 2;
    if (release <= 0) continue;
    duration += task.time_s[release] - task.time_s[0];
    intervals += release;
  }
  return duration > 0 ? intervals / duration : 0;
}

// The bodies that move with the arm: the robot's links (empty without a robot) and the TCP,
// a frame that collides with nothing and holds the grasp.
struct ArmBodies {
  std::vector<RigidBodyId> links;  // by ReplayRobot::links
  RigidBodyId tcp = -1;
};

// A task's motion by trace time tau: the joint path interpolated linearly between samples
// (the TCP where the chain puts it), or without a robot the taught TCP poses interpolated.
class TaskMotion {
 public:
  TaskMotion(const TaskReplay& task, const std::optional<ReplayRobot>& robot)
      : task_(task),
        robot_(robot ? &*robot : nullptr),
        release_(static_cast<int>(task.X_WP.size()) - 2) {
    ASMV_CHECK(release_ >= 0 && task.time_s.size() == task.X_WP.size());
    ASMV_CHECK(!robot_ || task.q.size() == task.X_WP.size());
  }

  int release() const { return release_; }
  double start_s() const { return task_.time_s[0]; }
  double release_s() const { return task_.time_s[release_]; }
  /// The path index of the last sample at or before tau.
  int SampleAt(double tau) const {
    const auto end = task_.time_s.begin() + release_ + 1;
    const int s =
        static_cast<int>(std::upper_bound(task_.time_s.begin(), end, tau) - task_.time_s.begin()) -
        1;
    return std::clamp(s, 0, release_);
  }
  Eigen::VectorXd Q(double tau) const {
    if (!robot_) return {};
    const auto [s, f] = Segment(tau);
    if (f == 0) return task_.q[s];
    if (f == 1) return task_.q[s + 1];
    return task_.q[s] + f * (task_.q[s + 1] - task_.q[s]);
  }
  /// Moves the arm's bodies to trace time tau: over the next step (SetKinematicPose), or at
  /// once and at rest (`jump`). Returns the TCP pose X_WG.
  Eigen::Isometry3d Place(DynamicsWorld& world, const ArmBodies& arm, double tau, bool jump) const {
    const auto move = [&](RigidBodyId id, const Eigen::Isometry3d& X) {
      jump ? world.SetPose(id, X) : world.SetKinematicPose(id, X);
    };
    Eigen::Isometry3d X_WG;
    if (robot_) {
      const Eigen::VectorXd q = Q(tau);
      const std::vector<Eigen::Isometry3d> X_WL =
          RobotLinkPoses(*robot_, q, task_.finger_opening_m);
      for (size_t l = 0; l < robot_->links.size(); ++l) move(arm.links[l], X_WL[l]);
      X_WG = robot_->X_WR * robot_->chain->Pose(q);
    } else {
      const auto [s, f] = Segment(tau);
      const Eigen::Isometry3d X_WP =
          release_ == 0 ? task_.X_WP[0] : Between(task_.X_WP[s], task_.X_WP[s + 1], f);
      X_WG = X_WP * task_.X_GP.inverse();
    }
    move(arm.tcp, X_WG);
    return X_WG;
  }

 private:
  // The interval [s, s + 1] of path samples holding tau and the fraction of it at tau.
  std::pair<int, double> Segment(double tau) const {
    if (release_ == 0) return {0, 0.0};
    const int s = std::min(SampleAt(tau), release_ - 1);
    const double span = task_.time_s[s + 1] - task_.time_s[s];
    return {s, std::clamp((tau - task_.time_s[s]) / span, 0.0, 1.0)};
  }

  const TaskReplay& task_;
  const ReplayRobot* robot_;
  int release_;
};

// Writes the records: each due time is taken between the states before and after the step
// that passes it.
class Recorder {
 public:
  Recorder(std::optional<double> rate_hz, double trace_rate_hz, double time_step_s,
           std::vector<ReplayRecord>& out)
      : rate_hz_(rate_hz), out_(out) {
    settle_period_s_ = trace_rate_hz > 0 ? 1.0 / trace_rate_hz : time_step_s;
  }

  // A carry from simulated time `start_s`: without a rate, its records are the trace
  // samples up to the release, with the joint path's values there exactly.
  void BeginCarry(int step, double start_s, const TaskMotion& motion, const TaskReplay& task) {
    step_ = step;
    q_at_ = [&motion, start_s](double t) {
      return motion.Q(std::min(motion.start_s() + (t - start_s), motion.release_s()));
    };
    samples_.clear();
    next_sample_ = 0;
    if (rate_hz_) return;
    for (int s = 0; s <= motion.release(); ++s) {
      samples_.push_back({start_s + (task.time_s[s] - task.time_s[0]),
                          task.q.empty() ? Eigen::VectorXd() : task.q[s]});
    }
  }
  // A settle from `start_s` with the arm standing at `q`.
  void BeginSettle(int step, double start_s, const Eigen::VectorXd& q) {
    step_ = step;
    q_at_ = [q](double) { return q; };
    samples_.clear();
    next_sample_ = 0;
    settle_start_s_ = start_s;
    settle_index_ = 1;
  }
  // The parts went from `before` at t_before to `now` at t_now (the same time at the start of
  // a carry): every record due by t_now.
  void Advance(double t_before, const std::vector<Eigen::Isometry3d>& before, double t_now,
               const std::vector<Eigen::Isometry3d>& now) {
    for (;;) {
      const std::optional<double> due = Due();
      if (!due || *due > t_now + kSameTime_s) return;
      if (*due > last_s_ + kSameTime_s) {
        ReplayRecord record;
        record.time_s = *due;
        record.step = step_;
        record.q = next_sample_ < samples_.size() ? samples_[next_sample_].q : q_at_(*due);
        if (std::abs(*due - t_now) <= kSameTime_s) {
          record.X_WP = now;
        } else {
          const double f = std::clamp((*due - t_before) / (t_now - t_before), 0.0, 1.0);
          for (size_t k = 0; k < now.size(); ++k)
            record.X_WP.push_back(Between(before[k], now[k], f));
        }
        out_.push_back(std::move(record));
        last_s_ = *due;
      }
      Consume();
    }
  }
  // The last record, at the end of the run, unless one was just made.
  void Finish(double t, const std::vector<Eigen::Isometry3d>& now) {
    if (t <= last_s_ + kSameTime_s) return;
    out_.push_back({t, step_, q_at_(t), now});
    last_s_ = t;
  }

 private:
  struct Sample {
    double time_s;
    Eigen::VectorXd q;
  };

  std::optional<double> Due() const {
    if (rate_hz_) return static_cast<double>(grid_index_) / *rate_hz_;
    if (next_sample_ < samples_.size()) return samples_[next_sample_].time_s;
    if (!samples_.empty() || settle_index_ == 0) return std::nullopt;  // the carry's are done
    return settle_start_s_ + static_cast<double>(settle_index_) * settle_period_s_;
  }
  void Consume() {
    if (rate_hz_) {
      ++grid_index_;
    } else if (next_sample_ < samples_.size()) {
      ++next_sample_;
    } else {
      ++settle_index_;
    }
  }

  std::optional<double> rate_hz_;
  std::vector<ReplayRecord>& out_;
  double settle_period_s_ = 0;
  int step_ = 0;
  std::function<Eigen::VectorXd(double)> q_at_ = [](double) { return Eigen::VectorXd(); };
  std::vector<Sample> samples_;
  size_t next_sample_ = 0;
  double settle_start_s_ = 0;
  long settle_index_ = 0;  // 0: not settling
  long grid_index_ = 0;
  double last_s_ = -std::numeric_limits<double>::infinity();
};

// The contacts of the carried part and the robot links during one carry: the first touch of
// each pair, and its deepest overlap until the release.
class ContactLog {
 public:
  ContactLog(const DynamicsWorld& world, RigidBodyId part, RigidBodyId workstation,
             const std::set<RigidBodyId>& links)
      : world_(world), part_(part), workstation_(workstation), links_(links) {}

  void AfterStep(bool first_step, double time_s, int sample) {
    std::set<std::pair<int, int>> touching;
    for (const BodyContact& c : world_.Contacts()) {
      const bool with_part = c.a == part_ || c.b == part_;
      const bool with_link = links_.count(c.a) || links_.count(c.b);
      if (!with_part && !with_link) continue;
      const std::pair<int, int> pair{c.a, c.b};
      touching.insert(pair);
      // Picked up from the workstation: not a contact until it has lifted off.
      if (first_step && with_part && (c.a == workstation_ || c.b == workstation_)) {
        resting_.insert(pair);
      }
      if (resting_.count(pair)) continue;
      const ContactPoint& deepest = c.points.front();
      if (const auto it = index_.find(pair); it != index_.end()) {
        contacts_[it->second].max_depth_m =
            std::max(contacts_[it->second].max_depth_m, deepest.depth_m);
        continue;
      }
      const RigidBodyId moving = with_part ? part_ : (links_.count(c.a) ? c.a : c.b);
      const RigidBodyId other = moving == c.a ? c.b : c.a;
      ReplayContact contact;
      contact.moving = world_.Name(moving);
      contact.other = world_.Name(other);
      contact.robot = !with_part;
      contact.time_s = time_s;
      contact.sample = sample;
      contact.point_W = deepest.point_W;
      contact.depth_m = deepest.depth_m;
      contact.max_depth_m = deepest.depth_m;
      index_[pair] = contacts_.size();
      contacts_.push_back(std::move(contact));
    }
    std::erase_if(resting_, [&](const std::pair<int, int>& pair) { return !touching.count(pair); });
  }

  std::vector<ReplayContact> Take() {
    std::stable_sort(
        contacts_.begin(), contacts_.end(), [](const ReplayContact& a, const ReplayContact& b) {
          return std::tie(a.time_s, a.moving, a.other) < std::tie(b.time_s, b.moving, b.other);
        });
    return std::move(contacts_);
  }

 private:
  const DynamicsWorld& world_;
  RigidBodyId part_, workstation_;
  const std::set<RigidBodyId>& links_;
  std::set<std::pair<int, int>> resting_;
  std::map<std::pair<int, int>, size_t> index_;
  std::vector<ReplayContact> contacts_;
};

}  // namespace

DynamicReplayResult ReplayWithDynamics(const Scene& scene, const ReplayResult& replay,
                                       std::span<const planner::Vertex> sequence,
                                       const DynamicReplayOptions& options) {
  CheckSequence(replay, sequence);
  if (options.record_rate_hz &&
      !(*options.record_rate_hz > 0 && std::isfinite(*options.record_rate_hz))) {
    throw Error("dynamic replay: the record rate must be a positive number, got " +
                Shortest(*options.record_rate_hz) + " Hz");
  }
  const StabilityOptions stability =
      options.stability ? *options.stability : StabilityOptionsFor(scene);
  DynamicReplayResult result;
  result.sequence.assign(sequence.begin(), sequence.end());
  result.robot = replay.robot.has_value();
  if (replay.robot) result.joint_names = replay.robot->chain->joint_names();
  if (sequence.empty()) return result;

  DynamicsWorld world(stability.dynamics);
  result.time_step_s = world.settings().time_step_s;
  const double dt = result.time_step_s;
  const RigidBodyId workstation = world.AddStaticBody(WorkstationBody(scene));

  // The arm at the first task's grasp configuration.
  ArmBodies arm;
  std::set<RigidBodyId> links;
  const TaskReplay& first = replay.tasks[sequence[0].value()];
  if (replay.robot) {
    const std::vector<Eigen::Isometry3d> X_WL =
        RobotLinkPoses(*replay.robot, first.q[0], first.finger_opening_m);
    for (size_t l = 0; l < replay.robot->links.size(); ++l) {
      const ReplayRobot::MovingLink& link = replay.robot->links[l];
      arm.links.push_back(world.AddKinematicBody(link.name, link.shapes_L, X_WL[l]));
      links.insert(arm.links.back());
    }
  }
  arm.tcp = world.AddKinematicBody(replay.robot ? replay.robot->chain->tip_link() : "tcp", {},
                                   Eigen::Isometry3d::Identity());

  std::vector<RigidBodyId> parts;  // in the world, in the order they entered
  const auto poses = [&parts](const DynamicsWorld& w) {
    std::vector<Eigen::Isometry3d> X_WP;
    for (RigidBodyId id : parts) X_WP.push_back(w.State(id).X_WP);
    return X_WP;
  };
  std::vector<std::optional<Eigen::Isometry3d>> assembled;  // by body id
  Recorder recorder(options.record_rate_hz, TraceRate(replay), dt, result.records);
  std::optional<RigidBodyId> released;  // the last part released, apart from the links
  Eigen::VectorXd q_hold;

  for (size_t step = 0; step < sequence.size(); ++step) {
    const planner::Vertex vertex = sequence[step];
    const TaskReplay& task = replay.tasks[vertex.value()];
    const TaskMotion motion(task, replay.robot);
    // The trace teaches no motion between tasks: the arm is set at the grasp configuration.
    const Eigen::Isometry3d X_WG0 = motion.Place(world, arm, motion.start_s(), /*jump=*/true);
    if (released) {
      for (RigidBodyId link : arm.links) world.SetPairCollision(*released, link, true);
    }
    // The part enters at its grasp pose, held at the TCP. The robot's links do not collide
    // with it (the fingers hold it: closed inside it, or open to the task's finger opening
    // with the pads on it, as in the kinematic replay).
    DynamicBodySpec body = AssembledPartBody(scene, replay, vertex);
    body.X_WP = task.X_WP[0];
    const RigidBodyId part = world.AddDynamicBody(body);
    for (RigidBodyId link : arm.links) world.SetPairCollision(part, link, false);
    parts.push_back(part);
    assembled.resize(world.BodyCount());
    const Eigen::Isometry3d X_GP = X_WG0.inverse() * task.X_WP[0];
    const GraspId grasp = world.Grasp(part, arm.tcp);

    DynamicTask done;
    done.step = static_cast<int>(step);
    done.task = vertex;
    done.part = task.part;
    done.grasp_sample = task.first_sample;
    done.grasp_time_s = world.time_s();
    const double carry_start = world.time_s();
    recorder.BeginCarry(done.step, carry_start, motion, task);
    std::vector<Eigen::Isometry3d> before = poses(world);
    recorder.Advance(carry_start, before, carry_start, before);

    // The carry: one physics step at a time, the joints at the trace time of the step's end.
    const double duration = motion.release_s() - motion.start_s();
    const long steps =
        duration > 0 ? static_cast<long>(std::ceil(duration / dt - kSameTime_s / dt)) : 0;
    ContactLog contacts(world, part, workstation, links);
    for (long j = 1; j <= steps; ++j) {
      const double tau = j == steps ? motion.release_s() : motion.start_s() + j * dt;
      const Eigen::Isometry3d X_WG = motion.Place(world, arm, tau, /*jump=*/false);
      const double t_before = world.time_s();
      world.Step();
      std::vector<Eigen::Isometry3d> now = poses(world);
      recorder.Advance(t_before, before, world.time_s(), now);
      before = std::move(now);
      contacts.AfterStep(j == 1, world.time_s(), task.first_sample + motion.SampleAt(tau));
      const Eigen::Isometry3d X_WP = world.State(part).X_WP;
      const Eigen::Isometry3d X_WP_held = X_WG * X_GP;
      done.max_hold_error_m =
          std::max(done.max_hold_error_m, (X_WP.translation() - X_WP_held.translation()).norm());
      done.max_hold_error_rad =
          std::max(done.max_hold_error_rad, AngleBetween(X_WP.linear(), X_WP_held.linear()));
    }
    done.contacts = contacts.Take();

    // Release, and the alignment completed: the part set at its assembled pose, at rest.
    done.release_sample = task.first_sample + motion.release();
    done.release_time_s = world.time_s();
    done.X_WP_release = world.State(part).X_WP;
    world.Release(grasp);
    done.snap_distance_m = (task.X_WP_final.translation() - done.X_WP_release.translation()).norm();
    done.snap_angle_rad = AngleBetween(done.X_WP_release.linear(), task.X_WP_final.linear());
    world.SetPose(part, task.X_WP_final);
    assembled[part] = task.X_WP_final;

    // The settle, the arm standing at its last sample, its links apart from the part they
    // released (the fingers stand where they held it).
    q_hold = motion.Q(motion.release_s());
    const double settle_start = world.time_s();
    recorder.BeginSettle(done.step, settle_start, q_hold);
    before = poses(world);
    double t_before = settle_start;
    SettleWatch watch;
    watch.X_WP_reference = assembled;
    watch.reference_name = "assembled pose";
    watch.after_step = [&](const DynamicsWorld& w) {
      std::vector<Eigen::Isometry3d> now = poses(w);
      recorder.Advance(t_before, before, w.time_s(), now);
      before = std::move(now);
      t_before = w.time_s();
    };
    done.settle = SettleWorld(world, stability, watch);
    done.settle_end_s = world.time_s();
    released = part;
    const bool diverged = done.settle.verdict == StabilityVerdict::kDiverged;
    result.tasks.push_back(std::move(done));
    if (diverged) {
      result.stopped = true;
      break;
    }
  }
  if (!result.stopped) recorder.Finish(world.time_s(), poses(world));
  result.steps = world.step_count();
  result.simulated_time_s = world.time_s();
  return result;
}

}  // namespace asmv::sim
