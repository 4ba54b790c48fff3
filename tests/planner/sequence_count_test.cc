#include "planner/sequence_count.h"

#include <gtest/gtest.h>

#include "planner/assembly_tree.h"
#include "tools/base/error.h"
#include "tests/planner/planner_test_util.h"

namespace asmv::planner {
namespace {

TEST(SequenceCountTest, CountEqualsBruteForceOnRandomGraphs) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 1 + trial % 8;
    const PrecedenceGraph g = testing::RandomDag(n, (trial % 4) * 0.15, rng);
    const auto brute = testing::BruteForceSequences(g);
    const SequenceCount count = CountSequences(g);
    ASSERT_TRUE(count.exact);
    EXPECT_EQ(count.lower, mpz_class(static_cast<unsigned long>(brute.size())));
    EXPECT_EQ(count.upper, count.lower);
    EXPECT_EQ(SequenceIndex(g).total(), count.lower);
  }
}

TEST(SequenceCountTest, IndependentPartsGiveFactorial) {
  // 30 parts without constraints: 30! sequences (30 components of one part each).
  const SequenceCount count = CountSequences(PrecedenceGraph(30, {}));
  EXPECT_TRUE(count.exact);
  EXPECT_EQ(count.lower.get_str(), "265252859812191058636308480000000");  // 30!
}

TEST(SequenceCountTest, GroupsCombineByMultinomial) {
  // Two chains of 3 and a chain of 2: 8! / (3! 3! 2!) = 560 interleavings, each group in
  // exactly one order.
  const PrecedenceGraph g(8, testing::Edges({{0, 1}, {1, 2}, {3, 4}, {4, 5}, {6, 7}}));
  EXPECT_EQ(CountSequences(g).lower, 560);
  const std::vector<int> sizes = {3, 3, 2};
  EXPECT_EQ(SequenceIndex(g).component_sizes(), sizes);
}

TEST(SequenceCountTest, CompletionsCountTheRest) {
  // Die-set shape: after P1 P2 (vertices 0, 1) the rest are P3, P6 then P4, P5 in some
  // order with P3 before P4: sequences of {2,5,3,4} with 2<3<4: 4 (P6 anywhere of 4 slots).
  const PrecedenceGraph g(6, testing::Edges({{0, 1}, {0, 2}, {0, 5}, {1, 3}, {2, 3}, {3, 4}}));
  const SequenceIndex index(g);
  PartSet placed(6);
  placed.insert(VertexOf(PartIndex(1)));
  placed.insert(VertexOf(PartIndex(2)));
  EXPECT_EQ(index.Completions(placed), 4);
  placed.insert(VertexOf(PartIndex(4)));  // P4 without P3: not a feasible subassembly
  EXPECT_EQ(index.Completions(placed), 0);
}

TEST(SequenceCountTest, BoundsBracketTheCountWhenTheBudgetIsExceeded) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const PrecedenceGraph g = testing::RandomDag(8, 0.25, rng);
    const auto brute = testing::BruteForceSequences(g);
    const SequenceCount count = CountSequences(g, {.memory_budget_bytes = 1});
    const mpz_class exact(static_cast<unsigned long>(brute.size()));
    if (count.exact) continue;  // every component was a single part
    EXPECT_LE(count.lower, exact);
    EXPECT_GE(count.upper, exact);
    EXPECT_FALSE(count.note.empty());
  }
  EXPECT_THROW(SequenceIndex(PrecedenceGraph(3, testing::Edges({{0, 1}, {1, 2}})),
                             {.memory_budget_bytes = 1}),
               Error);
}

}  // namespace
}  // namespace asmv::planner
