#pragma once
// Sequences judged by their first failing step. Whether adding part p to subassembly S
// works (a clear path, a robot that reaches, a stable result) depends on S and p, not on
// the order S was built in, so each transition of the subassembly lattice is judged once
// and every sequence's verdict follows from its path through the lattice: the first step
// that fails, or none.

#include <gmpxx.h>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "planner/subassembly_lattice.h"

namespace asmv::planner {

/// The outcome class of one step: 0 when it succeeds, 1..k for k kinds of failure. Indexed
/// by transition (SubassemblyLattice::TransitionOffset).
using StepOutcome = uint8_t;

/// Feasible sequences counted by the outcome of their first failing step, exactly.
struct FirstFailureCounts {
  mpz_class succeeded;            ///< sequences whose every step succeeds
  std::vector<mpz_class> failed;  ///< failed[c - 1]: sequences whose first failure has class c
};

/// Counts the lattice's sequences by first failure, by dynamic programming over the lattice
/// (no sequence is enumerated): a sequence that reaches S with every step a success and then
/// fails adding p counts once for each way of completing S + p. `outcomes` has one entry per
/// transition, each at most `classes`. The counts add up to lattice.Arrivals(full_node()).
FirstFailureCounts CountByFirstFailure(const SubassemblyLattice& lattice,
                                       std::span<const StepOutcome> outcomes, int classes);

/// Where a sequence first fails.
struct FirstFailure {
  int step = 0;                  ///< 0-based position in the sequence
  size_t transition = 0;         ///< the failing transition's index
  StepOutcome outcome = 0;       ///< its class (at least 1)
};

/// The first failing step of `sequence` (parts as vertices, every part once, feasible), or
/// nothing when every step succeeds. Throws asmv::Error when a step leaves the lattice (the
/// sequence breaks a precedence constraint).
std::optional<FirstFailure> FindFirstFailure(const SubassemblyLattice& lattice,
                                             std::span<const Vertex> sequence,
                                             std::span<const StepOutcome> outcomes);

/// The lattice transitions `sequence` takes, step by step. Throws asmv::Error naming the step
/// and part when the part cannot be added there (a precedence constraint is broken).
std::vector<size_t> SequenceTransitions(const SubassemblyLattice& lattice,
                                        std::span<const Vertex> sequence);

}  // namespace asmv::planner
