#pragma once
// The lattice of feasible subassemblies (order ideals of the precedence order) and the
// transitions between them: add one part whose predecessors are all present.

#include <gmpxx.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "planner/part_set.h"
#include "planner/precedence_graph.h"

namespace asmv::planner {

struct LatticeOptions {
  /// Largest memory the lattice may take; Build() gives up instead of exceeding it.
  size_t memory_budget_bytes = size_t{2} << 30;
};

/// Every feasible subassembly of a product and every single-part transition between them.
/// Nodes are numbered level by level (by subassembly size): node 0 is the empty
/// subassembly, the last node the whole product. Immutable once built.
class SubassemblyLattice {
 public:
  using NodeId = uint32_t;

  /// One transition: `part` added to a subassembly gives subassembly `target`.
  struct Transition {
    Vertex part;
    NodeId target;
  };

  /// Builds the lattice of an acyclic graph, or nothing when it would not fit in
  /// `options.memory_budget_bytes`.
  static std::optional<SubassemblyLattice> Build(const PrecedenceGraph& graph,
                                                 const LatticeOptions& options = {});

  int part_count() const { return part_count_; }
  /// Number of feasible subassemblies, the empty one and the whole product included.
  size_t size() const { return transitions_begin_.size() - 1; }
  size_t transition_count() const { return transitions_.size(); }
  NodeId empty_node() const { return 0; }
  NodeId full_node() const { return static_cast<NodeId>(size() - 1); }

  /// The parts present in subassembly `node`.
  PartSet Parts(NodeId node) const;
  /// Transitions out of `node`, by increasing part index.
  std::span<const Transition> Transitions(NodeId node) const {
    return {transitions_.data() + transitions_begin_[node],
            transitions_.data() + transitions_begin_[node + 1]};
  }
  /// Index of the first transition out of `node` among all transitions (0 ..
  /// transition_count() - 1): transition k of Transitions(node) has index
  /// TransitionOffset(node) + k, so per-transition data can live in one flat array.
  size_t TransitionOffset(NodeId node) const { return transitions_begin_[node]; }
  /// The node of subassembly `parts`, or nothing when it is not feasible.
  std::optional<NodeId> Find(const PartSet& parts) const;

  /// Number of feasible sequences that complete subassembly `node` into the product.
  const mpz_class& Completions(NodeId node) const { return completions_[node]; }
  /// Number of feasible sequences that build subassembly `node` from nothing.
  const mpz_class& Arrivals(NodeId node) const { return arrivals_[node]; }
  /// Estimated bytes taken, for reports.
  size_t memory_bytes() const;

 private:
  SubassemblyLattice() = default;
  std::optional<NodeId> FindWords(const uint64_t* words) const;

  int part_count_ = 0;
  size_t words_per_node_ = 0;
  std::vector<uint64_t> node_words_;       // words_per_node_ words per node
  std::vector<uint32_t> hash_slots_;       // open addressing: node id + 1, 0 = empty
  std::vector<size_t> transitions_begin_;  // size() + 1 offsets into transitions_
  std::vector<Transition> transitions_;
  std::vector<mpz_class> completions_;
  std::vector<mpz_class> arrivals_;
};

}  // namespace asmv::planner
