#include "sim/pair_sweeps.h"

#include <algorithm>
#include <atomic>
#include <set>
#include <vector>

#include "sim/bullet/collision_world.h"
#include "tools/base/workers.h"

namespace asmv::sim {
namespace {

// The sweeps of one task, by j.
struct TaskSweeps {
  std::map<int, planner::SweepHit> part;
  std::map<int, planner::SweepHit> robot;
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

// Sweeps task k's part and (with `link_body`) robot links in `world`, whose obstacle j is
// task j's part, ignoring the obstacles in `ignore`.
void SweepTask(CollisionWorld& world, const Scene& scene, const ReplayResult& replay, int k,
               const std::set<ObstacleId>& ignore, const std::vector<BodyId>& link_body,
               TaskSweeps& result) {
  const int n = static_cast<int>(replay.tasks.size());
  if (static_cast<int>(ignore.size()) == n) return;  // nothing to sweep against
  const TaskReplay& task = replay.tasks[k];
  SweepOptions sweep_options;
  sweep_options.touch_tolerance_m = scene.physics.touch_tolerance_m;
  SweepRequest request;
  request.body = world.AddMovingBody(task.part, replay.part_shapes[task.scene_part]);
  request.X_WB = task.X_WP;
  request.time_s = task.time_s;
  request.ignore = ignore;
  const SweepResult swept = world.Sweep(request, sweep_options);
  result.casts += swept.casts;
  ++result.sweeps;
  for (const ObstacleHit& hit : swept.hits) result.part[hit.obstacle] = ToHit(hit, task, task.part);
  if (link_body.empty() || task.q.empty()) return;
  const ReplayRobot& robot = *replay.robot;
  const std::vector<SweepRequest> paths = RobotLinkSweeps(robot, task, link_body, ignore);
  for (size_t l = 0; l < robot.links.size(); ++l) {
    const SweepResult link_swept = world.Sweep(paths[l], sweep_options);
    result.casts += link_swept.casts;
    ++result.sweeps;
    for (const ObstacleHit& hit : link_swept.hits) {
      const planner::SweepHit h = ToHit(hit, task, robot.links[l].name);
      auto it = result.robot.find(hit.obstacle);
      if (it == result.robot.end() || Earlier(h, it->second)) result.robot[hit.obstacle] = h;
    }
  }
}

// A world with task j's part as obstacle j at X_WP[j] (parts not in place are ignored by the
// sweeps), and the robot's moving links when `robot`.
void FillWorld(const Scene& scene, const ReplayResult& replay,
               const std::vector<Eigen::Isometry3d>& X_WP, bool robot, CollisionWorld& world,
               std::vector<BodyId>& link_body) {
  for (size_t k = 0; k < replay.tasks.size(); ++k) {
    const TaskReplay& task = replay.tasks[k];
    world.AddObstacle(task.part, scene.parts[task.scene_part].mesh_P, X_WP[k]);
  }
  link_body.clear();
  if (robot && replay.robot) {
    for (const ReplayRobot::MovingLink& link : replay.robot->links) {
      link_body.push_back(world.AddMovingBody(link.name, link.shapes_L));
    }
  }
}

PairSweeps Collect(const std::vector<TaskSweeps>& results) {
  PairSweeps out;
  for (size_t k = 0; k < results.size(); ++k) {
    for (const auto& [j, hit] : results[k].part) out.part[{static_cast<int>(k), j}] = hit;
    for (const auto& [j, hit] : results[k].robot) out.robot[{static_cast<int>(k), j}] = hit;
    out.casts += results[k].casts;
    out.sweeps += results[k].sweeps;
  }
  return out;
}

}  // namespace

PairSweeps SweepPairs(const Scene& scene, const ReplayResult& replay,
                      const PairSweepOptions& options) {
  const int n = static_cast<int>(replay.tasks.size());
  std::vector<Eigen::Isometry3d> X_WP_final;
  for (const TaskReplay& task : replay.tasks) X_WP_final.push_back(task.X_WP_final);
  std::vector<TaskSweeps> results(n);
  std::atomic<int> next{0};
  RunWorkers(WorkerCount(options.threads, n), [&](int) {
    // A world per worker (Bullet is not thread-safe); each takes the next task from a
    // counter (the sweeps against later parts only shrink from task to task).
    std::vector<BodyId> link_body;
    CollisionWorld world;
    FillWorld(scene, replay, X_WP_final, options.robot, world, link_body);
    for (int k = next++; k < n; k = next++) {
      std::set<ObstacleId> ignore = {k};  // the part itself
      if (options.later_parts_only) {
        for (int o = 0; o < k; ++o) ignore.insert(o);
      }
      SweepTask(world, scene, replay, k, ignore, link_body, results[k]);
    }
  });
  PairSweeps sweeps = Collect(results);
  sweeps.with_robot = options.robot;
  sweeps.later_parts_only = options.later_parts_only;
  return sweeps;
}

PairSweeps SweepTaskAgainst(const Scene& scene, const ReplayResult& replay, int task,
                            const std::vector<std::optional<Eigen::Isometry3d>>& X_WP_present,
                            bool robot) {
  const int n = static_cast<int>(replay.tasks.size());
  std::vector<Eigen::Isometry3d> X_WP(n);
  std::set<ObstacleId> ignore = {task};
  for (int k = 0; k < n; ++k) {
    X_WP[k] = X_WP_present[k] ? *X_WP_present[k] : replay.tasks[k].X_WP_final;
    if (!X_WP_present[k]) ignore.insert(k);
  }
  std::vector<BodyId> link_body;
  CollisionWorld world;
  FillWorld(scene, replay, X_WP, robot, world, link_body);
  std::vector<TaskSweeps> results(n);
  SweepTask(world, scene, replay, task, ignore, link_body, results[task]);
  PairSweeps sweeps = Collect(results);
  sweeps.with_robot = robot;
  return sweeps;
}

}  // namespace asmv::sim
