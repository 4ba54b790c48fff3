#include "planner/precedence_graph.h"

#include <gtest/gtest.h>

#include "tests/planner/planner_test_util.h"

namespace asmv::planner {
namespace {

// Reachability by Floyd-Warshall on a boolean matrix: the brute-force closure.
std::vector<std::vector<bool>> Reachable(const PrecedenceGraph& g) {
  const int n = g.part_count();
  std::vector<std::vector<bool>> r(n, std::vector<bool>(n, false));
  for (const auto& [a, b] : g.edges()) r[a.value()][b.value()] = true;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (r[i][k] && r[k][j]) r[i][j] = true;
  return r;
}

TEST(PrecedenceGraphTest, ClosureAndReductionMatchBruteForceOnRandomDags) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    const PrecedenceGraph g = testing::RandomDag(n, 0.3, rng);
    const auto reach = Reachable(g);
    std::vector<Edge> closure;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (reach[i][j]) closure.push_back({Vertex(i), Vertex(j)});
    EXPECT_EQ(g.TransitiveClosure(), closure);

    // The reduction keeps exactly the closure edges with no intermediate vertex.
    std::vector<Edge> reduction;
    for (const auto& [i, j] : closure) {
      bool via = false;
      for (int k = 0; k < n; ++k) via = via || (reach[i.value()][k] && reach[k][j.value()]);
      if (!via) reduction.push_back({i, j});
    }
    EXPECT_EQ(g.TransitiveReduction(), reduction);
    EXPECT_EQ(PrecedenceGraph(n, reduction).TransitiveClosure(), closure);
    EXPECT_FALSE(g.FindCycle());
  }
}

TEST(PrecedenceGraphTest, FindsAndNamesACycle) {
  const PrecedenceGraph g(4, testing::Edges({{0, 1}, {1, 2}, {2, 3}, {3, 1}}));
  const auto cycle = g.FindCycle();
  ASSERT_TRUE(cycle);
  // Each consecutive pair is an edge and the walk closes.
  ASSERT_GE(cycle->size(), 3u);
  EXPECT_EQ(cycle->front(), cycle->back());
  for (size_t k = 0; k + 1 < cycle->size(); ++k) {
    const Edge e{(*cycle)[k], (*cycle)[k + 1]};
    EXPECT_TRUE(std::find(g.edges().begin(), g.edges().end(), e) != g.edges().end());
  }
}

TEST(PrecedenceGraphTest, ComponentsAndSubgraph) {
  const PrecedenceGraph g(6, testing::Edges({{0, 3}, {3, 5}, {1, 4}}));
  const std::vector<std::vector<Vertex>> expected = {
      testing::Vertices({0, 3, 5}), testing::Vertices({1, 4}), testing::Vertices({2})};
  EXPECT_EQ(g.Components(), expected);
  // Vertices 0, 3, 5 become 0, 1, 2 of the subgraph.
  const PrecedenceGraph sub = g.Subgraph(testing::Vertices({0, 3, 5}));
  EXPECT_EQ(sub.edges(), testing::Edges({{0, 1}, {1, 2}}));
}

}  // namespace
}  // namespace asmv::planner
