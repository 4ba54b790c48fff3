#include "planner/precedence_graph.h"

#include <algorithm>
#include <numeric>

#include "tools/base/error.h"

namespace asmv::planner {

PrecedenceGraph::PrecedenceGraph(int part_count, const std::vector<Edge>& edges)
    : part_count_(part_count), edges_(edges), predecessors_(part_count), successors_(part_count) {
  ASMV_CHECK(part_count >= 0);
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
  for (const auto& [before, after] : edges_) {
    ASMV_CHECK(before >= 0 && before < part_count && after >= 0 && after < part_count);
    ASMV_CHECK(before != after);
    successors_[before].push_back(after);
    predecessors_[after].push_back(before);
  }
  for (auto& list : predecessors_) std::sort(list.begin(), list.end());
}

std::optional<std::vector<int>> PrecedenceGraph::FindCycle() const {
  // Iterative depth-first search; a back edge to a vertex on the stack closes a cycle.
  enum Color : char { kWhite, kGrey, kBlack };
  std::vector<Color> color(part_count_, kWhite);
  std::vector<int> parent(part_count_, -1);
  for (int root = 0; root < part_count_; ++root) {
    if (color[root] != kWhite) continue;
    std::vector<std::pair<int, size_t>> stack{{root, 0}};
    color[root] = kGrey;
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next == successors_[v].size()) {
        color[v] = kBlack;
        stack.pop_back();
        continue;
      }
      const int w = successors_[v][next++];
      if (color[w] == kGrey) {
        std::vector<int> cycle{w};
        for (int u = v; u != w; u = parent[u]) cycle.push_back(u);
        std::reverse(cycle.begin() + 1, cycle.end());
        cycle.push_back(w);
        return cycle;
      }
      if (color[w] == kWhite) {
        color[w] = kGrey;
        parent[w] = v;
        stack.push_back({w, 0});
      }
    }
  }
  return std::nullopt;
}

std::vector<PartSet> PrecedenceGraph::AncestorSets() const {
  ASMV_CHECK(!FindCycle());
  // Kahn's order guarantees every predecessor's set is complete before it is used.
  std::vector<int> indegree(part_count_);
  for (int v = 0; v < part_count_; ++v) indegree[v] = static_cast<int>(predecessors_[v].size());
  std::vector<int> order;
  for (int v = 0; v < part_count_; ++v) {
    if (indegree[v] == 0) order.push_back(v);
  }
  for (size_t k = 0; k < order.size(); ++k) {
    for (int w : successors_[order[k]]) {
      if (--indegree[w] == 0) order.push_back(w);
    }
  }
  std::vector<PartSet> ancestors(part_count_, PartSet(part_count_));
  for (int v : order) {
    for (int u : predecessors_[v]) {
      ancestors[v] |= ancestors[u];
      ancestors[v].insert(u);
    }
  }
  return ancestors;
}

std::vector<Edge> PrecedenceGraph::TransitiveClosure() const {
  const std::vector<PartSet> ancestors = AncestorSets();
  std::vector<Edge> closure;
  for (int v = 0; v < part_count_; ++v) {
    for (int u : ancestors[v].Members()) closure.push_back({u, v});
  }
  std::sort(closure.begin(), closure.end());
  return closure;
}

std::vector<Edge> PrecedenceGraph::TransitiveReduction() const {
  // u -> v is redundant exactly when u is an ancestor of another direct predecessor of v.
  const std::vector<PartSet> ancestors = AncestorSets();
  std::vector<Edge> reduction;
  for (int v = 0; v < part_count_; ++v) {
    for (int u : predecessors_[v]) {
      const bool redundant = std::any_of(predecessors_[v].begin(), predecessors_[v].end(),
                                         [&](int w) { return w != u && ancestors[w].contains(u); });
      if (!redundant) reduction.push_back({u, v});
    }
  }
  std::sort(reduction.begin(), reduction.end());
  return reduction;
}

std::vector<std::vector<int>> PrecedenceGraph::Components() const {
  std::vector<int> component(part_count_, -1);
  std::vector<std::vector<int>> components;
  for (int root = 0; root < part_count_; ++root) {
    if (component[root] >= 0) continue;
    const int id = static_cast<int>(components.size());
    std::vector<int> members{root};
    component[root] = id;
    for (size_t k = 0; k < members.size(); ++k) {
      const int v = members[k];
      for (const auto* neighbours : {&successors_[v], &predecessors_[v]}) {
        for (int w : *neighbours) {
          if (component[w] < 0) {
            component[w] = id;
            members.push_back(w);
          }
        }
      }
    }
    std::sort(members.begin(), members.end());
    components.push_back(std::move(members));
  }
  return components;
}

PrecedenceGraph PrecedenceGraph::Subgraph(const std::vector<int>& vertices) const {
  std::vector<int> local(part_count_, -1);
  for (size_t k = 0; k < vertices.size(); ++k) local[vertices[k]] = static_cast<int>(k);
  std::vector<Edge> edges;
  for (const auto& [before, after] : edges_) {
    if (local[before] >= 0 && local[after] >= 0) edges.push_back({local[before], local[after]});
  }
  return PrecedenceGraph(static_cast<int>(vertices.size()), edges);
}

}  // namespace asmv::planner
