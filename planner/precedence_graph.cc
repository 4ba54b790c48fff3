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
  const Vertex end(part_count);
  for (const auto& [before, after] : edges_) {
    ASMV_CHECK(before >= Vertex(0) && before < end && after >= Vertex(0) && after < end);
    ASMV_CHECK(before != after);
    successors_[before.value()].push_back(after);
    predecessors_[after.value()].push_back(before);
  }
  for (auto& list : predecessors_) std::sort(list.begin(), list.end());
}

std::optional<std::vector<Vertex>> PrecedenceGraph::FindCycle() const {
  // Iterative depth-first search; a back edge to a vertex on the stack closes a cycle.
  enum Color : char { kWhite, kGrey, kBlack };
  std::vector<Color> color(part_count_, kWhite);
  std::vector<Vertex> parent(part_count_);
  for (Vertex root(0); root.value() < part_count_; ++root) {
    if (color[root.value()] != kWhite) continue;
    std::vector<std::pair<Vertex, size_t>> stack{{root, 0}};
    color[root.value()] = kGrey;
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next == successors(v).size()) {
        color[v.value()] = kBlack;
        stack.pop_back();
        continue;
      }
      const Vertex w = successors(v)[next++];
      if (color[w.value()] == kGrey) {
        std::vector<Vertex> cycle{w};
        for (Vertex u = v; u != w; u = parent[u.value()]) cycle.push_back(u);
        std::reverse(cycle.begin() + 1, cycle.end());
        cycle.push_back(w);
        return cycle;
      }
      if (color[w.value()] == kWhite) {
        color[w.value()] = kGrey;
        parent[w.value()] = v;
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
  std::vector<Vertex> order;
  for (Vertex v(0); v.value() < part_count_; ++v) {
    indegree[v.value()] = static_cast<int>(predecessors(v).size());
    if (indegree[v.value()] == 0) order.push_back(v);
  }
  for (size_t k = 0; k < order.size(); ++k) {
    for (Vertex w : successors(order[k])) {
      if (--indegree[w.value()] == 0) order.push_back(w);
    }
  }
  std::vector<PartSet> ancestors(part_count_, PartSet(part_count_));
  for (Vertex v : order) {
    PartSet& set = ancestors[v.value()];
    for (Vertex u : predecessors(v)) {
      set |= ancestors[u.value()];
      set.insert(u);
    }
  }
  return ancestors;
}

std::vector<Edge> PrecedenceGraph::TransitiveClosure() const {
  const std::vector<PartSet> ancestors = AncestorSets();
  std::vector<Edge> closure;
  for (Vertex v(0); v.value() < part_count_; ++v) {
    for (Vertex u : ancestors[v.value()].Members()) closure.push_back({u, v});
  }
  std::sort(closure.begin(), closure.end());
  return closure;
}

std::vector<Edge> PrecedenceGraph::TransitiveReduction() const {
  // u -> v is redundant exactly when u is an ancestor of another direct predecessor of v.
  const std::vector<PartSet> ancestors = AncestorSets();
  std::vector<Edge> reduction;
  for (Vertex v(0); v.value() < part_count_; ++v) {
    const std::vector<Vertex>& preds = predecessors(v);
    for (Vertex u : preds) {
      const bool redundant = std::any_of(preds.begin(), preds.end(), [&](Vertex w) {
        return w != u && ancestors[w.value()].contains(u);
      });
      if (!redundant) reduction.push_back({u, v});
    }
  }
  std::sort(reduction.begin(), reduction.end());
  return reduction;
}

std::vector<std::vector<Vertex>> PrecedenceGraph::Components() const {
  std::vector<int> component(part_count_, -1);
  std::vector<std::vector<Vertex>> components;
  for (Vertex root(0); root.value() < part_count_; ++root) {
    if (component[root.value()] >= 0) continue;
    const int id = static_cast<int>(components.size());
    std::vector<Vertex> members{root};
    component[root.value()] = id;
    for (size_t k = 0; k < members.size(); ++k) {
      const Vertex v = members[k];
      for (const auto* neighbours : {&successors(v), &predecessors(v)}) {
        for (Vertex w : *neighbours) {
          if (component[w.value()] < 0) {
            component[w.value()] = id;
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

PrecedenceGraph PrecedenceGraph::Subgraph(const std::vector<Vertex>& vertices) const {
  // Local vertex of each vertex of this graph, or nothing outside `vertices`.
  std::vector<std::optional<Vertex>> local(part_count_);
  for (size_t k = 0; k < vertices.size(); ++k) {
    local[vertices[k].value()] = Vertex(static_cast<int>(k));
  }
  std::vector<Edge> edges;
  for (const auto& [before, after] : edges_) {
    const std::optional<Vertex>& b = local[before.value()];
    const std::optional<Vertex>& a = local[after.value()];
    if (b && a) edges.push_back({*b, *a});
  }
  return PrecedenceGraph(static_cast<int>(vertices.size()), edges);
}

}  // namespace asmv::planner
