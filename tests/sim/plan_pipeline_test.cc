// The plan pipeline as a library call (sim/plan_pipeline.h): the die-set from its files,
// and the usable-replay verdict on hand-built replays.

#include "sim/plan_pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "tests/sim/hand_scene.h"
#include "tests/test_support.h"

namespace asmv::sim {
namespace {

using ::asmv::testing::ExpectError;
using ::asmv::testing::SourceDir;
constexpr int X = planner::kUnset;

// Table 1 of the paper (rows P0..P5, columns P1..P6), copied from the paper.
const std::vector<std::vector<int>> kTable1 = {
    {1, -1, -1, -1, -1, -1}, {X, 1, 1, -1, -1, 1}, {X, X, 0, 1, -1, 0},
    {X, X, X, 1, -1, 0},     {X, X, X, X, 1, 0},   {X, X, X, X, X, 0},
};

PlanRequest DieSet() {
  PlanRequest request;
  request.scene_path = SourceDir() + "/scenes/die-set/scene.yaml";
  request.options.threads = 2;
  return request;
}

TEST(PlanPipelineTest, DieSetGivesTable1AndKeepsWhatLaterStagesNeed) {
  const PlanResult plan = RunPlanPipeline(DieSet());
  EXPECT_EQ(plan.deduction.cells, kTable1);
  EXPECT_EQ(plan.deduction.geometric_checks, 11);
  EXPECT_TRUE(plan.count.exact);
  EXPECT_EQ(plan.count.lower, 10);
  ASSERT_EQ(plan.parts.size(), 6u);
  // The paper's first sequence in the tree, equation (4): P1 P2 P3 P6 P4 P5.
  ASSERT_EQ(plan.sequences.size(), 10u);
  std::vector<int> first;
  for (planner::Vertex v : plan.sequences[0]) first.push_back(v.value());
  EXPECT_EQ(first, (std::vector<int>{0, 1, 2, 5, 3, 4}));
  EXPECT_EQ(plan.graph.part_count(), 6);
  // One mate per part on the die-set, each released within the scene's tolerance.
  ASSERT_EQ(plan.mates.size(), 6u);
  for (size_t k = 0; k < plan.mates.size(); ++k) {
    EXPECT_EQ(plan.mates[k].part_index, static_cast<int>(k) + 1);
    EXPECT_EQ(plan.mates[k].part, plan.parts[k]);
    EXPECT_LE(plan.mates[k].mate.distance_m, plan.scene->physics.alignment_distance_m);
  }
  // The robot model is the scene's, read once when the scene was loaded.
  ASSERT_TRUE(plan.scene->robot);
  ASSERT_NE(plan.robot_model, nullptr);
  EXPECT_EQ(plan.robot_model, plan.scene->robot->model);
  ASSERT_TRUE(plan.replay.robot);
  EXPECT_EQ(plan.replay.robot->chain->model().source(), plan.robot_model->source());
  // Shapes for every scene part, the trace's tasks replayed, one part sweep per task but the
  // last (it has no later part to pass through).
  EXPECT_EQ(plan.replay.part_shapes.size(), plan.scene->parts.size());
  EXPECT_EQ(plan.trace.tasks.size(), 6u);
  EXPECT_EQ(plan.sweeps, 5);
  EXPECT_GT(plan.casts, 0);
  std::vector<std::string> phases;
  for (const PlanPhase& phase : plan.timings) phases.push_back(phase.name);
  EXPECT_EQ(phases, (std::vector<std::string>{"scene", "trace", "collision shapes", "replay",
                                              "sweeps", "deduction", "sequences"}));
}

// Sweeping every part against every other part (as validation does), the oracle answers
// every cell as it does from its own sweeps against the later parts: the first hit of a part
// does not depend on which others a path is swept against. Every cell asked, robot sweeps on,
// on the pendulum, whose part sweeps and robot sweeps both find constraints.
TEST(PlanPipelineTest, OracleOverAllPairSweepsAnswersAsOverItsOwn) {
  PlanRequest request;
  request.scene_path = SourceDir() + "/scenes/pendulum/scene.yaml";
  request.options.threads = 2;
  request.options.check_all = true;
  request.options.robot_sweeps = true;
  const PlanResult own = RunPlanPipeline(request);
  request.options.sweep_all_pairs = true;
  const PlanResult shared = RunPlanPipeline(request);
  EXPECT_EQ(own.pair_sweeps, nullptr);
  ASSERT_NE(shared.pair_sweeps, nullptr);
  const int n = static_cast<int>(shared.replay.tasks.size());
  EXPECT_EQ(shared.pair_sweeps->sweeps,
            n * (1 + static_cast<int>(shared.replay.robot->links.size())));
  EXPECT_EQ(shared.deduction.cells, own.deduction.cells);
  ASSERT_EQ(shared.deduction.answers.size(), own.deduction.answers.size());
  int sweep_answers = 0;
  for (const auto& [cell, answer] : own.deduction.answers) {
    const planner::DirectAnswer& other = shared.deduction.answers.at(cell);
    EXPECT_EQ(other.holds, answer.holds);
    EXPECT_EQ(other.reason, answer.reason);
    EXPECT_EQ(other.detail, answer.detail);
    ASSERT_EQ(other.hit.has_value(), answer.hit.has_value());
    if (!answer.hit) continue;
    ++sweep_answers;
    EXPECT_EQ(other.hit->sample, answer.hit->sample);
    EXPECT_EQ(other.hit->time_s, answer.hit->time_s);
    EXPECT_EQ(other.hit->point_W, answer.hit->point_W);
    EXPECT_EQ(other.hit->depth_m, answer.hit->depth_m);
    EXPECT_EQ(other.hit->moving_body, answer.hit->moving_body);
  }
  EXPECT_GT(sweep_answers, 0);
}

TEST(PlanPipelineTest, ALoadedSceneIsUsedAsItIs) {
  PlanRequest request = DieSet();
  request.scene = std::make_shared<const Scene>(LoadScene(request.scene_path));
  request.scene_path = "not read";
  request.options.sequence_limit = 0;  // all of them
  const PlanResult plan = RunPlanPipeline(request);
  EXPECT_EQ(plan.scene, request.scene);
  EXPECT_EQ(plan.sequences.size(), 10u);
}

TEST(PlanPipelineTest, ASceneWithoutTraceIsAnError) {
  PlanRequest request;
  request.scene = std::make_shared<const Scene>(testing::MakeScene());
  ExpectError([&] { RunPlanPipeline(request); },
              {"hand-built scene: the scene names no trace (key 'trace')"});
}

TEST(RequireUsableReplayTest, AReleaseFarFromEveryFrameNamesTheNearest) {
  const Scene scene = testing::MakeScene();
  // The pin released 30 mm to the side of the hole at the block's top level: its nearest
  // pair is the block's top, sqrt(30^2 + 5^2) = 30.41 mm away. The task has 3 legs of 20
  // samples: the release is sample 60, at 60 x 0.1 s.
  const ReplayResult replay = Replay(scene, testing::MakeTrace({0.03, 0, 0.045}));
  ExpectError([&] { RequireUsableReplay(replay, scene, "t.yaml"); },
              {"t.yaml: task 2 (pin): the release at sample 60 (t = 6.000 s) lines up with no free "
               "reference frame "
               "within 10.0 mm and 10.0 deg; nearest: pin.bottom to block.top, 30.41 mm and 0.00 "
               "deg apart"});
}

TEST(RequireUsableReplayTest, UnreachableSamplesAreListedUpToFive) {
  const Scene scene = testing::MakeScene();
  ReplayResult replay = Replay(scene, testing::MakeTrace());
  EXPECT_NO_THROW(RequireUsableReplay(replay, scene, "t.yaml"));
  for (int s = 3; s < 10; ++s) replay.tasks[0].unreachable.push_back({s, 0.1 * s});
  ExpectError([&] { RequireUsableReplay(replay, scene, "t.yaml"); },
              {"t.yaml: task 1 (block): 7 sample(s) unreachable by the robot: 3 (t = 0.300 s), 4 "
               "(t = 0.400 s), "
               "5 (t = 0.500 s), 6 (t = 0.600 s), 7 (t = 0.700 s), ..."});
}

TEST(RequireUsableReplayTest, APartWithoutAlignmentFrameSaysSo) {
  Scene scene = testing::MakeScene();
  scene.parts[2].frames.clear();  // the lid
  const ReplayResult replay = Replay(scene, testing::MakeTrace());
  ExpectError([&] { RequireUsableReplay(replay, scene, "t.yaml"); },
              {"t.yaml: task 3 (lid)",
               "(the part has no alignment frame, or every reference frame is taken)"});
}

}  // namespace
}  // namespace asmv::sim
