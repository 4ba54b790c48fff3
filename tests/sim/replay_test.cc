// Replay on the hand-built scene of tests/sim/hand_scene.h.

#include "sim/replay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/sim/hand_scene.h"
#include "tools/base/error.h"

namespace asmv::sim {
namespace {

using ::testing::HasSubstr;
using namespace ::asmv::sim::testing;

// Sample times are reproduced exactly from k / rate.
constexpr double kTimeTolerance = 1e-12;
// Release distances are differences of metre-scale doubles.
constexpr double kLengthTolerance = 1e-12;

TEST(ReplayTest, MatesAreFoundAndPartsSnapped) {
  const Scene scene = MakeScene();
  const ReplayResult replay = Replay(scene, MakeTrace());
  ASSERT_EQ(replay.tasks.size(), 3u);
  const TaskReplay& block = replay.tasks[0];
  const TaskReplay& pin = replay.tasks[1];
  const TaskReplay& lid = replay.tasks[2];
  ASSERT_EQ(block.mates.size(), 1u);
  ASSERT_EQ(pin.mates.size(), 1u);
  ASSERT_EQ(lid.mates.size(), 1u);
  EXPECT_EQ(block.mates[0].reference_owner, 0);
  EXPECT_EQ(block.mates[0].reference_frame, "seat");
  EXPECT_EQ(pin.mates[0].reference_owner, 1);
  EXPECT_EQ(pin.mates[0].reference_frame, "hole");
  EXPECT_NEAR(pin.mates[0].distance_m, 0.002, kLengthTolerance);  // released 2 mm high
  EXPECT_EQ(lid.mates[0].reference_frame, "top");
  EXPECT_NEAR(lid.mates[0].distance_m, 0.002, kLengthTolerance);
  // Snapped: pin bottom at the hole's bottom (block at the origin), lid on the block top.
  EXPECT_TRUE(pin.X_WP_final.isApprox(At(0, 0, 0), 1e-15));
  EXPECT_TRUE(lid.X_WP_final.isApprox(At(0, 0, 0.04), 1e-15));
  // The swept path: every sample from grasp to release, then the final pose.
  EXPECT_EQ(pin.X_WP.size(), pin.time_s.size());
  EXPECT_EQ(pin.X_WP.size(), 62u);  // 3 legs of 20 segments: 61 samples, plus the snap
  EXPECT_TRUE(pin.X_WP.back().isApprox(pin.X_WP_final));
  EXPECT_NEAR(pin.time_s.back(), 6.0, kTimeTolerance);
  // The grasp: the hand-built trace holds each part at its origin, so X_GP is the identity,
  // and it carries the part along the whole path up to the release.
  const Trace trace = MakeTrace();
  EXPECT_TRUE(pin.X_GP.isApprox(Eigen::Isometry3d::Identity()));
  for (size_t s = 0; s + 1 < pin.X_WP.size(); ++s) {
    EXPECT_EQ(pin.X_WP[s].matrix(), (trace.tasks[1].samples[s].X_WG * pin.X_GP).matrix()) << s;
  }
  // A clean trace collides with nothing.
  for (const TaskReplay& task : replay.tasks) EXPECT_TRUE(task.collisions.empty()) << task.part;
}

// Two runs, one sweeping the paths on one thread and one on three (more than there are tasks).
TEST(ReplayTest, TwoRunsGiveTheSameBitsOnAnyThreadCount) {
  const Scene scene = MakeScene();
  Trace trace = MakeTrace();
  trace.tasks[1] = Task("pin", {{0.3, 0, 0}, {0.3, 0, 0.02}, {-0.1, 0, 0.02}, {0, 0, 0.2}, {0, 0, 0.002}});
  ReplayOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const ReplayResult a = Replay(scene, trace, one), b = Replay(scene, trace, three);
  ASSERT_EQ(a.tasks.size(), b.tasks.size());
  ASSERT_FALSE(a.tasks[1].collisions.empty());  // the pin's path through the block
  for (size_t k = 0; k < a.tasks.size(); ++k) {
    EXPECT_EQ(a.tasks[k].X_WP_final.matrix(), b.tasks[k].X_WP_final.matrix());
    ASSERT_EQ(a.tasks[k].collisions.size(), b.tasks[k].collisions.size());
    for (size_t c = 0; c < a.tasks[k].collisions.size(); ++c) {
      EXPECT_EQ(a.tasks[k].collisions[c].point_W, b.tasks[k].collisions[c].point_W);
      EXPECT_EQ(a.tasks[k].collisions[c].depth_m, b.tasks[k].collisions[c].depth_m);
    }
  }
  const std::vector<ReplayFinding> found_a = ReplayFindings(a), found_b = ReplayFindings(b);
  ASSERT_EQ(found_a.size(), found_b.size());
  for (size_t f = 0; f < found_a.size(); ++f) {
    EXPECT_EQ(found_a[f].part_index, found_b[f].part_index);
    EXPECT_EQ(found_a[f].what.index(), found_b[f].what.index());
  }
}

TEST(ReplayTest, ReleaseFarFromAnyFrameNamesTheNearest) {
  const Scene scene = MakeScene();
  // The pin released 30 mm to the side of the hole, on the block's top face level.
  Trace trace = MakeTrace({0.03, 0, 0.045});
  const ReplayResult replay = Replay(scene, trace);
  const TaskReplay& pin = replay.tasks[1];
  EXPECT_TRUE(pin.mates.empty());
  ASSERT_TRUE(pin.miss);
  // Nearest: the block's top frame at (0, 0, 0.04): sqrt(30^2 + 5^2) = 30.41 mm away.
  EXPECT_EQ(pin.miss->reference_frame, "top");
  EXPECT_NEAR(pin.miss->distance_m, std::hypot(0.03, 0.005), kLengthTolerance);
}

TEST(ReplayTest, CollisionsOnTheWayAreReported) {
  const Scene scene = MakeScene();
  Trace trace = MakeTrace();
  // The pin carried at z = 0.02 m straight through the placed block on its way.
  trace.tasks[1] = Task("pin", {{0.3, 0, 0}, {0.3, 0, 0.02}, {-0.1, 0, 0.02}, {0, 0, 0.2}, {0, 0, 0.002}});
  const ReplayResult replay = Replay(scene, trace);
  const TaskReplay& pin = replay.tasks[1];
  ASSERT_FALSE(pin.collisions.empty());
  EXPECT_EQ(pin.collisions[0].moving, "pin");
  EXPECT_EQ(pin.collisions[0].obstacle, "block");
  // Second leg: x from 0.3 to -0.1 in 20 steps of 20 mm from sample 20; the pin's face
  // (x - 10 mm) meets the block's side (x = 50 mm) at x = 60 mm: 12 steps, sample 32;
  // at the segment's end it is 20 mm in.
  EXPECT_EQ(pin.collisions[0].sample, 32);  // contact exactly at sample 32, the tolerance just after
  EXPECT_NEAR(pin.collisions[0].depth_m, 0.02, 1e-6);
  // The block's task is clean and no part has an assembled pose: the first finding is this.
  const std::vector<ReplayFinding> findings = ReplayFindings(replay);
  ASSERT_FALSE(findings.empty());
  EXPECT_EQ(findings[0].part_index, 2);
  EXPECT_EQ(findings[0].part, "pin");
  const auto* collision = std::get_if<ReplayCollision>(&findings[0].what);
  ASSERT_NE(collision, nullptr);
  EXPECT_EQ(collision->sample, 32);
  EXPECT_EQ(collision->obstacle, "block");
}

TEST(ReplayTest, TraceMustTeachEveryPartOnce) {
  const Scene scene = MakeScene();
  Trace trace = MakeTrace();
  trace.tasks.pop_back();
  EXPECT_THAT([&] { Replay(scene, trace); }, ::testing::ThrowsMessage<Error>(HasSubstr("part 'lid'")));
  trace = MakeTrace();
  trace.tasks[2].part = "cover";
  EXPECT_THAT([&] { Replay(scene, trace); }, ::testing::ThrowsMessage<Error>(HasSubstr("unknown part 'cover'")));
}

TEST(ReplayTest, FingerOpeningIsCarriedAndChecked) {
  Scene scene = MakeScene();  // no robot: any finite opening >= 0
  Trace trace = MakeTrace();
  trace.tasks[1].finger_opening_m = 0.03;
  const ReplayResult replay = Replay(scene, trace);
  EXPECT_FALSE(replay.tasks[0].finger_opening_m);
  EXPECT_EQ(replay.tasks[1].finger_opening_m, 0.03);
  for (double bad : {-1e-3, std::nan("")}) {
    trace.tasks[1].finger_opening_m = bad;
    EXPECT_THAT([&] { Replay(scene, trace); },
                ::testing::ThrowsMessage<Error>(
                    AllOf(HasSubstr("task 'pin'"), HasSubstr("not a finite distance >= 0"))));
  }
  // With a robot, no wider than its gripper opens (checked before the robot is read).
  scene.robot.emplace();
  scene.robot->gripper_opening_m = 0.02;
  trace.tasks[1].finger_opening_m = 0.03;
  EXPECT_THAT([&] { Replay(scene, trace); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("task 'pin'"), HasSubstr("wider than the gripper opens"))));
}

}  // namespace
}  // namespace asmv::sim
