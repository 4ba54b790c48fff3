#include "sim/sweep_oracle.h"

#include "tools/base/error.h"
#include "sim/pair_sweeps.h"

namespace asmv::sim {
namespace {

// Task k of the replay (and of the pair sweeps) is part P(k+1): the one conversion between
// the replay's numbering from 0 and the planner's part indices.
planner::PartIndex PartOfTask(int k) { return planner::PartIndex(k + 1); }
int TaskOfPart(planner::PartIndex part) { return part.value() - 1; }

}  // namespace

namespace {

PairSweeps LaterPartSweeps(const Scene& scene, const ReplayResult& replay,
                           const SweepOracleOptions& options) {
  PairSweepOptions sweep_options;
  sweep_options.robot = options.robot_sweeps;
  sweep_options.later_parts_only = true;  // only PC(Pi, Pj), j > i, is asked
  sweep_options.threads = options.threads;
  return SweepPairs(scene, replay, sweep_options);
}

}  // namespace

SweepOracle::SweepOracle(const Scene& scene, const ReplayResult& replay,
                         const SweepOracleOptions& options)
    : SweepOracle(replay, LaterPartSweeps(scene, replay, options), options.robot_sweeps) {}

SweepOracle::SweepOracle(const ReplayResult& replay, const PairSweeps& sweeps, bool robot_sweeps)
    : robot_sweeps_(robot_sweeps) {
  ASMV_CHECK(sweeps.with_robot || !robot_sweeps);
  for (const TaskReplay& task : replay.tasks) tasks_.push_back({task.part, task.mates});
  const auto later = [](const auto& hits, auto& kept) {
    for (const auto& [pair, hit] : hits) {
      if (pair.second > pair.first) kept[{PartOfTask(pair.first), PartOfTask(pair.second)}] = hit;
    }
  };
  later(sweeps.part, part_hits_);
  if (robot_sweeps_) later(sweeps.robot, robot_hits_);
  casts_ = sweeps.casts;
  sweeps_ = sweeps.sweeps;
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
