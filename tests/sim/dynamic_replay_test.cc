// The dynamic replay on the shipped bridge (scenes/bridge/README.md works its verdicts out by
// hand) and on the hand-built scene without a robot: events in order, settles that agree with
// validation, the joints of the records equal to the kinematic replay's, a held part that
// follows the TCP, determinism, bad input.

#include "sim/dynamic_replay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "parts/mass_properties.h"
#include "sim/plan_pipeline.h"
#include "sim/validation.h"
#include "tests/sim/hand_scene.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::sim {
namespace {

using planner::Vertex;
using ::testing::HasSubstr;

// Task indices of the bridge, in taught order.
constexpr Vertex kPostA(0), kPostB(1), kBeam(2), kTower(3);

// The held part is off the pose the TCP holds it at by about one physics step of its motion:
// Bullet solves the fixed constraint against the kinematic TCP already at its new pose, so at
// speed v the part ends a step v dt off (docs/physics.md, "Dynamic replay"). A quarter more
// for the changes of speed within a step and the solver's finite iterations.
constexpr double kHoldLagSteps = 1.25;
// Turning: the grasp yields to the friction of a part slid along the table (post_b's last
// 70 mm) by a few tenths of a degree. A part turned by a degree would be tilted by the
// settle's threshold before it is even released.
constexpr double kHoldAngleRad = 1.0 * kRadPerDeg;

class BridgeDynamicReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PlanRequest request;
    request.scene_path = asmv::testing::SourceDir() + "/scenes/bridge";
    request.options.sequence_limit = 0;
    plan_ = new std::shared_ptr<const PlanResult>(
        std::make_shared<const PlanResult>(RunPlanPipeline(request)));
  }
  static void TearDownTestSuite() {
    delete plan_;
    plan_ = nullptr;
  }
  static const PlanResult& plan() { return **plan_; }
  static DynamicReplayResult Run(const std::vector<Vertex>& sequence,
                                 const DynamicReplayOptions& options = {}) {
    return ReplayWithDynamics(*plan().scene, plan().replay, sequence, options);
  }
  static const std::vector<Vertex>& Taught() {
    static const std::vector<Vertex> taught = {kPostA, kPostB, kBeam, kTower};
    return taught;
  }

 private:
  static std::shared_ptr<const PlanResult>* plan_;
};
std::shared_ptr<const PlanResult>* BridgeDynamicReplayTest::plan_ = nullptr;

// The largest speed of the part along its taught path, between consecutive samples, m/s.
double MaxPathSpeed(const TaskReplay& task) {
  double v = 0;
  for (size_t s = 0; s + 2 < task.X_WP.size(); ++s) {
    const double dt = task.time_s[s + 1] - task.time_s[s];
    v = std::max(v, (task.X_WP[s + 1].translation() - task.X_WP[s].translation()).norm() / dt);
  }
  return v;
}

TEST_F(BridgeDynamicReplayTest, TaughtSequenceSettlesStableWithEventsInOrder) {
  const DynamicReplayResult r = Run(Taught());
  ASSERT_EQ(r.tasks.size(), 4u);
  EXPECT_FALSE(r.stopped);
  EXPECT_TRUE(r.robot);
  EXPECT_EQ(r.joint_names.size(), 6u);
  double previous_end = 0;
  for (size_t k = 0; k < r.tasks.size(); ++k) {
    const DynamicTask& t = r.tasks[k];
    const TaskReplay& taught = plan().replay.tasks[k];
    EXPECT_EQ(t.step, static_cast<int>(k));
    EXPECT_EQ(t.part, taught.part);
    EXPECT_EQ(t.settle.verdict, StabilityVerdict::kStable) << t.part << ": " << t.settle.cause;
    EXPECT_EQ(t.settle.bodies.size(), k + 1);  // every part placed so far
    // grasp, contacts, release (= snap = settle start), settle end = next grasp
    EXPECT_EQ(t.grasp_time_s, previous_end);
    for (const ReplayContact& c : t.contacts) {
      EXPECT_GT(c.time_s, t.grasp_time_s);
      EXPECT_LE(c.time_s, t.release_time_s);
    }
    EXPECT_GT(t.release_time_s, t.grasp_time_s);
    EXPECT_EQ(t.settle_end_s, t.release_time_s + t.settle.simulated_time_s);
    previous_end = t.settle_end_s;
    EXPECT_EQ(t.grasp_sample, taught.first_sample);
    EXPECT_EQ(t.release_sample, TraceSample(taught, static_cast<int>(taught.X_WP.size()) - 1));
    // The carry takes the trace's time from grasp to release, rounded up to whole steps.
    const double carried = taught.time_s[taught.time_s.size() - 2] - taught.time_s[0];
    EXPECT_GE(t.release_time_s - t.grasp_time_s, carried - 1e-9);
    EXPECT_LT(t.release_time_s - t.grasp_time_s, carried + r.time_step_s);
    // The snap covers what the teacher's hand left (the kinematic replay's release to the
    // assembled pose), give or take where the soft grasp had the part.
    const double taught_snap =
        (taught.X_WP[taught.X_WP.size() - 2].translation() - taught.X_WP_final.translation())
            .norm();
    EXPECT_NEAR(t.snap_distance_m, taught_snap, t.max_hold_error_m + 1e-6) << t.part;
  }
  // The taught motion meets nothing but the table where post_b is set down and slid in.
  for (const DynamicTask& t : r.tasks) {
    for (const ReplayContact& c : t.contacts) {
      EXPECT_EQ(c.moving, "post_b") << t.part << " " << c.moving << " " << c.other;
      EXPECT_EQ(c.other, kWorkstationName);
      EXPECT_LT(c.max_depth_m, plan().scene->physics.touch_tolerance_m);
    }
  }
  EXPECT_EQ(r.tasks[1].contacts.size(), 1u);
  EXPECT_EQ(r.simulated_time_s, r.tasks.back().settle_end_s);
  EXPECT_EQ(r.steps, std::llround(r.simulated_time_s / r.time_step_s));
}

// What must agree with validation (docs/physics.md, "Dynamic replay"): before the validator's
// first failing step every settle is stable; a valid sequence settles stable throughout; at
// an unstable step the settle is unstable and the same part moves first; at a blocked step
// the same robot link touches the same placed part during the task (the kinematic check
// refuses the motion, the dynamics lets the arm push the part over, so the settles after it
// need not agree).
TEST_F(BridgeDynamicReplayTest, SettlesAgreeWithTheValidator) {
  const std::shared_ptr<const ReplayResult> replay(
      std::shared_ptr<const PlanResult>(&plan(), [](const PlanResult*) {}), &plan().replay);
  SequenceValidator validator(plan().scene, replay, plan().graph);
  ASSERT_EQ(plan().sequences.size(), 12u);
  std::map<Verdict, int> verdicts;
  for (const std::vector<Vertex>& sequence : plan().sequences) {
    const SequenceVerdict judged = validator.Judge(sequence);
    ++verdicts[judged.verdict];
    const DynamicReplayResult r = Run(sequence);
    ASSERT_EQ(r.tasks.size(), sequence.size());
    const int until =
        judged.verdict == Verdict::kValid ? static_cast<int>(sequence.size()) : judged.step;
    for (int step = 0; step < until; ++step) {
      EXPECT_EQ(r.tasks[step].settle.verdict, StabilityVerdict::kStable)
          << "step " << step << ": " << r.tasks[step].settle.cause;
    }
    if (judged.verdict == Verdict::kUnstable) {
      const StabilityResult& dynamic = r.tasks[judged.step].settle;
      const StabilityResult& lattice = *judged.check->stability;
      EXPECT_EQ(dynamic.verdict, StabilityVerdict::kUnstable);
      ASSERT_GE(dynamic.first_moved, 0);
      EXPECT_EQ(dynamic.bodies[dynamic.first_moved].name, lattice.bodies[lattice.first_moved].name);
    } else if (judged.verdict == Verdict::kBlocked) {
      const BlockingContact& blocked = *judged.check->contact;
      bool touched = false;
      for (const ReplayContact& c : r.tasks[judged.step].contacts) {
        if (c.moving == blocked.moving && c.other == blocked.obstacle && c.robot == blocked.robot) {
          touched = true;
          // Touching comes no later than the sweep's overlap past the touch tolerance.
          EXPECT_LE(c.sample, blocked.sample);
        }
      }
      EXPECT_TRUE(touched) << blocked.moving << " into " << blocked.obstacle;
    } else {
      EXPECT_EQ(judged.verdict, Verdict::kValid);
    }
  }
  EXPECT_EQ(verdicts[Verdict::kValid], 5);
  EXPECT_EQ(verdicts[Verdict::kUnstable], 4);
  EXPECT_EQ(verdicts[Verdict::kBlocked], 3);
}

// scenes/bridge/README.md: the beam on post_a alone (post_a beam post_b tower) tips at its own
// step, 1; passing 1 degree after 23 ms (about 64.5 rad/s^2 about post_a's inner edge), both
// thresholds within the first 25 ms. The replay goes on: post_b and the tower are still placed.
TEST_F(BridgeDynamicReplayTest, BeamOnPostAAloneTipsAtItsStep) {
  const DynamicReplayResult r = Run({kPostA, kBeam, kPostB, kTower});
  ASSERT_EQ(r.tasks.size(), 4u);
  EXPECT_EQ(r.tasks[0].settle.verdict, StabilityVerdict::kStable);
  const StabilityResult& tipped = r.tasks[1].settle;
  ASSERT_EQ(tipped.verdict, StabilityVerdict::kUnstable);
  ASSERT_GE(tipped.first_moved, 0);
  const BodyDrift& beam = tipped.bodies[tipped.first_moved];
  EXPECT_EQ(beam.name, "beam");
  EXPECT_LE(beam.moved_at_s, 0.025 + r.time_step_s);
  EXPECT_GT(beam.tilt_deg, 1.0);
  EXPECT_THAT(tipped.cause, HasSubstr("from its assembled pose"));
  EXPECT_EQ(r.tasks[2].part, "post_b");
  EXPECT_EQ(r.tasks[3].part, "tower");
}

// The tower before post_b (tower post_b post_a beam): blocked at step 1, the gripper's palm
// passing through the tower while sliding post_b in (README). In the dynamics the palm
// touches the tower and knocks it over: its settle is unstable, the tower the part that moved.
TEST_F(BridgeDynamicReplayTest, PalmKnocksTheTowerOverWhenItStandsFirst) {
  const DynamicReplayResult r = Run({kTower, kPostB, kPostA, kBeam});
  ASSERT_GE(r.tasks.size(), 2u);
  EXPECT_EQ(r.tasks[0].settle.verdict, StabilityVerdict::kStable);
  const DynamicTask& post_b = r.tasks[1];
  const auto palm = std::find_if(post_b.contacts.begin(), post_b.contacts.end(),
                                 [](const ReplayContact& c) { return c.moving == "gripper_base"; });
  ASSERT_NE(palm, post_b.contacts.end());
  EXPECT_TRUE(palm->robot);
  EXPECT_EQ(palm->other, "tower");
  EXPECT_EQ(post_b.settle.verdict, StabilityVerdict::kUnstable);
  EXPECT_EQ(post_b.settle.bodies[post_b.settle.first_moved].name, "tower");
}

// Without a rate the records are the trace's samples while carrying, with the kinematic
// replay's joint values exactly, then the settle at the trace's rate, and one at the end.
TEST_F(BridgeDynamicReplayTest, RecordsAtTheTraceSamplesHoldTheKinematicJoints) {
  const DynamicReplayResult r = Run(Taught());
  size_t next = 0;
  for (const DynamicTask& t : r.tasks) {
    const TaskReplay& taught = plan().replay.tasks[t.task.value()];
    const size_t samples = taught.X_WP.size() - 1;  // grasp to release
    for (size_t s = 0; s < samples; ++s, ++next) {
      ASSERT_LT(next, r.records.size());
      const ReplayRecord& record = r.records[next];
      EXPECT_EQ(record.step, t.step);
      EXPECT_NEAR(record.time_s, t.grasp_time_s + taught.time_s[s] - taught.time_s[0], 1e-12);
      EXPECT_EQ(record.q, taught.q[s]) << t.part << " sample " << s;  // bit for bit
      ASSERT_EQ(record.X_WP.size(), static_cast<size_t>(t.step + 1));
    }
    // The settle, every 1/90 s (the trace's rate) after the release.
    for (; next < r.records.size() && r.records[next].step == t.step; ++next) {
      EXPECT_GT(r.records[next].time_s, t.release_time_s);
      EXPECT_LE(r.records[next].time_s, t.settle_end_s + 1e-12);
      EXPECT_EQ(r.records[next].q, taught.q.back());  // the arm stands still
    }
  }
  EXPECT_EQ(next, r.records.size());
  EXPECT_EQ(r.records.back().time_s, r.simulated_time_s);
  for (const ReplayRecord& record : r.records) {
    EXPECT_TRUE(record.q.allFinite());
    for (const Eigen::Isometry3d& X : record.X_WP) EXPECT_TRUE(X.matrix().allFinite());
  }
}

// While carried, a part is where the TCP (forward kinematics of the recorded joints) holds it,
// within one step of its motion.
TEST_F(BridgeDynamicReplayTest, HeldPartFollowsTheTcp) {
  const DynamicReplayResult r = Run(Taught());
  const ReplayRobot& robot = *plan().replay.robot;
  for (const DynamicTask& t : r.tasks) {
    const TaskReplay& taught = plan().replay.tasks[t.task.value()];
    const double bound = kHoldLagSteps * MaxPathSpeed(taught) * r.time_step_s;
    EXPECT_LE(t.max_hold_error_m, bound) << t.part;
    EXPECT_LE(t.max_hold_error_rad, kHoldAngleRad) << t.part;
    const Eigen::Isometry3d X_GP =
        (robot.X_WR * robot.chain->Pose(taught.q[0])).inverse() * taught.X_WP[0];
    int checked = 0;
    for (const ReplayRecord& record : r.records) {
      if (record.step != t.step || record.time_s > t.release_time_s) continue;
      const Eigen::Isometry3d held = robot.X_WR * robot.chain->Pose(record.q) * X_GP;
      EXPECT_LE((record.X_WP[t.step].translation() - held.translation()).norm(), bound)
          << t.part << " at " << record.time_s << " s";
      ++checked;
    }
    EXPECT_EQ(checked, static_cast<int>(taught.X_WP.size()) - 1);
  }
}

// With a rate, a record every 1/rate s of simulated time, and one at the end.
TEST_F(BridgeDynamicReplayTest, RateRecordsOnAFixedGrid) {
  DynamicReplayOptions options;
  options.record_rate_hz = 25;
  const DynamicReplayResult r = Run(Taught(), options);
  const long grid = static_cast<long>(std::floor(r.simulated_time_s * 25 + 1e-9)) + 1;
  ASSERT_EQ(r.records.size(), static_cast<size_t>(grid) + 1);
  for (long k = 0; k < grid; ++k) EXPECT_EQ(r.records[k].time_s, k / 25.0);
  EXPECT_EQ(r.records.back().time_s, r.simulated_time_s);
}

TEST_F(BridgeDynamicReplayTest, SameInputsGiveTheSameResultBitForBit) {
  const std::vector<Vertex> order = {kPostA, kTower, kBeam, kPostB};
  const DynamicReplayResult a = Run(order);
  const DynamicReplayResult b = Run(order);
  ASSERT_EQ(a.records.size(), b.records.size());
  for (size_t k = 0; k < a.records.size(); ++k) {
    EXPECT_EQ(a.records[k].q, b.records[k].q);
    ASSERT_EQ(a.records[k].X_WP.size(), b.records[k].X_WP.size());
    for (size_t p = 0; p < a.records[k].X_WP.size(); ++p) {
      EXPECT_EQ(a.records[k].X_WP[p].matrix(), b.records[k].X_WP[p].matrix());
    }
  }
  ASSERT_EQ(a.tasks.size(), b.tasks.size());
  for (size_t k = 0; k < a.tasks.size(); ++k) {
    EXPECT_EQ(a.tasks[k].settle.cause, b.tasks[k].settle.cause);
    EXPECT_EQ(a.tasks[k].snap_distance_m, b.tasks[k].snap_distance_m);
    EXPECT_EQ(a.tasks[k].contacts.size(), b.tasks[k].contacts.size());
  }
}

TEST_F(BridgeDynamicReplayTest, BadSequenceAndRateAreRejected) {
  asmv::testing::ExpectError([] { Run({kPostA, kPostB, kBeam, kBeam}); }, {"beam twice"});
  asmv::testing::ExpectError([] { Run({kPostA, kPostB, kBeam}); }, {"misses tower"});
  asmv::testing::ExpectError(
      [] {
        Run({kPostA, kPostB, kBeam, Vertex(7)});
      },
      {"task 7", "4 tasks"});
  for (const double rate : {0.0, -5.0, std::nan("")}) {
    DynamicReplayOptions options;
    options.record_rate_hz = rate;
    asmv::testing::ExpectError([&] { Run(Taught(), options); },
                               {"record rate must be a positive number"});
  }
}

// The hand-built scene has no robot: the parts move alone, held at the taught TCP. The block,
// the pin in its hole and the lid on top each stand; the records have no joints.
TEST(DynamicReplayTest, WithoutARobotThePartsMoveAlone) {
  Scene scene = testing::MakeScene();
  for (ScenePart& part : scene.parts)
    part.mass = parts::ComputeMassProperties(part.mesh_P, kDefaultDensity_kg_m3);
  ReplayOptions options;
  options.use_robot = false;
  const ReplayResult replay = Replay(scene, testing::MakeTrace(), options);
  const DynamicReplayResult r =
      ReplayWithDynamics(scene, replay, std::vector<Vertex>{Vertex(0), Vertex(1), Vertex(2)});
  EXPECT_FALSE(r.robot);
  EXPECT_TRUE(r.joint_names.empty());
  ASSERT_EQ(r.tasks.size(), 3u);
  for (const DynamicTask& t : r.tasks) {
    EXPECT_EQ(t.settle.verdict, StabilityVerdict::kStable) << t.part << ": " << t.settle.cause;
    const TaskReplay& taught = replay.tasks[t.task.value()];
    EXPECT_LE(t.max_hold_error_m, kHoldLagSteps * MaxPathSpeed(taught) * r.time_step_s) << t.part;
  }
  for (const ReplayRecord& record : r.records) EXPECT_EQ(record.q.size(), 0);
}

}  // namespace
}  // namespace asmv::sim
