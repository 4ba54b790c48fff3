#pragma once
// The planner's two ways of numbering parts, as types that do not mix: part indices in the
// taught order with the workstation first (P0, P1..Pn), and precedence-graph vertices
// without it (0..n-1, vertex k is part P(k+1)). Neither converts to the other or to `int`
// implicitly: VertexOf() and PartOf() are the only conversions, so an off-by-one between
// the two numberings does not compile.

#include <compare>
#include <iosfwd>

#include "tools/base/error.h"

namespace asmv::planner {

/// A part in the taught order: 0 is the workstation P0, 1..n the parts P1..Pn. Rows and
/// columns of the deduction matrix, the oracle's questions and precedence-file constraints
/// use it. Costs what an `int` costs.
class PartIndex {
 public:
  /// The workstation P0.
  constexpr PartIndex() = default;
  /// Part Pk.
  constexpr explicit PartIndex(int k) : value_(k) {}

  /// k of Pk.
  constexpr int value() const { return value_; }
  constexpr bool is_workstation() const { return value_ == 0; }

  /// The next part in the taught order.
  constexpr PartIndex& operator++() {
    ++value_;
    return *this;
  }
  friend constexpr auto operator<=>(PartIndex, PartIndex) = default;

 private:
  int value_ = 0;
};

/// The workstation, P0.
inline constexpr PartIndex kWorkstation{};

/// The most parts a product may have: the deduction matrix holds (n + 1)^2 cells, 17 million
/// at this bound, and products planned from one demonstration have tens of parts.
inline constexpr int kMaxParts = 4096;

/// A vertex of a precedence graph: 0..n-1 for the parts P1..Pn in taught order (the
/// workstation precedes every part and is no vertex). Subgraphs number their own vertices
/// 0..k-1 (PrecedenceGraph::Subgraph). Assembly sequences, subassemblies (PartSet) and
/// lattice transitions are made of vertices. Costs what an `int` costs.
class Vertex {
 public:
  /// Vertex 0.
  constexpr Vertex() = default;
  /// Vertex k.
  constexpr explicit Vertex(int k) : value_(k) {}

  /// k, also the position of the part's name in a list of the parts P1..Pn.
  constexpr int value() const { return value_; }

  /// The next vertex.
  constexpr Vertex& operator++() {
    ++value_;
    return *this;
  }
  friend constexpr auto operator<=>(Vertex, Vertex) = default;

 private:
  int value_ = 0;
};

/// The graph vertex of part Pk, k - 1. `part` must not be the workstation, which is no
/// vertex (checked: ASMV_CHECK; in a constant expression, a compile error).
constexpr Vertex VertexOf(PartIndex part) {
  ASMV_CHECK(!part.is_workstation());
  return Vertex(part.value() - 1);
}

/// The part of graph vertex k, P(k+1).
constexpr PartIndex PartOf(Vertex vertex) { return PartIndex(vertex.value() + 1); }

/// Writes "P3" for part P3 (test messages and logs).
std::ostream& operator<<(std::ostream& out, PartIndex part);
/// Writes "v2" for vertex 2.
std::ostream& operator<<(std::ostream& out, Vertex vertex);

}  // namespace asmv::planner
