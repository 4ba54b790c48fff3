// Robot sweeps: with --robot-sweeps, PC(Pi, Pj) holds when an arm link passes through Pj's
// final pose during Pi's task. The die-set has none by design, so the test moves one later
// part to where the wrist was in mid-task and checks that exactly that link is found.

#include <gtest/gtest.h>

#include <algorithm>

#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/sweep_oracle.h"
#include "sim/trace.h"
#include "tests/test_support.h"

namespace asmv::sim {
namespace {

TEST(RobotSweepTest, PartPlacedInTheWristsPathIsARobotSweepConstraint) {
  const Scene scene = LoadScene(::asmv::testing::SourceDir() + "/scenes/die-set/scene.yaml");
  ReplayResult replay = Replay(scene, LoadTrace(scene.trace_path));
  ASSERT_TRUE(replay.robot);
  const ReplayRobot& robot = *replay.robot;
  const int mover = 2;  // P2, the first guidepost, carried over the table
  const int moved = 6;  // P6, the metal strip, taught last
  const TaskReplay& task = replay.tasks[mover - 1];
  const size_t middle = task.q.size() / 2;
  const auto wrist = std::find_if(robot.links.begin(), robot.links.end(),
                                  [](const ReplayRobot::MovingLink& l) { return l.name == "wrist_3_link"; });
  ASSERT_NE(wrist, robot.links.end());
  // The centre of the wrist's collision cylinder (0.0275 m below the link frame, per the
  // shipped URDF) at the middle sample of P2's task; the strip is 3 mm thick and 40 mm
  // wide, so centred there it lies inside the 37.5 mm-radius cylinder.
  const Eigen::Isometry3d X_WL = robot.X_WR * robot.chain->LinkPoses(task.q[middle])[wrist->link];
  replay.tasks[moved - 1].X_WP_final = X_WL * Eigen::Translation3d(0, 0, -0.0275);

  SweepOracle parts_only(scene, replay);
  EXPECT_FALSE(parts_only.Check(planner::PartIndex(mover), planner::PartIndex(moved)).holds) << "the guidepost itself passes below the wrist";

  SweepOracleOptions options;
  options.robot_sweeps = true;
  SweepOracle with_robot(scene, replay, options);
  const planner::DirectAnswer answer = with_robot.Check(planner::PartIndex(mover), planner::PartIndex(moved));
  ASSERT_TRUE(answer.holds);
  EXPECT_EQ(answer.reason, planner::Reason::kRobotSweep);
  ASSERT_TRUE(answer.hit);
  EXPECT_GT(answer.hit->depth_m, scene.physics.touch_tolerance_m);
  // The hit is at or before the sample the strip was placed at (sweeps report first contact).
  EXPECT_LE(answer.hit->sample, task.first_sample + static_cast<int>(middle));
  EXPECT_FALSE(answer.hit->moving_body.empty());
}

}  // namespace
}  // namespace asmv::sim
