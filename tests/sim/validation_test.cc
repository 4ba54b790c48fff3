// Validation of sequences on the hand-built scene (tests/sim/hand_scene.h): block on the
// table, pin down the block's hole, lid on the block over the pin. Its precedence (block
// before pin and lid by mate, pin before lid by part sweep) admits one sequence; candidates
// in other orders are refuted or, where physics allows them, accepted, for reasons worked
// out by hand below.

#include "sim/validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "parts/mass_properties.h"
#include "planner/assembly_tree.h"
#include "planner/first_failure.h"
#include "planner/subassembly_lattice.h"
#include "sim/plan_pipeline.h"
#include "sim/replay.h"
#include "tests/test_support.h"
#include "tests/sim/hand_scene.h"

namespace asmv::sim {
namespace {

using ::testing::HasSubstr;

// Task indices of the hand scene, in taught order.
constexpr planner::Vertex kBlock(0), kPin(1), kLid(2);

struct HandValidation {
  std::shared_ptr<const Scene> scene;
  std::shared_ptr<const ReplayResult> replay;
  planner::PrecedenceGraph graph{3, {{kBlock, kPin}, {kBlock, kLid}, {kPin, kLid}}};
};

// The hand scene with the mass properties of its steel parts, as the scene loader computes
// them from the meshes.
Scene SteelScene() {
  Scene scene = testing::MakeScene();
  for (ScenePart& part : scene.parts) part.mass = parts::ComputeMassProperties(part.mesh_P, kDefaultDensity_kg_m3);
  return scene;
}

HandValidation Replayed(Scene scene = SteelScene()) {
  ReplayOptions options;
  options.use_robot = false;
  HandValidation v;
  auto replay = std::make_shared<ReplayResult>(Replay(scene, testing::MakeTrace(), options));
  v.scene = std::make_shared<const Scene>(std::move(scene));
  v.replay = std::move(replay);
  return v;
}

TEST(ValidationTest, TaughtSequenceIsValid) {
  const HandValidation v = Replayed();
  SequenceValidator validator(v.scene, v.replay, v.graph);
  const SequenceVerdict verdict = validator.Judge(std::vector<planner::Vertex>{kBlock, kPin, kLid});
  EXPECT_EQ(verdict.verdict, Verdict::kValid) << (verdict.check ? verdict.check->cause : "");
  EXPECT_TRUE(verdict.violates.empty());
}

// The lid before the pin: the pin's taught path comes down through the lid (the sweep
// behind PC(pin, lid)), so the pin is blocked at step 2 by the lid.
TEST(ValidationTest, PathThroughAPlacedPartIsBlocked) {
  const HandValidation v = Replayed();
  SequenceValidator validator(v.scene, v.replay, v.graph);
  const SequenceVerdict verdict = validator.Judge(std::vector<planner::Vertex>{kBlock, kLid, kPin});
  ASSERT_EQ(verdict.verdict, Verdict::kBlocked);
  EXPECT_EQ(verdict.step, 2);
  EXPECT_EQ(verdict.part, kPin.value());
  ASSERT_TRUE(verdict.check && verdict.check->contact);
  EXPECT_EQ(verdict.check->contact->moving, "pin");
  EXPECT_EQ(verdict.check->contact->obstacle, "lid");
  EXPECT_FALSE(verdict.check->contact->robot);
  EXPECT_GT(verdict.check->contact->depth_m, v.scene->physics.touch_tolerance_m);
  EXPECT_THAT(verdict.check->cause, HasSubstr("runs into lid"));
  EXPECT_EQ(verdict.violates, (std::vector<planner::Edge>{{kPin, kLid}}));
}

// The lid first: its assembled pose is 40 mm above the table with nothing under it, so it
// falls: unstable at step 0, the lid the part that moved, by about the 40 mm it drops.
TEST(ValidationTest, PartInTheAirIsUnstable) {
  const HandValidation v = Replayed();
  SequenceValidator validator(v.scene, v.replay, v.graph);
  const SequenceVerdict verdict = validator.Judge(std::vector<planner::Vertex>{kLid, kBlock, kPin});
  ASSERT_EQ(verdict.verdict, Verdict::kUnstable);
  EXPECT_EQ(verdict.step, 0);
  EXPECT_EQ(verdict.part, kLid.value());
  ASSERT_TRUE(verdict.check && verdict.check->stability);
  const StabilityResult& settle = *verdict.check->stability;
  ASSERT_EQ(settle.first_moved, 0);
  EXPECT_EQ(settle.bodies[0].name, "lid");
  constexpr double kDropTolerance = 5e-3;  // it may land tilted or bounce
  EXPECT_NEAR(settle.bodies[0].drift_m, 0.04, kDropTolerance);
}

// The settle again, on its own: the validator's result bit for bit, and the lid's end pose
// is where that result says it went (its centre of mass moved by drift_m), about 40 mm down.
TEST(ValidationTest, SettleSubassemblyGivesTheValidatorsSettleAndTheEndPoses) {
  const HandValidation v = Replayed();
  SequenceValidator validator(v.scene, v.replay, v.graph);
  ASSERT_EQ(validator.Judge(std::vector<planner::Vertex>{kLid, kBlock, kPin}).verdict,
            Verdict::kUnstable);
  planner::PartSet lid(3);
  lid.insert(kLid);
  const SettledSubassembly again =
      SettleSubassembly(*v.scene, *v.replay, lid, StabilityOptionsFor(*v.scene));
  const std::shared_ptr<const StabilityResult> first = validator.Settled(lid);
  ASSERT_TRUE(first);
  EXPECT_EQ(again.result.verdict, first->verdict);
  EXPECT_EQ(again.result.steps, first->steps);
  ASSERT_EQ(again.result.bodies.size(), 1u);
  EXPECT_EQ(again.result.bodies[0].drift_m, first->bodies[0].drift_m);
  EXPECT_EQ(again.result.bodies[0].tilt_deg, first->bodies[0].tilt_deg);
  EXPECT_EQ(again.parts, (std::vector<planner::Vertex>{kLid}));
  ASSERT_EQ(again.X_WP_end.size(), 1u);
  const TaskReplay& task = v.replay->tasks[kLid.value()];
  const Eigen::Vector3d p_PCm = v.scene->parts[task.scene_part].mass.p_PCm;
  // One pose product each way, coordinates below a metre.
  constexpr double kRounding_m = 1e-12;
  EXPECT_NEAR((again.X_WP_end[0] * p_PCm - task.X_WP_final * p_PCm).norm(),
              again.result.bodies[0].drift_m, kRounding_m);
  constexpr double kDropTolerance = 5e-3;  // it may land tilted or bounce
  EXPECT_NEAR(task.X_WP_final.translation().z() - again.X_WP_end[0].translation().z(), 0.04,
              kDropTolerance);
}

// The pin before the block breaks a mate constraint, yet physics allows it: the 20 mm pin
// stands on the table where the hole will be, and the block comes down around it (its
// 22 mm hole leaves 1 mm each side). Validation checks candidates physically and names the
// constraint they break.
TEST(ValidationTest, CandidateBreakingAMateCanStillBeValid) {
  const HandValidation v = Replayed();
  SequenceValidator validator(v.scene, v.replay, v.graph);
  const SequenceVerdict verdict = validator.Judge(std::vector<planner::Vertex>{kPin, kBlock, kLid});
  EXPECT_EQ(verdict.verdict, Verdict::kValid) << (verdict.check ? verdict.check->cause : "");
  EXPECT_EQ(verdict.violates, (std::vector<planner::Edge>{{kBlock, kPin}}));
}

// A settle at a 0.5 s step with the lid sunk 20 mm into the block and the pin: penetration
// recovery at that step throws the bodies apart, which is a failed simulation, never a
// stable subassembly.
TEST(ValidationTest, AbsurdTimeStepDiverges) {
  Scene scene = SteelScene();
  scene.physics.time_step_s = 0.5;
  scene.physics.settle_time_s = 5.0;
  HandValidation v = Replayed(scene);
  auto replay = std::make_shared<ReplayResult>(*v.replay);
  replay->tasks[kLid.value()].X_WP_final.translation().z() -= 0.02;
  v.replay = replay;
  SequenceValidator validator(v.scene, v.replay, v.graph);
  const SequenceVerdict verdict = validator.Judge(std::vector<planner::Vertex>{kBlock, kPin, kLid});
  ASSERT_EQ(verdict.verdict, Verdict::kDiverged) << (verdict.check ? verdict.check->cause : "");
  EXPECT_EQ(verdict.step, 2);
  EXPECT_THAT(verdict.check->cause, HasSubstr("time step 0.5 s"));
}

// Every subassembly is settled once whatever the number of sequences through it, and the
// lattice's counts by first failure agree with judging each sequence (here: the one
// feasible sequence, valid).
TEST(ValidationTest, LatticeCountsAgreeWithSequences) {
  const HandValidation v = Replayed();
  SequenceValidator validator(v.scene, v.replay, v.graph);
  const auto lattice = planner::SubassemblyLattice::Build(v.graph);
  ASSERT_TRUE(lattice);
  const auto counts = planner::CountByFirstFailure(*lattice, validator.Outcomes(*lattice), kFailureVerdicts);
  EXPECT_EQ(counts.succeeded, 1);
  // Empty, {block}, {block, pin}, {block, pin, lid}: three non-empty subassemblies.
  EXPECT_EQ(validator.settled().size(), 3u);
  validator.Judge(std::vector<planner::Vertex>{kBlock, kPin, kLid});
  EXPECT_EQ(validator.stats().subassemblies_settled, 3u);
}

// The step-by-step replay (one world, parts added one by one, sweeps against where the
// placed parts stand) reaches the same verdict at the same step as the validator on every
// order of the three parts.
TEST(ValidationTest, StepByStepReplayAgreesOnEveryOrder) {
  const HandValidation v = Replayed();
  SequenceValidator validator(v.scene, v.replay, v.graph);
  std::vector<planner::Vertex> order = {kBlock, kPin, kLid};
  do {
    const SequenceVerdict lattice = validator.Judge(order);
    const SequenceVerdict replayed = ReplaySequence(*v.scene, *v.replay, order);
    EXPECT_EQ(replayed.verdict, lattice.verdict) << order[0] << order[1] << order[2];
    EXPECT_EQ(replayed.step, lattice.step) << order[0] << order[1] << order[2];
  } while (std::next_permutation(order.begin(), order.end()));
}

TEST(ValidationTest, SameResultsForAnyJobCount) {
  const HandValidation v = Replayed();
  ValidationOptions two;
  two.jobs = 2;
  SequenceValidator one_job(v.scene, v.replay, v.graph);
  SequenceValidator two_jobs(v.scene, v.replay, v.graph, two);
  std::vector<std::vector<planner::Vertex>> all;
  std::vector<planner::Vertex> order = {kBlock, kPin, kLid};
  do all.push_back(order);
  while (std::next_permutation(order.begin(), order.end()));
  one_job.Prepare(all);
  two_jobs.Prepare(all);
  ASSERT_EQ(one_job.settled().size(), two_jobs.settled().size());
  for (const auto& [parts, result] : one_job.settled()) {
    const auto& other = *two_jobs.settled().at(parts);
    ASSERT_EQ(result->bodies.size(), other.bodies.size());
    for (size_t b = 0; b < result->bodies.size(); ++b) {
      EXPECT_EQ(result->bodies[b].drift_m, other.bodies[b].drift_m);  // bit for bit
      EXPECT_EQ(result->bodies[b].tilt_deg, other.bodies[b].tilt_deg);
    }
    EXPECT_EQ(result->steps, other.steps);
  }
}

// Sequences of a shipped scene judged both ways: by the lattice (each subassembly settled
// once, fresh) and step by step (one world, parts added in order, settled after each). Checks
// every feasible sequence, or `sample` of them drawn with seed `seed` when `sample` > 0.
// Returns how many sequences fail.
int ExpectStepByStepAgreesWithTheLattice(const std::string& scene, int sample = 0,
                                         uint64_t seed = 1) {
  PlanRequest request;
  request.scene_path = asmv::testing::SourceDir() + "/scenes/" + scene;
  request.options.sequence_limit = sample > 0 ? 1 : 0;
  const auto plan = std::make_shared<const PlanResult>(RunPlanPipeline(request));
  const std::shared_ptr<const ReplayResult> replay(plan, &plan->replay);
  std::vector<std::vector<planner::Vertex>> sequences = plan->sequences;
  if (sample > 0) {
    const planner::AssemblyTree tree(plan->graph);
    sequences = tree.Sample(planner::SequenceIndex(plan->graph), sample, seed);
  }
  SequenceValidator validator(plan->scene, replay, plan->graph);
  int failing = 0;
  for (const std::vector<planner::Vertex>& sequence : sequences) {
    const SequenceVerdict lattice = validator.Judge(sequence);
    const SequenceVerdict replayed = ReplaySequence(*plan->scene, plan->replay, sequence);
    EXPECT_EQ(replayed.verdict, lattice.verdict) << scene;
    EXPECT_EQ(replayed.step, lattice.step) << scene;
    failing += lattice.verdict != Verdict::kValid;
  }
  return failing;
}

// The shipped bridge: for each of its 12 feasible sequences the step-by-step replay reaches
// the lattice's verdict at the same step (scenes/bridge/README.md has them worked by hand;
// tests/tools/validate_command_test.cc checks those).
TEST(ValidationTest, BridgeStepByStepReplayAgreesWithTheLattice) {
  EXPECT_EQ(ExpectStepByStepAgreesWithTheLattice("bridge"), 7);  // 4 unstable + 3 blocked
}

// All 10 die-set sequences: every one stands (scenes/die-set/README.md, "Validation").
TEST(ValidationTest, DieSetStepByStepReplayAgreesWithTheLattice) {
  EXPECT_EQ(ExpectStepByStepAgreesWithTheLattice("die-set"), 0);
}

// A seeded sample of 50 of the pendulum's 840 sequences: every one stands
// (scenes/pendulum/README.md, "Validation").
TEST(ValidationTest, PendulumSampleStepByStepReplayAgreesWithTheLattice) {
  EXPECT_EQ(ExpectStepByStepAgreesWithTheLattice("pendulum", 50, 1), 0);
}

}  // namespace
}  // namespace asmv::sim
