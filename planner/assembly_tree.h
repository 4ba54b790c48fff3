#pragma once
// The assembly tree: the prefix tree of all feasible sequences, walked lazily.

#include <gmpxx.h>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "planner/precedence_graph.h"
#include "planner/sequence_count.h"

namespace asmv::planner {

/// The assembly tree of an acyclic precedence graph. A node is a feasible prefix; its
/// children are the parts whose every predecessor is already on the path. Child order
/// follows the paper's Fig. 2: a node's inherited siblings first, in their order, then the
/// parts its own part newly enables, by index. Tree order is the depth-first order of the
/// leaves in that child order. Vertex k is part P(k+1).
class AssemblyTree {
 public:
  explicit AssemblyTree(const PrecedenceGraph& graph);

  int part_count() const { return part_count_; }

  /// Walks the leaves (complete sequences, as graph vertices) in tree order.
  class Cursor {
   public:
    /// The current sequence (valid until the next call to Next()).
    std::span<const Vertex> sequence() const { return {path_.data(), path_.size()}; }
    /// Moves to the next sequence; false when there is none.
    bool Next();
    bool done() const { return done_; }

   private:
    friend class AssemblyTree;
    explicit Cursor(const AssemblyTree& tree);
    void Place(int depth, int position);
    void Unplace(int depth);
    void DescendLeftmost(int depth);
    int Children(int depth) const { return child_count_[depth]; }

    const AssemblyTree* tree_;
    int n_;
    std::vector<Vertex> children_;    // n_ rows of n_ slots: the child list at each depth
    std::vector<int> child_count_;    // number of children at each depth
    std::vector<int> position_;       // chosen child at each depth
    std::vector<int> missing_preds_;  // per vertex: predecessors not yet placed
    std::vector<Vertex> path_;
    bool done_ = false;
  };

  /// A cursor on the first sequence in tree order.
  Cursor Begin() const;
  /// A cursor on the sequence of rank `rank` (0-based) in tree order, located without
  /// visiting the ones before it. `rank` must be below `index.total()`; done() when not.
  Cursor At(const SequenceIndex& index, const mpz_class& rank) const;
  /// The sequence of rank `rank` in tree order.
  std::vector<Vertex> Sequence(const SequenceIndex& index, const mpz_class& rank) const;
  /// The rank of `sequence` (every part once) in tree order, the inverse of Sequence(); or
  /// nothing when it breaks a precedence constraint (it is not in the tree).
  std::optional<mpz_class> Rank(const SequenceIndex& index, std::span<const Vertex> sequence) const;
  /// `count` sequences drawn uniformly at random (with replacement) from a generator
  /// seeded with `seed`; the same seed gives the same sequences.
  std::vector<std::vector<Vertex>> Sample(const SequenceIndex& index, int count,
                                          uint64_t seed) const;

 private:
  int part_count_;
  std::vector<std::vector<Vertex>> successors_;  // of the transitive reduction, sorted
  std::vector<int> predecessor_count_;           // in the transitive reduction
};

}  // namespace asmv::planner
