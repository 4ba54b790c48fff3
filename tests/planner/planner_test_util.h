#pragma once
// Random precedence graphs and brute-force references for the planner tests.

#include <algorithm>
#include <random>
#include <vector>

#include "planner/precedence_graph.h"

namespace asmv::planner::testing {

/// A random DAG on `n` vertices: each pair (u < v) in a random vertex order gets an edge
/// with probability `density`, so the taught order is not always a feasible one.
inline PrecedenceGraph RandomDag(int n, double density, std::mt19937& rng) {
  std::vector<int> order(n);
  for (int k = 0; k < n; ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), rng);
  std::bernoulli_distribution edge(density);
  std::vector<Edge> edges;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (edge(rng)) edges.push_back({order[a], order[b]});
    }
  }
  return PrecedenceGraph(n, edges);
}

/// Every permutation of 0..n-1 that respects every edge, in lexicographic order.
inline std::vector<std::vector<int>> BruteForceSequences(const PrecedenceGraph& graph) {
  std::vector<int> perm(graph.part_count());
  for (int k = 0; k < graph.part_count(); ++k) perm[k] = k;
  std::vector<std::vector<int>> feasible;
  do {
    std::vector<int> position(perm.size());
    for (size_t k = 0; k < perm.size(); ++k) position[perm[k]] = static_cast<int>(k);
    const bool ok = std::all_of(graph.edges().begin(), graph.edges().end(), [&](const Edge& e) {
      return position[e.first] < position[e.second];
    });
    if (ok) feasible.push_back(perm);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return feasible;
}

}  // namespace asmv::planner::testing
