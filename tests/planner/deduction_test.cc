#include "planner/deduction.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "planner/precedence_file.h"
#include "tests/planner/planner_test_util.h"
#include "tests/test_support.h"

namespace asmv::planner {
namespace {

constexpr int X = kUnset;

// Table 1 of the paper (die-set), rows P0..P5, columns P1..P6.
const std::vector<std::vector<int>> kTable1 = {
    {1, -1, -1, -1, -1, -1}, {X, 1, 1, -1, -1, 1}, {X, X, 0, 1, -1, 0},
    {X, X, X, 1, -1, 0},     {X, X, X, X, 1, 0},   {X, X, X, X, X, 0},
};

// Table 2 of the paper (pendulum), rows P0..P8, columns P1..P9.
const std::vector<std::vector<int>> kTable2 = {
    {1, -1, -1, -1, -1, -1, -1, -1, -1}, {X, 1, 1, 1, 1, 1, -1, -1, -1},
    {X, X, 0, 0, 0, 0, 1, 0, -1},        {X, X, X, 0, 0, 0, 1, 0, -1},
    {X, X, X, X, 0, 0, 0, 0, 1},         {X, X, X, X, X, 0, 0, 0, 1},
    {X, X, X, X, X, X, 0, 1, -1},        {X, X, X, X, X, X, X, 0, 1},
    {X, X, X, X, X, X, X, X, 1},
};

// An oracle that answers from a table's 1-cells and counts how often it is asked.
class TableOracle : public GeometricOracle {
 public:
  explicit TableOracle(const std::vector<std::vector<int>>& table) : table_(table) {}
  DirectAnswer Check(PartIndex i, PartIndex j) override {
    ++calls;
    asked.push_back({i, j});
    return {table_[i.value()][j.value() - 1] == kDirect, Reason::kGiven, "", std::nullopt};
  }
  int calls = 0;
  std::vector<std::pair<PartIndex, PartIndex>> asked;

 private:
  const std::vector<std::vector<int>>& table_;
};

TEST(DeductionTest, DieSetGivesTable1With11Checks) {
  TableOracle oracle(kTable1);
  const DeductionResult result = Deduce(6, oracle);
  EXPECT_EQ(result.cells, kTable1);
  EXPECT_EQ(result.geometric_checks, 11);  // paper-notes.md: 11 checks for Table 1
  EXPECT_EQ(oracle.calls, 11);
  EXPECT_EQ(result.inferred, 9);  // the -1 cells of Table 1
}

TEST(DeductionTest, PendulumGivesTable2With30Checks) {
  TableOracle oracle(kTable2);
  const DeductionResult result = Deduce(9, oracle);
  EXPECT_EQ(result.cells, kTable2);
  EXPECT_EQ(result.geometric_checks, 30);  // the paper: "only 30 geometric checks"
  EXPECT_EQ(result.inferred, 14);          // the -1 cells of Table 2
}

TEST(DeductionTest, FromPrecedenceFilesMatchesTables) {
  for (const auto& [file, table] :
       {std::pair{"die-set.yaml", &kTable1}, std::pair{"pendulum.yaml", &kTable2}}) {
    const PrecedenceSpec spec =
        LoadPrecedenceFile(asmv::testing::SourceDir() + "/tests/data/precedence/" + file);
    StatedOracle oracle(spec);
    EXPECT_EQ(Deduce(static_cast<int>(spec.parts.size()), oracle).cells, *table) << file;
  }
}

TEST(DeductionTest, NeverAsksAboutFirstPartOnWorkstationOrInferableCells) {
  TableOracle oracle(kTable1);
  const DeductionResult result = Deduce(6, oracle);
  for (const auto& [i, j] : oracle.asked) {
    EXPECT_FALSE(i == kWorkstation && j == PartIndex(1));
    EXPECT_NE(result.at(i, j), kImplied) << "asked about inferable cell " << i << "," << j;
  }
}

TEST(DeductionTest, ImpliedCellsNameTheirIntermediatePart) {
  TableOracle oracle(kTable1);
  const DeductionResult result = Deduce(6, oracle);
  // m(2,5) = -1 through P4: PC(P2,P4) and PC(P4,P5); paper-notes.md's example.
  EXPECT_EQ(result.implied_via.at({PartIndex(2), PartIndex(5)}), PartIndex(4));
  for (const auto& [cell, u] : result.implied_via) {
    EXPECT_NE(result.at(cell.first, u), kNone);
    EXPECT_NE(result.at(u, cell.second), kNone);
  }
}

TEST(DeductionTest, CheckAllAsksEveryCellAndKeepsTheClosure) {
  // An oracle that says every implied pair is also direct (as a sweep might), so that
  // check-all turns those cells into 1s while the closure stays the same.
  TableOracle base(kTable2);
  const DeductionResult normal = Deduce(9, base);
  std::vector<std::vector<int>> all_direct = kTable2;
  for (auto& row : all_direct) {
    for (int& v : row) v = v == kImplied ? kDirect : v;
  }
  TableOracle oracle(all_direct);
  const DeductionResult checked = Deduce(9, oracle, {.check_all = true});
  EXPECT_EQ(checked.geometric_checks, 9 * 10 / 2);  // every cell of the upper triangle
  EXPECT_EQ(checked.answers.size(), 45u);
  EXPECT_EQ(checked.Graph().TransitiveClosure(), normal.Graph().TransitiveClosure());
  EXPECT_EQ(checked.at(PartIndex(2), PartIndex(9)), kDirect);
  EXPECT_EQ(normal.at(PartIndex(2), PartIndex(9)), kImplied);
}

TEST(DeductionTest, GraphDropsWorkstationRow) {
  TableOracle oracle(kTable1);
  const PrecedenceGraph graph = Deduce(6, oracle).Graph();
  // Vertex k is P(k+1): PC(P1, P2) is the edge 0 -> 1.
  EXPECT_EQ(graph.edges(), testing::Edges({{0, 1}, {0, 2}, {0, 5}, {1, 3}, {2, 3}, {3, 4}}));
}

}  // namespace
}  // namespace asmv::planner
