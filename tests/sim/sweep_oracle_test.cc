// The sweep oracle on the hand-built scene of tests/sim/hand_scene.h.

#include "sim/sweep_oracle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "planner/deduction.h"
#include "tests/sim/hand_scene.h"
#include "tests/sim/sampled_overlap.h"

namespace asmv::sim {
namespace {

using planner::PartIndex;

using namespace ::asmv::sim::testing;

TEST(SweepOracleTest, OracleGivesMatesAndThePartSweep) {
  const Scene scene = MakeScene();
  const ReplayResult replay = Replay(scene, MakeTrace());
  SweepOracle oracle(scene, replay);
  // Rows and columns in taught order: 1 block, 2 pin, 3 lid.
  const planner::DirectAnswer block_pin = oracle.Check(PartIndex(1), PartIndex(2));
  EXPECT_TRUE(block_pin.holds);
  EXPECT_EQ(block_pin.reason, planner::Reason::kMate);
  EXPECT_EQ(block_pin.detail, "pin.bottom -> block.hole");
  EXPECT_EQ(oracle.Check(PartIndex(1), PartIndex(3)).reason, planner::Reason::kMate);
  EXPECT_EQ(oracle.Check(planner::kWorkstation, PartIndex(1)).reason, planner::Reason::kMate);
  EXPECT_FALSE(oracle.Check(planner::kWorkstation, PartIndex(2)).holds);
  EXPECT_FALSE(oracle.Check(planner::kWorkstation, PartIndex(3)).holds);
  const planner::DirectAnswer pin_lid = oracle.Check(PartIndex(2), PartIndex(3));
  ASSERT_TRUE(pin_lid.holds);
  EXPECT_EQ(pin_lid.reason, planner::Reason::kPartSweep);
  ASSERT_TRUE(pin_lid.hit);
  // The pin's last leg runs from z = 0.2 to 0.002 in 20 samples (9.9 mm each), starting at
  // sample 40. Its bottom reaches the lid's top (z = 45 mm) plus the touch tolerance at
  // z = 44.98 mm: (200 - 44.98) / 9.9 = 15.66 segments in, sample 55, t = 5.566 s.
  EXPECT_EQ(pin_lid.hit->sample, 55);
  EXPECT_NEAR(pin_lid.hit->time_s, 4.0 + (0.2 - 0.04498) / 0.0099 * 0.1, 1e-6);
  EXPECT_NEAR(pin_lid.hit->point_W[2], 0.045, 1e-6);
  EXPECT_GT(pin_lid.hit->depth_m, 0.0);
  EXPECT_EQ(pin_lid.hit->moving_body, "pin");
  // The deduction: m(1,2) and m(2,3) checked, m(0,2) and m(1,3) inferred through them.
  const planner::DeductionResult d = planner::Deduce(3, oracle);
  EXPECT_EQ(d.geometric_checks, 2);
  EXPECT_EQ(d.at(PartIndex(2), PartIndex(3)), planner::kDirect);
  EXPECT_EQ(d.at(PartIndex(1), PartIndex(3)), planner::kImplied);
}

TEST(SweepOracleTest, KeepsWhatItNeedsOfTheSceneAndTheReplay) {
  // Changed after construction: the answers stay those of the replay it was built from.
  Scene scene = MakeScene();
  ReplayResult replay = Replay(scene, MakeTrace());
  SweepOracle oracle(scene, replay);
  replay.tasks[1].mates.clear();
  replay.tasks[1].part = "renamed";
  scene.parts.clear();
  const planner::DirectAnswer block_pin = oracle.Check(planner::PartIndex(1), planner::PartIndex(2));
  EXPECT_TRUE(block_pin.holds);
  EXPECT_EQ(block_pin.detail, "pin.bottom -> block.hole");
  EXPECT_EQ(oracle.Check(planner::PartIndex(2), planner::PartIndex(3)).detail, "pin passes through lid");
  // Built from temporaries, gone before it is asked.
  SweepOracle from_temporaries(MakeScene(), Replay(MakeScene(), MakeTrace()));
  EXPECT_EQ(from_temporaries.Check(planner::PartIndex(1), planner::PartIndex(2)).detail, "pin.bottom -> block.hole");
  EXPECT_EQ(from_temporaries.Check(planner::PartIndex(2), planner::PartIndex(3)).reason, planner::Reason::kPartSweep);
}

TEST(SweepOracleTest, AnswersDoNotDependOnThreads) {
  const Scene scene = MakeScene();
  const ReplayResult replay = Replay(scene, MakeTrace());
  SweepOracleOptions one, four;
  one.threads = 1;
  four.threads = 4;
  SweepOracle a(scene, replay, one), b(scene, replay, four);
  for (int j = 1; j <= 3; ++j) {
    for (int i = 0; i < j; ++i) {
      const planner::DirectAnswer x = a.Check(PartIndex(i), PartIndex(j)),
                                y = b.Check(PartIndex(i), PartIndex(j));
      EXPECT_EQ(x.holds, y.holds);
      EXPECT_EQ(x.detail, y.detail);
      EXPECT_EQ(x.hit.has_value(), y.hit.has_value());
      if (x.hit && y.hit) {
        EXPECT_EQ(x.hit->time_s, y.hit->time_s);
        EXPECT_EQ(x.hit->depth_m, y.hit->depth_m);
        EXPECT_EQ(x.hit->point_W, y.hit->point_W);
      }
    }
  }
}


TEST(SweepOracleTest, SweepsAgreeWithDenseSampledOverlap) {
  const Scene scene = MakeScene();
  const ReplayResult replay = Replay(scene, MakeTrace());
  SweepOracle oracle(scene, replay);
  // Columns every 0.25 mm, interior points every 1 mm: finer than every feature here.
  constexpr double kColumnSpacingM = 0.25e-3;
  constexpr double kPointStepM = 1e-3;
  std::vector<testing::ColumnSolid> solids;
  for (const TaskReplay& task : replay.tasks) solids.emplace_back(scene.parts[task.scene_part].mesh_P, kColumnSpacingM);
  int sweeps_found = 0;
  for (int j = 2; j <= 3; ++j) {
    for (int i = 1; i < j; ++i) {
      const planner::DirectAnswer answer = oracle.Check(PartIndex(i), PartIndex(j));
      const TaskReplay& a = replay.tasks[i - 1];
      const TaskReplay& b = replay.tasks[j - 1];
      if (answer.holds && answer.reason == planner::Reason::kMate) continue;
      const double tolerance = scene.physics.touch_tolerance_m;
      const int any = testing::FirstSampledOverlap(solids[i - 1], a.X_WP, solids[j - 1].InteriorPoints(kPointStepM, 0.0),
                                                   b.X_WP_final, kPointStepM, 0.0);
      const int deep = testing::FirstSampledOverlap(solids[i - 1], a.X_WP,
                                                    solids[j - 1].InteriorPoints(kPointStepM, tolerance),
                                                    b.X_WP_final, kPointStepM, tolerance);
      if (answer.holds) {
        ++sweeps_found;
        EXPECT_GE(any, 0) << a.part << " -> " << b.part;
        // The sampled overlap starts in the segment of the sweep's hit (or one earlier).
        EXPECT_LE(std::abs(any - (answer.hit->sample - a.first_sample)), 1) << a.part << " -> " << b.part;
      } else {
        EXPECT_EQ(deep, -1) << a.part << " -> " << b.part;
      }
    }
  }
  EXPECT_EQ(sweeps_found, 1);  // pin -> lid
}


}  // namespace
}  // namespace asmv::sim
