// The paper's tables from the shipped scenes' geometry and teaching traces: replay, sweeps
// and deduction, for the committed trace and for traces synthesized with ten other seeds,
// cross-checked cell by cell with --check-all answers and with an independent dense
// sampled overlap test.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "planner/assembly_tree.h"
#include "planner/deduction.h"
#include "planner/sequence_count.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/sweep_oracle.h"
#include "sim/trace.h"
#include "sim/trace_synth.h"
#include "tests/sim/paper_tables.h"
#include "tests/sim/sampled_overlap.h"
#include "tests/test_support.h"

namespace asmv::sim {
namespace {

using Matrix = std::vector<std::vector<int>>;
using ::asmv::testing::PaperTable;
constexpr int X = planner::kUnset;

// Loads a shipped scene and its shapes once per test binary.
struct Shipped {
  Scene scene;
  std::vector<std::vector<parts::CollisionShape>> shapes;
};
const Shipped& LoadShipped(const std::string& name) {
  static std::map<std::string, Shipped> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Shipped s;
    s.scene = LoadScene(::asmv::testing::SourceDir() + "/scenes/" + name + "/scene.yaml");
    for (const ScenePart& part : s.scene.parts) s.shapes.push_back(PartCollisionShapes(part, {}));
    it = cache.emplace(name, std::move(s)).first;
  }
  return it->second;
}

ReplayResult ReplayShipped(const Shipped& shipped, const Trace& trace, bool use_robot = true) {
  ReplayOptions options;
  options.part_shapes = shipped.shapes;
  options.use_robot = use_robot;
  return Replay(shipped.scene, trace, options);
}

void ExpectUsable(const ReplayResult& replay) {
  for (const TaskReplay& task : replay.tasks) {
    EXPECT_TRUE(task.unreachable.empty()) << task.part << ": unreachable from sample " << task.unreachable[0].index;
    EXPECT_FALSE(task.mates.empty()) << task.part << ": no mate; nearest " << (task.miss ? task.miss->reference_frame : "");
  }
}

Matrix Cells(const planner::DeductionResult& d) { return d.cells; }

std::string Show(const Matrix& m) {
  std::string text;
  for (const auto& row : m) {
    for (int v : row) text += (v == X ? "  ." : (v >= 0 ? "  " : " ") + std::to_string(v));
    text += "\n";
  }
  return text;
}

class ShippedSceneTest : public ::testing::TestWithParam<PaperTable> {};

TEST_P(ShippedSceneTest, CommittedTraceGivesThePapersTable) {
  const PaperTable& paper = GetParam();
  const Shipped& shipped = LoadShipped(paper.scene);
  const Trace trace = LoadTrace(shipped.scene.trace_path);
  const ReplayResult replay = ReplayShipped(shipped, trace);
  ExpectUsable(replay);
  SweepOracle oracle(shipped.scene, replay);
  const planner::DeductionResult d = planner::Deduce(static_cast<int>(replay.tasks.size()), oracle);
  EXPECT_EQ(Cells(d), paper.cells) << "got\n" << Show(Cells(d)) << "paper\n" << Show(paper.cells);
  EXPECT_EQ(d.geometric_checks, paper.geometric_checks);
  const planner::SequenceCount count = planner::CountSequences(d.Graph());
  EXPECT_TRUE(count.exact);
  EXPECT_EQ(count.lower, paper.sequences);
}

TEST_P(ShippedSceneTest, DirectConstraintsHaveTheirDesignedReasons) {
  // The sweeps of each scene's README: the paper's PC(P3, P4) on the die-set; the second
  // pillar under the crossbar and the pendulum's slide under the cover on the pendulum.
  // Every other direct constraint is a mate, the cover's three included.
  const std::string& name = GetParam().scene;
  const std::set<std::pair<int, int>> sweeps =
      name == "die-set" ? std::set<std::pair<int, int>>{{3, 4}} : std::set<std::pair<int, int>>{{3, 7}, {8, 9}};
  const Shipped& shipped = LoadShipped(name);
  const ReplayResult replay = ReplayShipped(shipped, LoadTrace(shipped.scene.trace_path));
  SweepOracle oracle(shipped.scene, replay);
  const planner::DeductionResult d = planner::Deduce(static_cast<int>(replay.tasks.size()), oracle);
  for (const auto& [cell, answer] : d.answers) {
    if (!answer.holds) continue;
    const planner::Reason expected = sweeps.count({cell.first.value(), cell.second.value()}) ? planner::Reason::kPartSweep : planner::Reason::kMate;
    EXPECT_EQ(answer.reason, expected) << "m(" << cell.first << "," << cell.second << "): " << answer.detail;
  }
}

TEST_P(ShippedSceneTest, TenOtherNoiseSeedsGiveTheSameTable) {
  const PaperTable& paper = GetParam();
  const Shipped& shipped = LoadShipped(paper.scene);
  const KeyframeFile keyframes = LoadKeyframes(shipped.scene.keyframes_path);
  for (std::uint64_t seed = 101; seed <= 110; ++seed) {
    SynthOptions options;
    options.seed = seed;
    // The parts' paths decide the table; the arm is checked on the committed trace.
    const ReplayResult replay = ReplayShipped(shipped, SynthesizeTrace(keyframes, options), false);
    ExpectUsable(replay);
    SweepOracle oracle(shipped.scene, replay);
    const planner::DeductionResult d = planner::Deduce(static_cast<int>(replay.tasks.size()), oracle);
    EXPECT_EQ(Cells(d), paper.cells) << "seed " << seed << ": got\n" << Show(Cells(d));
  }
}

TEST_P(ShippedSceneTest, EveryCellAgreesWithCheckAllAndDenseSampling) {
  const PaperTable& paper = GetParam();
  const Shipped& shipped = LoadShipped(paper.scene);
  const ReplayResult replay = ReplayShipped(shipped, LoadTrace(shipped.scene.trace_path), false);
  SweepOracle oracle(shipped.scene, replay);
  planner::DeductionOptions all;
  all.check_all = true;
  const planner::DeductionResult d = planner::Deduce(static_cast<int>(replay.tasks.size()), oracle, all);
  const int n = static_cast<int>(replay.tasks.size());
  // Every cell asked (m(0,1) too): a 1 of the paper is a direct answer, a 0 is none.
  EXPECT_EQ(d.geometric_checks, n * (n + 1) / 2);
  // Sampled overlap: columns every 0.5 mm, points every 1.5 mm (finer than every clearance
  // that keeps a pair free and coarser than nothing the sweeps rely on).
  constexpr double kColumnSpacingM = 0.5e-3;
  constexpr double kPointStepM = 1.5e-3;
  std::vector<testing::ColumnSolid> solids;
  const double tolerance = shipped.scene.physics.touch_tolerance_m;
  std::vector<std::vector<Eigen::Vector3d>> any_points, deep_points;  // interior points of each part
  for (const TaskReplay& task : replay.tasks) {
    solids.emplace_back(shipped.scene.parts[task.scene_part].mesh_P, kColumnSpacingM);
    any_points.push_back(solids.back().InteriorPoints(kPointStepM, 0.0));
    deep_points.push_back(solids.back().InteriorPoints(kPointStepM, tolerance));
  }
  for (int j = 1; j <= n; ++j) {
    for (int i = 0; i < j; ++i) {
      const planner::DirectAnswer& answer = d.answers.at({planner::PartIndex(i), planner::PartIndex(j)});
      const int expected = paper.cells[i][j - 1];
      const std::string cell = "m(" + std::to_string(i) + "," + std::to_string(j) + ")";
      if (expected == 1) {
        EXPECT_TRUE(answer.holds) << cell;
      }
      if (expected == 0) {
        EXPECT_FALSE(answer.holds) << cell << ": " << answer.detail;
      }
      if (i == 0 || (answer.holds && answer.reason == planner::Reason::kMate)) continue;
      const TaskReplay& a = replay.tasks[i - 1];
      const TaskReplay& b = replay.tasks[j - 1];
      if (answer.holds) {
        EXPECT_GE(testing::FirstSampledOverlap(solids[i - 1], a.X_WP, any_points[j - 1], b.X_WP_final, kPointStepM, 0.0), 0)
            << cell << ": the sweep hit " << b.part << " but dense sampling finds no overlap";
      } else {
        EXPECT_EQ(testing::FirstSampledOverlap(solids[i - 1], a.X_WP, deep_points[j - 1], b.X_WP_final, kPointStepM,
                                               tolerance),
                  -1)
            << cell << ": dense sampling finds " << a.part << " inside " << b.part << " but the sweep does not";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedSceneTest,
                         ::testing::Values(::asmv::testing::PaperTable1(), ::asmv::testing::PaperTable2()),
                         [](const auto& info) { return info.param.scene == "die-set" ? std::string("DieSet") : std::string("Pendulum"); });

}  // namespace
}  // namespace asmv::sim
