#include "planner/first_failure.h"

#include <algorithm>
#include <string>

#include "tools/base/error.h"

namespace asmv::planner {

FirstFailureCounts CountByFirstFailure(const SubassemblyLattice& lattice,
                                       std::span<const StepOutcome> outcomes, int classes) {
  ASMV_CHECK(outcomes.size() == lattice.transition_count());
  FirstFailureCounts counts;
  counts.failed.assign(classes, 0);
  // Ways to build each node with every step a success. Node ids grow level by level, so a
  // node's value is final before any of its transitions is read.
  std::vector<mpz_class> clean(lattice.size(), 0);
  clean[lattice.empty_node()] = 1;
  for (SubassemblyLattice::NodeId node = 0; node < lattice.size(); ++node) {
    if (clean[node] == 0) continue;
    const size_t offset = lattice.TransitionOffset(node);
    const auto transitions = lattice.Transitions(node);
    for (size_t k = 0; k < transitions.size(); ++k) {
      const StepOutcome outcome = outcomes[offset + k];
      ASMV_CHECK(outcome <= classes);
      const SubassemblyLattice::NodeId target = transitions[k].target;
      if (outcome == 0) {
        clean[target] += clean[node];
      } else {
        counts.failed[outcome - 1] += clean[node] * lattice.Completions(target);
      }
    }
  }
  counts.succeeded = clean[lattice.full_node()];
  return counts;
}

std::vector<size_t> SequenceTransitions(const SubassemblyLattice& lattice,
                                        std::span<const Vertex> sequence) {
  std::vector<size_t> taken;
  taken.reserve(sequence.size());
  SubassemblyLattice::NodeId node = lattice.empty_node();
  for (size_t step = 0; step < sequence.size(); ++step) {
    const auto transitions = lattice.Transitions(node);
    const auto it = std::lower_bound(
        transitions.begin(), transitions.end(), sequence[step],
        [](const SubassemblyLattice::Transition& t, Vertex part) { return t.part < part; });
    if (it == transitions.end() || it->part != sequence[step]) {
      throw Error("step " + std::to_string(step) + ": part index " +
                  std::to_string(sequence[step].value()) +
                  " cannot be added there (a predecessor is missing, or it is already placed)");
    }
    taken.push_back(lattice.TransitionOffset(node) + static_cast<size_t>(it - transitions.begin()));
    node = it->target;
  }
  return taken;
}

std::optional<FirstFailure> FindFirstFailure(const SubassemblyLattice& lattice,
                                             std::span<const Vertex> sequence,
                                             std::span<const StepOutcome> outcomes) {
  const std::vector<size_t> taken = SequenceTransitions(lattice, sequence);
  for (size_t step = 0; step < taken.size(); ++step) {
    if (outcomes[taken[step]] != 0) {
      return FirstFailure{static_cast<int>(step), taken[step], outcomes[taken[step]]};
    }
  }
  return std::nullopt;
}

}  // namespace asmv::planner
