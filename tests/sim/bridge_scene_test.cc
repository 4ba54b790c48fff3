// The bridge (scenes/bridge/README.md), the shipped scene whose precedence admits sequences
// that physics refutes. From the committed scene and trace: the taught replay is clean, the
// precedence has one constraint between parts (post_a before the beam, a mate) and 12
// sequences, and with robot sweeps the gripper placing post_b passes through the tower. The
// README's hand-worked verdicts are derived again from the geometry alone: a static support
// test (each part's centre of mass over what it rests on) and the sweeps.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "planner/assembly_tree.h"
#include "planner/deduction.h"
#include "planner/sequence_count.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/sweep_oracle.h"
#include "sim/trace.h"
#include "tests/test_support.h"

namespace asmv::sim {
namespace {

using Eigen::Vector3d;

// Taught order, the paper's indices: 0 is the workstation.
constexpr int kPostA = 1, kPostB = 2, kBeam = 3, kTower = 4;

struct Bridge {
  Scene scene;
  ReplayResult replay;
};

// The committed scene replayed with its committed trace and the robot, once per binary.
const Bridge& Load() {
  static const Bridge bridge = [] {
    Bridge b;
    b.scene = LoadScene(::asmv::testing::SourceDir() + "/scenes/bridge/scene.yaml");
    b.replay = Replay(b.scene, LoadTrace(b.scene.trace_path));
    return b;
  }();
  return bridge;
}

std::string Names(const Bridge& b, const std::vector<int>& taught_indices) {
  std::string text;
  for (int i : taught_indices) text += (text.empty() ? "" : " ") + b.replay.tasks[i - 1].part;
  return text;
}

TEST(BridgeSceneTest, TaughtReplayIsReachableMatedAndCollisionFree) {
  const Bridge& b = Load();
  ASSERT_EQ(b.replay.tasks.size(), 4u);
  EXPECT_TRUE(ReplayFindings(b.replay).empty());
  const std::vector<std::string> ids = {"post_a", "post_b", "beam", "tower"};
  for (size_t k = 0; k < b.replay.tasks.size(); ++k) {
    const TaskReplay& task = b.replay.tasks[k];
    EXPECT_EQ(task.part, ids[k]);
    EXPECT_TRUE(task.unreachable.empty()) << task.part;
    EXPECT_TRUE(task.collisions.empty()) << task.part;
    ASSERT_EQ(task.mates.size(), 1u) << task.part;
  }
  // The beam is located by post_a's top; the other three stand on the table's frames.
  EXPECT_EQ(b.replay.tasks[kBeam - 1].mates[0].reference_owner, kPostA);
  for (int k : {kPostA, kPostB, kTower}) {
    EXPECT_EQ(b.replay.tasks[k - 1].mates[0].reference_owner, 0);
  }
}

TEST(BridgeSceneTest, OnlyPostABeforeTheBeamAmongPartsAndTwelveSequences) {
  const Bridge& b = Load();
  SweepOracle oracle(b.scene, b.replay);
  const planner::DeductionResult d = planner::Deduce(4, oracle);
  // Row 0: every part but the beam mates with a table frame (the beam's cell is implied
  // through post_a); among parts only m(1,3), the beam's mate on post_a.
  const std::vector<std::vector<int>> expected = {
      {1, 1, -1, 1},
      {planner::kUnset, 0, 1, 0},
      {planner::kUnset, planner::kUnset, 0, 0},
      {planner::kUnset, planner::kUnset, planner::kUnset, 0},
  };
  EXPECT_EQ(d.cells, expected);
  std::set<std::pair<int, int>> direct_between_parts;
  for (const auto& [cell, answer] : d.answers) {
    if (cell.first.is_workstation() || !answer.holds) continue;
    direct_between_parts.insert({cell.first.value(), cell.second.value()});
    EXPECT_EQ(answer.reason, planner::Reason::kMate) << answer.detail;
  }
  EXPECT_EQ(direct_between_parts, (std::set<std::pair<int, int>>{{kPostA, kBeam}}));
  // One constraint on four parts: half of the 4! = 24 orders.
  const planner::SequenceCount count = planner::CountSequences(d.Graph());
  ASSERT_TRUE(count.exact);
  EXPECT_EQ(count.lower, 12);
}

TEST(BridgeSceneTest, RobotSweepsPutPostBBeforeTheTowerAndTheBeam) {
  const Bridge& b = Load();
  SweepOracleOptions options;
  options.robot_sweeps = true;
  SweepOracle oracle(b.scene, b.replay, options);
  // The palm (gripper_base: 45..95 mm above the TCP, 200 mm along the closing direction)
  // slides in at 135..185 mm above the table; the tower rises to 180 mm, 10 mm behind post_b.
  const planner::DirectAnswer tower = oracle.Check(planner::PartIndex(kPostB), planner::PartIndex(kTower));
  ASSERT_TRUE(tower.holds);
  EXPECT_EQ(tower.reason, planner::Reason::kRobotSweep);
  ASSERT_TRUE(tower.hit);
  EXPECT_EQ(tower.hit->moving_body, "gripper_base");
  EXPECT_GT(tower.hit->depth_m, b.scene.physics.touch_tolerance_m);
  // The fingers hold post_b from above, up to 35 mm above its top: through the beam.
  const planner::DirectAnswer beam = oracle.Check(planner::PartIndex(kPostB), planner::PartIndex(kBeam));
  ASSERT_TRUE(beam.holds);
  EXPECT_EQ(beam.reason, planner::Reason::kRobotSweep);
  ASSERT_TRUE(beam.hit);
  EXPECT_EQ(beam.hit->moving_body.rfind("finger_", 0), 0u) << beam.hit->moving_body;
  // Nothing else: post_a's and the beam's tasks stay clear of the parts placed after them.
  EXPECT_FALSE(oracle.Check(planner::PartIndex(kPostA), planner::PartIndex(kPostB)).holds);
  EXPECT_FALSE(oracle.Check(planner::PartIndex(kPostA), planner::PartIndex(kTower)).holds);
  EXPECT_FALSE(oracle.Check(planner::PartIndex(kBeam), planner::PartIndex(kTower)).holds);
  const planner::DeductionResult d = planner::Deduce(4, oracle);
  // post_a and post_b before the beam, post_b before the tower: b first (3 orders of a, m,
  // t with a before m) or a b first (2): 5.
  EXPECT_EQ(planner::CountSequences(d.Graph()).lower, 5);
}

// ---- the hand-worked verdicts -----------------------------------------------------------

// A part's collision box at its assembled pose, in the world (the bridge's parts are single
// boxes with axes along the world's).
struct WorldBox {
  Vector3d lo, hi;
};
WorldBox AssembledBox(const ScenePart& part) {
  EXPECT_EQ(part.collision_shapes.size(), 1u) << part.id;
  const auto& box = std::get<parts::BoxShape>(part.collision_shapes.at(0));
  EXPECT_TRUE(part.X_WP_assembled->linear().isIdentity(0)) << part.id;
  const Vector3d centre = *part.X_WP_assembled * box.X_PS.translation();
  return {centre - box.half_extents_m, centre + box.half_extents_m};
}

// Heights that coincide: written in whole millimetres, read back through float STL and
// the mm -> m conversion.
constexpr double kSameHeight_m = 1e-9;

// Static support: every part of `present` (scene indices) rests with its centre of mass
// strictly inside the bounding rectangle of the faces it sits on, the table's top or the
// tops of present parts at its bottom's height. For the bridge the faces a part sits on
// share their y range, so that rectangle is their convex hull, the support polygon.
bool RestsStatically(const Scene& scene, const std::vector<int>& present) {
  for (int p : present) {
    const ScenePart& part = scene.parts[p];
    const WorldBox box = AssembledBox(part);
    const Vector3d com = *part.X_WP_assembled * part.mass.p_PCm;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    Vector3d lo = Vector3d::Constant(kInf), hi = Vector3d::Constant(-kInf);
    auto add_face = [&](const Vector3d& a, const Vector3d& b) {  // a rectangle in x, y
      const Vector3d l = a.cwiseMax(box.lo), h = b.cwiseMin(box.hi);
      if (l.x() >= h.x() || l.y() >= h.y()) return;  // no area in common
      lo = lo.cwiseMin(l);
      hi = hi.cwiseMax(h);
    };
    if (std::abs(box.lo.z()) < kSameHeight_m) add_face(box.lo, box.hi);  // on the table
    for (int q : present) {
      const WorldBox under = AssembledBox(scene.parts[q]);
      if (q != p && std::abs(under.hi.z() - box.lo.z()) < kSameHeight_m) {
        add_face(under.lo, under.hi);
      }
    }
    if (!(com.x() > lo.x() && com.x() < hi.x() && com.y() > lo.y() && com.y() < hi.y())) {
      return false;  // no support, or the centre of mass outside it
    }
  }
  return true;
}

TEST(BridgeSceneTest, BeamOnPostAAloneHasItsCentreOfMass80mmPastTheEdge) {
  const Bridge& b = Load();
  const ScenePart& beam = b.scene.parts[b.replay.tasks[kBeam - 1].scene_part];
  const WorldBox post_a = AssembledBox(b.scene.parts[b.replay.tasks[kPostA - 1].scene_part]);
  // Hand calculation (README): the beam's centre is midway between the posts (x = 0 in the
  // world), post_a spans x -120..-80 mm: 80 mm past its inner edge.
  // Exact polyhedral integrals of a box: only rounding of the mm -> m conversion is left.
  constexpr double kIntegralRounding_m = 1e-9;
  constexpr double kIntegralRounding_kg = 1e-9;
  const Vector3d com = *beam.X_WP_assembled * beam.mass.p_PCm;
  EXPECT_NEAR(com.x() - post_a.hi.x(), 0.080, kIntegralRounding_m);
  // 260 x 40 x 20 mm of aluminium (2700 kg/m^3): 0.000208 m^3 x 2700 = 0.5616 kg.
  EXPECT_NEAR(beam.mass.mass_kg, 0.5616, kIntegralRounding_kg);
}

// One row of the README's table: a sequence in tree order, its verdict and the 0-based step
// of its first failing placement (-1 when valid).
struct Verdict {
  std::string sequence;
  std::string verdict;
  int step = -1;
  bool operator==(const Verdict&) const = default;
};
void PrintTo(const Verdict& v, std::ostream* os) {
  *os << v.sequence << ": " << v.verdict << " at " << v.step;
}

TEST(BridgeSceneTest, HandWorkedVerdictsFollowFromSupportAndSweeps) {
  const Bridge& b = Load();
  // scenes/bridge/README.md, "Verdicts": 5 valid, 4 unstable, 3 blocked.
  const std::vector<Verdict> readme = {
      {"post_a post_b tower beam", "valid", -1},   {"post_a post_b beam tower", "valid", -1},
      {"post_a tower post_b beam", "blocked", 2},  {"post_a tower beam post_b", "unstable", 2},
      {"post_a beam post_b tower", "unstable", 1}, {"post_a beam tower post_b", "unstable", 1},
      {"post_b post_a tower beam", "valid", -1},   {"post_b post_a beam tower", "valid", -1},
      {"post_b tower post_a beam", "valid", -1},   {"tower post_a post_b beam", "blocked", 2},
      {"tower post_a beam post_b", "unstable", 2}, {"tower post_b post_a beam", "blocked", 1},
  };

  // A placement of p is blocked when its task (part or robot) passes through a part q
  // already there. For q taught before p the taught replay had q in place and met nothing
  // (the test above); for q taught after p, the sweep oracle with robot sweeps says.
  SweepOracleOptions options;
  options.robot_sweeps = true;
  SweepOracle oracle(b.scene, b.replay, options);
  std::map<std::pair<int, int>, bool> passes_through;
  for (int i = 1; i <= 4; ++i) {
    for (int j = i + 1; j <= 4; ++j) {
      const planner::DirectAnswer a = oracle.Check(planner::PartIndex(i), planner::PartIndex(j));
      passes_through[{i, j}] = a.holds && a.reason != planner::Reason::kMate;
    }
  }
  SweepOracle parts_only(b.scene, b.replay);
  const planner::AssemblyTree tree(planner::Deduce(4, parts_only).Graph());
  std::vector<Verdict> derived;
  for (planner::AssemblyTree::Cursor c = tree.Begin(); !c.done(); c.Next()) {
    std::vector<int> sequence;  // taught indices
    for (planner::Vertex v : c.sequence()) sequence.push_back(planner::PartOf(v).value());
    Verdict verdict{Names(b, sequence), "valid", -1};
    std::vector<int> present;  // scene indices
    for (int k = 0; k < static_cast<int>(sequence.size()) && verdict.step < 0; ++k) {
      const int p = sequence[k];
      for (int step = 0; step < k; ++step) {
        if (sequence[step] > p && passes_through[{p, sequence[step]}])
          verdict = {verdict.sequence, "blocked", k};
      }
      if (verdict.step >= 0) break;
      present.push_back(b.replay.tasks[p - 1].scene_part);
      if (!RestsStatically(b.scene, present)) verdict = {verdict.sequence, "unstable", k};
    }
    derived.push_back(verdict);
  }
  EXPECT_EQ(derived, readme);
}

}  // namespace
}  // namespace asmv::sim
