#pragma once
// The precedence graph: the partial order "must be assembled before" over the parts.

#include <optional>
#include <utility>
#include <vector>

#include "planner/part_index.h"
#include "planner/part_set.h"

namespace asmv::planner {

/// A directed edge `before -> after` between graph vertices.
using Edge = std::pair<Vertex, Vertex>;

/// Directed graph over the parts. Vertices 0..n-1 stand for the parts P1..Pn in taught
/// order (the workstation P0 precedes every part and is not a vertex; VertexOf() and
/// PartOf() convert). An edge u -> v says u must be assembled before v. Immutable once
/// built.
class PrecedenceGraph {
 public:
  /// A graph with `part_count` vertices and the given edges (duplicates are merged). Edges
  /// must name vertices in range and not be loops (checked: ASMV_CHECK). Cycles are
  /// allowed here so that they can be reported; FindCycle() finds one.
  PrecedenceGraph(int part_count, const std::vector<Edge>& edges);

  int part_count() const { return part_count_; }
  /// Edges sorted by (before, after), without duplicates.
  const std::vector<Edge>& edges() const { return edges_; }
  /// Direct predecessors and successors of `v`, in increasing order.
  const std::vector<Vertex>& predecessors(Vertex v) const { return predecessors_[v.value()]; }
  const std::vector<Vertex>& successors(Vertex v) const { return successors_[v.value()]; }

  /// A cycle as the list of its vertices in order (the first one repeats the last edge's
  /// target), or nothing when the graph is acyclic.
  std::optional<std::vector<Vertex>> FindCycle() const;

  /// For each vertex k (at position k), every vertex that must come before it
  /// (transitively). Requires an acyclic graph.
  std::vector<PartSet> AncestorSets() const;
  /// The transitive closure's edges (u -> v whenever u must precede v), sorted.
  std::vector<Edge> TransitiveClosure() const;
  /// The fewest edges with the same closure (unique for a DAG), sorted.
  std::vector<Edge> TransitiveReduction() const;

  /// Weakly connected components, each a sorted vertex list, ordered by smallest vertex.
  std::vector<std::vector<Vertex>> Components() const;
  /// The subgraph induced by `vertices` (sorted), renumbered 0..k-1 in that order: vertex
  /// `vertices[m]` of this graph is vertex m of the subgraph.
  PrecedenceGraph Subgraph(const std::vector<Vertex>& vertices) const;

 private:
  int part_count_;
  std::vector<Edge> edges_;
  std::vector<std::vector<Vertex>> predecessors_;
  std::vector<std::vector<Vertex>> successors_;
};

}  // namespace asmv::planner
