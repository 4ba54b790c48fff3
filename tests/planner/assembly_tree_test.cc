#include "planner/assembly_tree.h"

#include <gtest/gtest.h>

#include <functional>
#include <algorithm>
#include <set>

#include "planner/precedence_file.h"
#include "tests/planner/planner_test_util.h"
#include "tests/test_support.h"

namespace asmv::planner {
namespace {

std::vector<std::vector<Vertex>> Enumerate(const AssemblyTree& tree) {
  std::vector<std::vector<Vertex>> all;
  AssemblyTree::Cursor cursor = tree.Begin();
  do {
    all.emplace_back(cursor.sequence().begin(), cursor.sequence().end());
  } while (cursor.Next());
  return all;
}

// A second, recursive construction of the tree straight from the paper's Fig. 2 with the
// prefix-tree admission rule of paper-notes.md: a node's children are its inherited
// siblings (in order) followed by the parts whose last missing predecessor it is (by index).
std::vector<std::vector<Vertex>> RecursiveTree(const PrecedenceGraph& g) {
  const int n = g.part_count();
  std::vector<std::vector<Vertex>> out;
  std::vector<Vertex> path;
  std::vector<bool> placed(n, false);
  std::function<void(const std::vector<Vertex>&)> expand =
      [&](const std::vector<Vertex>& children) {
        if (static_cast<int>(path.size()) == n) {
          out.push_back(path);
          return;
        }
        for (size_t k = 0; k < children.size(); ++k) {
          const Vertex c = children[k];
          std::vector<Vertex> next;
          for (size_t m = 0; m < children.size(); ++m)
            if (m != k) next.push_back(children[m]);
          placed[c.value()] = true;
          path.push_back(c);
          for (Vertex v(0); v.value() < n; ++v) {
            if (placed[v.value()] || std::find(next.begin(), next.end(), v) != next.end()) continue;
            const auto& preds = g.predecessors(v);
            const bool ready = std::all_of(preds.begin(), preds.end(),
                                           [&](Vertex p) { return placed[p.value()]; });
            if (ready) next.push_back(v);
          }
          expand(next);
          path.pop_back();
          placed[c.value()] = false;
        }
      };
  std::vector<Vertex> roots;
  for (Vertex v(0); v.value() < n; ++v)
    if (g.predecessors(v).empty()) roots.push_back(v);
  expand(roots);
  return out;
}

PrecedenceGraph FromFile(const char* name) {
  return LoadPrecedenceFile(asmv::testing::SourceDir() + "/tests/data/precedence/" + name).Graph();
}

TEST(AssemblyTreeTest, DieSetHasTenSequencesAndThePapersFirst) {
  const AssemblyTree tree(FromFile("die-set.yaml"));
  const auto all = Enumerate(tree);
  EXPECT_EQ(all.size(), 10u);  // Fig. 3 of the paper: ten sequences
  // Equation (4): P1 P2 P3 P6 P4 P5 is the first sequence in the tree.
  EXPECT_EQ(all.front(), testing::Vertices({0, 1, 2, 5, 3, 4}));
}

TEST(AssemblyTreeTest, PendulumHas840Sequences) {
  const AssemblyTree tree(FromFile("pendulum.yaml"));
  EXPECT_EQ(Enumerate(tree).size(), 840u);  // the paper: 840 feasible sequences
}

TEST(AssemblyTreeTest, RandomGraphsMatchBruteForceAndFig2Order) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + trial % 8;
    const PrecedenceGraph g = testing::RandomDag(n, trial % 3 == 0 ? 0.15 : 0.35, rng);
    const AssemblyTree tree(g);
    const auto walked = Enumerate(tree);
    // Same set as filtering all n! permutations, without duplicates.
    const std::set<std::vector<Vertex>> unique(walked.begin(), walked.end());
    EXPECT_EQ(unique.size(), walked.size());
    const auto brute = testing::BruteForceSequences(g);
    EXPECT_EQ(std::set<std::vector<Vertex>>(brute.begin(), brute.end()), unique);
    // Same order as the recursive construction.
    EXPECT_EQ(walked, RecursiveTree(g)) << "trial " << trial;

    // The k-th sequence located directly equals the k-th enumerated, and a cursor placed
    // at k continues like the enumeration.
    const SequenceIndex index(g);
    ASSERT_EQ(index.total(), mpz_class(static_cast<unsigned long>(walked.size())));
    for (size_t k = 0; k < walked.size(); ++k) {
      EXPECT_EQ(tree.Sequence(index, mpz_class(static_cast<unsigned long>(k))), walked[k]);
    }
    const size_t middle = walked.size() / 2;
    AssemblyTree::Cursor cursor = tree.At(index, mpz_class(static_cast<unsigned long>(middle)));
    for (size_t k = middle; k < walked.size(); ++k) {
      ASSERT_FALSE(cursor.done());
      EXPECT_EQ(std::vector<Vertex>(cursor.sequence().begin(), cursor.sequence().end()), walked[k]);
      cursor.Next();
    }
    EXPECT_TRUE(cursor.done());
    EXPECT_TRUE(tree.At(index, index.total()).done());
  }
}

// Rank() inverts the enumeration: the k-th sequence walked has rank k, and a permutation
// outside the tree (brute force: one that breaks an edge) has none.
TEST(AssemblyTreeTest, RankInvertsTreeOrder) {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 7;
    const PrecedenceGraph g = testing::RandomDag(n, 0.3, rng);
    const AssemblyTree tree(g);
    const SequenceIndex index(g);
    const auto walked = Enumerate(tree);
    const std::set<std::vector<Vertex>> feasible(walked.begin(), walked.end());
    for (size_t k = 0; k < walked.size(); ++k) {
      EXPECT_EQ(tree.Rank(index, walked[k]), mpz_class(static_cast<unsigned long>(k)));
    }
    std::vector<Vertex> permutation(n);
    for (int k = 0; k < n; ++k) permutation[k] = Vertex(k);
    do {
      if (!feasible.count(permutation)) EXPECT_FALSE(tree.Rank(index, permutation).has_value());
    } while (std::next_permutation(permutation.begin(), permutation.end()));
  }
}

TEST(AssemblyTreeTest, SamplesAreFeasibleSeededAndCoverTheSet) {
  const PrecedenceGraph g = FromFile("die-set.yaml");
  const AssemblyTree tree(g);
  const SequenceIndex index(g);
  const auto a = tree.Sample(index, 400, 11);
  EXPECT_EQ(a, tree.Sample(index, 400, 11));
  EXPECT_NE(a, tree.Sample(index, 400, 12));
  const auto all = Enumerate(tree);
  std::map<std::vector<Vertex>, int> hits;
  for (const auto& s : a) {
    EXPECT_TRUE(std::find(all.begin(), all.end(), s) != all.end());
    ++hits[s];
  }
  // Uniform over 10 sequences: 400 draws hit each about 40 times; every one appears and
  // none dominates (a 6-sigma band for a binomial(400, 0.1) is 40 +- 36).
  EXPECT_EQ(hits.size(), 10u);
  for (const auto& [s, count] : hits) EXPECT_LT(count, 76);
}

}  // namespace
}  // namespace asmv::planner
