#include "sim/sweep_oracle.h"

#include <algorithm>
#include <exception>
#include <set>
#include <thread>

#include "tools/base/error.h"
#include "sim/bullet/collision_world.h"

namespace asmv::sim {
namespace {

// Task k of the replay is part P(k+1), and so is obstacle k of a worker's world (the parts
// are added in task order): the one conversion between the replay's numbering from 0 and
// the planner's part indices.
planner::PartIndex PartOfTask(int k) { return planner::PartIndex(k + 1); }
int TaskOfPart(planner::PartIndex part) { return part.value() - 1; }

// The sweeps of one task: the part's path and (optionally) each robot link's path against
// the later parts at their final poses.
struct TaskSweeps {
  std::map<planner::PartIndex, planner::SweepHit> part;   // by j
  std::map<planner::PartIndex, planner::SweepHit> robot;  // by j: the earliest over links
  long casts = 0;
  int sweeps = 0;
};

planner::SweepHit ToHit(const ObstacleHit& hit, const TaskReplay& task, const std::string& moving) {
  planner::SweepHit out;
  out.sample = TraceSample(task, hit.sample);
  out.time_s = hit.time_s;
  out.point_W = {hit.point_W.x(), hit.point_W.y(), hit.point_W.z()};
  out.depth_m = hit.depth_m;
  out.moving_body = moving;
  return out;
}

bool Earlier(const planner::SweepHit& a, const planner::SweepHit& b) {
  return a.time_s < b.time_s || (a.time_s == b.time_s && a.moving_body < b.moving_body);
}

// One worker: a world of its own with every part at its final pose, obstacle k = P(k+1).
void SweepTasks(const Scene& scene, const ReplayResult& replay, bool robot_sweeps, int first, int stride,
                std::vector<TaskSweeps>& out) {
  const int n = static_cast<int>(replay.tasks.size());
  CollisionWorld world;
  SweepOptions options;
  options.touch_tolerance_m = scene.physics.touch_tolerance_m;
  std::vector<BodyId> part_body(n);
  for (int k = 0; k < n; ++k) {
    const TaskReplay& task = replay.tasks[k];
    world.AddObstacle(task.part, scene.parts[task.scene_part].mesh_P, task.X_WP_final);
  }
  std::vector<BodyId> link_body;
  if (robot_sweeps && replay.robot) {
    for (const ReplayRobot::MovingLink& link : replay.robot->links) link_body.push_back(world.AddMovingBody(link.name, link.shapes_L));
  }
  for (int k = first; k < n; k += stride) {
    const TaskReplay& task = replay.tasks[k];
    TaskSweeps& result = out[k];
    std::set<ObstacleId> earlier;  // Pi and the parts before it: only PC(Pi, Pj), j > i, is asked
    for (int o = 0; o <= k; ++o) earlier.insert(o);
    if (k + 1 < n) {
      SweepRequest request;
      request.body = world.AddMovingBody(task.part, replay.part_shapes[task.scene_part]);
      request.X_WB = task.X_WP;
      request.time_s = task.time_s;
      request.ignore = earlier;
      const SweepResult swept = world.Sweep(request, options);
      result.casts += swept.casts;
      ++result.sweeps;
      for (const ObstacleHit& hit : swept.hits) result.part[PartOfTask(hit.obstacle)] = ToHit(hit, task, task.part);
      if (!link_body.empty() && !task.q.empty()) {
        const ReplayRobot& robot = *replay.robot;
        const std::vector<SweepRequest> paths = RobotLinkSweeps(robot, task, link_body, earlier);
        for (size_t l = 0; l < robot.links.size(); ++l) {
          const SweepResult link_swept = world.Sweep(paths[l], options);
          result.casts += link_swept.casts;
          ++result.sweeps;
          for (const ObstacleHit& hit : link_swept.hits) {
            const planner::SweepHit h = ToHit(hit, task, robot.links[l].name);
            auto it = result.robot.find(PartOfTask(hit.obstacle));
            if (it == result.robot.end() || Earlier(h, it->second)) result.robot[PartOfTask(hit.obstacle)] = h;
          }
        }
      }
    }
  }
}

}  // namespace

SweepOracle::SweepOracle(const Scene& scene, const ReplayResult& replay,
                         const SweepOracleOptions& options)
    : robot_sweeps_(options.robot_sweeps) {
  const int n = static_cast<int>(replay.tasks.size());
  for (const TaskReplay& task : replay.tasks) tasks_.push_back({task.part, task.mates});
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, n));
  std::vector<TaskSweeps> results(n);
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(threads);
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      try {
        SweepTasks(scene, replay, options.robot_sweeps, t, threads, results);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  }
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  for (int k = 0; k < n; ++k) {
    for (const auto& [j, hit] : results[k].part) part_hits_[{PartOfTask(k), j}] = hit;
    for (const auto& [j, hit] : results[k].robot) robot_hits_[{PartOfTask(k), j}] = hit;
    casts_ += results[k].casts;
    sweeps_ += results[k].sweeps;
  }
}

planner::DirectAnswer SweepOracle::Check(planner::PartIndex i, planner::PartIndex j) {
  const int n = static_cast<int>(tasks_.size());
  ASMV_CHECK(planner::kWorkstation <= i && i < j && j <= PartOfTask(n - 1));
  planner::DirectAnswer answer;
  const TaskMates& later = tasks_[TaskOfPart(j)];
  for (const Mate& mate : later.mates) {
    if (planner::PartIndex(mate.reference_owner) != i) continue;
    answer.holds = true;
    answer.reason = planner::Reason::kMate;
    answer.detail =
        later.part + "." + mate.alignment_frame + " -> " + mate.reference_owner_name + "." + mate.reference_frame;
    return answer;
  }
  if (i.is_workstation()) return answer;  // the workstation does not move
  const std::string mover = tasks_[TaskOfPart(i)].part;
  if (auto it = part_hits_.find({i, j}); it != part_hits_.end()) {
    answer.holds = true;
    answer.reason = planner::Reason::kPartSweep;
    answer.detail = mover + " passes through " + later.part;
    answer.hit = it->second;
    return answer;
  }
  if (robot_sweeps_) {
    if (auto it = robot_hits_.find({i, j}); it != robot_hits_.end()) {
      answer.holds = true;
      answer.reason = planner::Reason::kRobotSweep;
      answer.detail = it->second.moving_body + " (task of " + mover + ") passes through " + later.part;
      answer.hit = it->second;
      return answer;
    }
  }
  return answer;
}

}  // namespace asmv::sim
