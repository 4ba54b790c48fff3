#include "planner/first_failure.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "tests/planner/planner_test_util.h"
#include "tests/test_support.h"

namespace asmv::planner {
namespace {

constexpr int kClasses = 3;

// An outcome that depends only on the subassembly (as a bit mask) and the added part, like a
// physical check; about half the steps succeed.
StepOutcome Judge(uint32_t mask, int part, uint32_t salt) {
  uint32_t h = (mask * 2654435761u) ^ (static_cast<uint32_t>(part) * 40503u) ^ salt;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return (h & 1) ? 0 : static_cast<StepOutcome>(1 + (h >> 1) % kClasses);
}

std::vector<StepOutcome> LatticeOutcomes(const SubassemblyLattice& lattice, uint32_t salt) {
  std::vector<StepOutcome> outcomes(lattice.transition_count());
  for (SubassemblyLattice::NodeId node = 0; node < lattice.size(); ++node) {
    uint32_t mask = 0;
    for (Vertex p : lattice.Parts(node).Members()) mask |= 1u << p.value();
    const auto transitions = lattice.Transitions(node);
    for (size_t k = 0; k < transitions.size(); ++k) {
      outcomes[lattice.TransitionOffset(node) + k] = Judge(mask, transitions[k].part.value(), salt);
    }
  }
  return outcomes;
}

// Against brute force: every feasible permutation walked with a plain bit mask, judged step
// by step until the first failure; the counts and each sequence's failing step must agree.
TEST(FirstFailureTest, MatchesBruteForceOverAllSequences) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 80; ++trial) {
    const int n = 1 + trial % 8;
    const PrecedenceGraph graph = testing::RandomDag(n, 0.25, rng);
    const auto lattice = SubassemblyLattice::Build(graph);
    ASSERT_TRUE(lattice);
    const uint32_t salt = static_cast<uint32_t>(rng());
    const std::vector<StepOutcome> outcomes = LatticeOutcomes(*lattice, salt);

    std::vector<long> expected(kClasses + 1, 0);
    for (const std::vector<Vertex>& sequence : testing::BruteForceSequences(graph)) {
      uint32_t mask = 0;
      int failing_step = -1;
      StepOutcome failing = 0;
      for (size_t step = 0; step < sequence.size(); ++step) {
        const StepOutcome outcome = Judge(mask, sequence[step].value(), salt);
        if (outcome != 0) {
          failing_step = static_cast<int>(step);
          failing = outcome;
          break;
        }
        mask |= 1u << sequence[step].value();
      }
      ++expected[failing];
      const auto found = FindFirstFailure(*lattice, sequence, outcomes);
      ASSERT_EQ(found.has_value(), failing_step >= 0);
      if (found) {
        EXPECT_EQ(found->step, failing_step);
        EXPECT_EQ(found->outcome, failing);
      }
    }
    const FirstFailureCounts counts = CountByFirstFailure(*lattice, outcomes, kClasses);
    EXPECT_EQ(counts.succeeded, expected[0]) << "trial " << trial;
    for (int c = 1; c <= kClasses; ++c) EXPECT_EQ(counts.failed[c - 1], expected[c]);
  }
}

// Counts come without enumerating: 16 independent parts (16! = 20922789888000 sequences), a
// step fails exactly when it adds part 0 after part 1, so the sequences with 1 before 0 fail:
// half of them, 16!/2 = 10461394944000.
TEST(FirstFailureTest, ExactCountsWithoutEnumeration) {
  const int n = 16;
  const PrecedenceGraph graph(n, {});
  const auto lattice = SubassemblyLattice::Build(graph);
  ASSERT_TRUE(lattice);
  std::vector<StepOutcome> outcomes(lattice->transition_count(), 0);
  for (SubassemblyLattice::NodeId node = 0; node < lattice->size(); ++node) {
    const bool has_1 = lattice->Parts(node).contains(Vertex(1));
    const auto transitions = lattice->Transitions(node);
    for (size_t k = 0; k < transitions.size(); ++k) {
      if (transitions[k].part == Vertex(0) && has_1) outcomes[lattice->TransitionOffset(node) + k] = 1;
    }
  }
  const FirstFailureCounts counts = CountByFirstFailure(*lattice, outcomes, 1);
  EXPECT_EQ(counts.failed[0], mpz_class("10461394944000"));
  EXPECT_EQ(counts.succeeded, mpz_class("10461394944000"));
}

TEST(FirstFailureTest, SequenceBreakingAConstraintIsRejected) {
  const PrecedenceGraph graph(3, testing::Edges({{0, 1}}));
  const auto lattice = SubassemblyLattice::Build(graph);
  ASSERT_TRUE(lattice);
  EXPECT_EQ(SequenceTransitions(*lattice, testing::Vertices({0, 1, 2})).size(), 3u);
  asmv::testing::ExpectError([&] { SequenceTransitions(*lattice, testing::Vertices({1, 0, 2})); },
                       {"step 0", "part index 1"});
  asmv::testing::ExpectError([&] { SequenceTransitions(*lattice, testing::Vertices({0, 0, 2})); },
                       {"step 1"});
}

}  // namespace
}  // namespace asmv::planner
