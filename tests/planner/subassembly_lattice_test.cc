#include "planner/subassembly_lattice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "tests/planner/planner_test_util.h"

namespace asmv::planner {
namespace {

TEST(SubassemblyLatticeTest, NodesAreExactlyTheFeasibleSubassemblies) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 9;
    const PrecedenceGraph g = testing::RandomDag(n, 0.3, rng);
    const auto lattice = SubassemblyLattice::Build(g);
    ASSERT_TRUE(lattice);
    // Brute force: every subset closed under predecessors.
    std::set<std::vector<Vertex>> ideals;
    for (int mask = 0; mask < (1 << n); ++mask) {
      bool closed = true;
      for (const auto& [a, b] : g.edges())
        closed = closed && (!(mask >> b.value() & 1) || (mask >> a.value() & 1));
      if (!closed) continue;
      std::vector<Vertex> members;
      for (int p = 0; p < n; ++p)
        if (mask >> p & 1) members.push_back(Vertex(p));
      ideals.insert(members);
    }
    // Sequences by brute force, and how many pass through each subassembly (as the set of
    // their first k parts, k = 0..n).
    const auto brute = testing::BruteForceSequences(g);
    std::map<std::vector<Vertex>, unsigned long> through;
    for (const std::vector<Vertex>& sequence : brute) {
      for (int k = 0; k <= n; ++k) {
        std::vector<Vertex> prefix(sequence.begin(), sequence.begin() + k);
        std::sort(prefix.begin(), prefix.end());
        ++through[prefix];
      }
    }
    std::set<std::vector<Vertex>> nodes;
    size_t transitions = 0;
    for (SubassemblyLattice::NodeId v = 0; v < lattice->size(); ++v) {
      const PartSet parts = lattice->Parts(v);
      nodes.insert(parts.Members());
      EXPECT_EQ(lattice->Find(parts), v);
      for (const auto& t : lattice->Transitions(v)) {
        PartSet next = parts;
        next.insert(t.part);
        EXPECT_EQ(lattice->Parts(t.target), next);
        ++transitions;
      }
      // A sequence through S is one that builds S followed by one that finishes it.
      EXPECT_EQ(mpz_class(lattice->Arrivals(v) * lattice->Completions(v)),
                mpz_class(through[parts.Members()]))
          << "subassembly " << v;
    }
    EXPECT_EQ(nodes, ideals);
    EXPECT_EQ(lattice->transition_count(), transitions);
    EXPECT_TRUE(lattice->Parts(lattice->empty_node()).empty());
    EXPECT_EQ(lattice->Parts(lattice->full_node()).count(), n);
    EXPECT_EQ(lattice->Completions(lattice->empty_node()),
              mpz_class(static_cast<unsigned long>(brute.size())));
    EXPECT_EQ(lattice->Arrivals(lattice->full_node()), lattice->Completions(lattice->empty_node()));
  }
}

TEST(SubassemblyLatticeTest, GivesUpBeyondTheBudget) {
  EXPECT_FALSE(
      SubassemblyLattice::Build(PrecedenceGraph(20, {}), {.memory_budget_bytes = 1 << 16}));
}

}  // namespace
}  // namespace asmv::planner
