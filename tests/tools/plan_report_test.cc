// The plan report (tools/report/plan_report.h): the words of replay findings and mates, the
// direct constraints as a precedence file, and the layout of `asmv plan` on a result made
// here by hand.

#include "tools/report/plan_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "planner/deduction.h"
#include "tools/base/constants.h"

namespace asmv::report {
namespace {

using ::testing::HasSubstr;

sim::ReplayFinding Collision(double time_s, double depth_m) {
  sim::ReplayCollision c;
  c.moving = "pin";
  c.obstacle = "block";
  c.sample = 32;
  c.time_s = time_s;
  c.depth_m = depth_m;
  return sim::ReplayFinding{2, "pin", c};
}

TEST(FindingTextTest, ACollisionNamesTaskSampleTimeAndDepth) {
  // Time to 4 significant digits, depth in millimetres with 3 decimals.
  EXPECT_EQ(FindingText(Collision(3.2, 0.02)),
            "task 2 (pin): pin collides with block at sample 32 (t = 3.2 s), depth 20.000 mm");
  EXPECT_EQ(FindingText(Collision(12.34567, 0.0001234)),
            "task 2 (pin): pin collides with block at sample 32 (t = 12.35 s), depth 0.123 mm");
}

TEST(FindingTextTest, ASnapOffTheAssembledPoseNamesTheFrameAndTheDistance) {
  const sim::ReplayFinding snap{3, "lid", sim::SnapOffAssembled{"block", "top", 0.0015, 0.0}};
  EXPECT_EQ(FindingText(snap),
            "part 'lid': snapped onto block.top, 1.500 mm from its assembled pose");
  EXPECT_EQ(FindingLines({snap, Collision(3.2, 0.02)}),
            (std::vector<std::string>{FindingText(snap), FindingText(Collision(3.2, 0.02))}));
}

sim::PlanMate LidOnBlock() {
  // Released 2 mm off and half a degree turned.
  return sim::PlanMate{3, "lid", sim::Mate{1, "block", "top", "bottom", 0.002, 0.5 * kRadPerDeg}};
}

TEST(MateTextTest, MillimetresAndDegreesWithTwoDecimals) {
  EXPECT_EQ(MateText(LidOnBlock()), "lid.bottom -> block.top (released 2.00 mm, 0.50 deg off)");
  const Json json = MatesJson({LidOnBlock()});
  ASSERT_EQ(json.size(), 1u);
  EXPECT_EQ(json[0].dump(),
            R"({"part":"lid","alignment_frame":"bottom","reference_part":"block",)"
            R"("reference_frame":"top","release_distance_m":0.002,"release_angle_rad":)" +
                Json(0.5 * kRadPerDeg).dump() + "}");
}

// P2 must follow P1 (a mate); nothing else holds.
class OneMate : public planner::GeometricOracle {
 public:
  planner::DirectAnswer Check(planner::PartIndex i, planner::PartIndex j) override {
    planner::DirectAnswer answer;
    if (i == planner::PartIndex(1) && j == planner::PartIndex(2)) {
      answer.holds = true;
      answer.reason = planner::Reason::kMate;
      answer.detail = "lid.bottom -> block.top";
    }
    return answer;
  }
};

sim::PlanResult HandMadePlan() {
  sim::PlanResult plan;
  plan.parts = {"block", "lid"};
  OneMate oracle;
  plan.deduction = planner::Deduce(2, oracle);
  plan.graph = plan.deduction.Graph();
  plan.count = planner::CountSequences(plan.graph);
  plan.sequences = {{planner::Vertex(0), planner::Vertex(1)}};
  plan.mates = {LidOnBlock()};
  plan.warnings = {Collision(3.2, 0.02)};
  plan.sweeps = 1;
  plan.casts = 5;
  plan.timings = {{"scene", 0.25}, {"replay", 1.5}};
  return plan;
}

TEST(DirectConstraintsTest, TheOraclesDirectAnswersOverThePlansParts) {
  // m(0,1) = 1 is set without asking and m(0,2) is inferred through P1: only (1, 2) was asked.
  const planner::PrecedenceSpec spec = DirectConstraints(HandMadePlan());
  EXPECT_EQ(spec.parts, (std::vector<std::string>{"block", "lid"}));
  ASSERT_EQ(spec.direct.size(), 1u);
  EXPECT_EQ(spec.direct[0].before, planner::PartIndex(1));
  EXPECT_EQ(spec.direct[0].after, planner::PartIndex(2));
  EXPECT_EQ(spec.direct[0].reason, planner::Reason::kMate);
  EXPECT_EQ(spec.direct[0].detail, "lid.bottom -> block.top");
}

TEST(PlanTextTest, SectionsInOrder) {
  const sim::PlanResult plan = HandMadePlan();
  const std::string text = PlanText(plan, false);
  EXPECT_THAT(text, HasSubstr("\nconstraints:\n"));
  EXPECT_THAT(
      text,
      HasSubstr("\nmates:\n  lid.bottom -> block.top (released 2.00 mm, 0.50 deg off)\n"
                "\nwarnings:\n  task 2 (pin): pin collides with block at sample 32 (t = 3.2 s), "
                "depth 20.000 mm\n"
                "\nfeasible sequences: 1\n0  block lid\n"));
  EXPECT_EQ(text.find("timings"), std::string::npos);
  EXPECT_THAT(PlanText(plan, true), HasSubstr("\ntimings:\n  scene: 0.250 s\n  replay: 1.500 s\n"
                                              "  sweeps made: 1, convex casts: 5\n"));
  sim::PlanResult clean = plan;
  clean.warnings.clear();
  EXPECT_EQ(PlanText(clean, false).find("warnings"), std::string::npos);
}

TEST(PlanJsonTest, ThePlannersKeysThenMatesWarningsSweepsAndCasts) {
  const Json json = PlanJson(HandMadePlan(), true);
  std::vector<std::string> keys;
  for (const auto& item : json.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"parts", "matrix", "geometric_checks", "inferred",
                                            "constraints", "mates", "warnings", "sequence_count",
                                            "sequences", "sweeps", "casts", "timings_s"}));
  EXPECT_EQ(json["warnings"][0], FindingText(Collision(3.2, 0.02)));
  EXPECT_EQ(json["sequence_count"], "1");
  EXPECT_EQ(json["sequences"].dump(), R"([["block","lid"]])");
  EXPECT_EQ(json["timings_s"].dump(), R"({"scene":0.25,"replay":1.5})");
  EXPECT_FALSE(PlanJson(HandMadePlan(), false).contains("timings_s"));
}

}  // namespace
}  // namespace asmv::report
