#pragma once
// Random precedence graphs, brute-force references and literal vertex lists for the planner
// tests.

#include <algorithm>
#include <initializer_list>
#include <random>
#include <utility>
#include <vector>

#include "planner/precedence_graph.h"

namespace asmv::planner::testing {

/// Edges written as vertex numbers: Edges({{0, 1}, {1, 2}}).
inline std::vector<Edge> Edges(std::initializer_list<std::pair<int, int>> pairs) {
  std::vector<Edge> edges;
  for (const auto& [before, after] : pairs) edges.push_back({Vertex(before), Vertex(after)});
  return edges;
}

/// Vertices written as numbers: Vertices({0, 3, 5}).
inline std::vector<Vertex> Vertices(std::initializer_list<int> numbers) {
  std::vector<Vertex> vertices;
  for (int k : numbers) vertices.push_back(Vertex(k));
  return vertices;
}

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
      if (edge(rng)) edges.push_back({Vertex(order[a]), Vertex(order[b])});
    }
  }
  return PrecedenceGraph(n, edges);
}

/// Every permutation of the vertices 0..n-1 that respects every edge, in lexicographic
/// order.
inline std::vector<std::vector<Vertex>> BruteForceSequences(const PrecedenceGraph& graph) {
  std::vector<Vertex> perm(graph.part_count());
  for (int k = 0; k < graph.part_count(); ++k) perm[k] = Vertex(k);
  std::vector<std::vector<Vertex>> feasible;
  do {
    std::vector<int> position(perm.size());
    for (size_t k = 0; k < perm.size(); ++k) position[perm[k].value()] = static_cast<int>(k);
    const bool ok = std::all_of(graph.edges().begin(), graph.edges().end(), [&](const Edge& e) {
      return position[e.first.value()] < position[e.second.value()];
    });
    if (ok) feasible.push_back(perm);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return feasible;
}

}  // namespace asmv::planner::testing
