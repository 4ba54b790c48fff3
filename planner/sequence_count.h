#pragma once
// Exact counts of feasible sequences (linear extensions of the precedence order).

#include <gmpxx.h>

#include <string>
#include <vector>

#include "planner/part_set.h"
#include "planner/precedence_graph.h"
#include "planner/subassembly_lattice.h"

namespace asmv::planner {

/// Counts of the feasible sequences of a product. Independent groups of parts (weakly
/// connected components of the precedence graph) are counted on their own lattices and
/// combined by a multinomial: interleaving k groups of sizes s_1..s_k gives
/// (s_1 + ... + s_k)! / (s_1! ... s_k!) times the product of the groups' counts.
class SequenceIndex {
 public:
  /// Builds one subassembly lattice per component. Throws asmv::Error when a component's
  /// lattice would exceed the memory budget (CountSequences() gives bounds instead).
  explicit SequenceIndex(const PrecedenceGraph& graph, const LatticeOptions& options = {});

  int part_count() const { return static_cast<int>(component_of_.size()); }
  /// Number of feasible sequences.
  const mpz_class& total() const { return total_; }
  /// Number of feasible ways to finish the product once the parts in `placed` (a feasible
  /// subassembly) are assembled; 0 when `placed` is not feasible.
  mpz_class Completions(const PartSet& placed) const;
  /// Sizes of the components and of their lattices, for reports.
  std::vector<int> component_sizes() const;
  std::vector<size_t> lattice_sizes() const;

 private:
  struct Component {
    std::vector<Vertex> parts;  // vertices of the whole graph, sorted
    SubassemblyLattice lattice;
  };
  std::vector<Component> components_;
  std::vector<std::pair<int, int>> component_of_;  // part -> (component, local index)
  mpz_class total_;
};

/// The count, exact when the lattices fit in memory, otherwise lower and upper bounds.
struct SequenceCount {
  bool exact = false;
  mpz_class lower;  ///< equals `upper` (the exact count) when `exact`
  mpz_class upper;
  std::vector<int> component_sizes;
  std::vector<size_t> lattice_sizes;  ///< 0 for a component whose lattice did not fit
  std::string note;                   ///< why only bounds, when not exact
};

/// Counts the feasible sequences of an acyclic graph. A component whose lattice exceeds
/// the budget is bounded: below by the product of |A|! over its longest-path levels A
/// (levels taken in order, each in any order, always satisfy the constraints), above by
/// s! / prod |C|! over a chain partition C (dropping the relations between chains can only
/// add sequences).
SequenceCount CountSequences(const PrecedenceGraph& graph, const LatticeOptions& options = {});

/// n! as an arbitrary-precision integer.
mpz_class Factorial(int n);

}  // namespace asmv::planner
