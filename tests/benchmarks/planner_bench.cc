// Planner benchmarks: exact counts on assembly-like graphs, streaming the pendulum's
// sequences, and direct k-th sequence lookup. Run: build/tests/benchmarks/planner_bench

#include <benchmark/benchmark.h>

#include <random>

#include "planner/assembly_tree.h"
#include "planner/sequence_count.h"

namespace asmv::planner {
namespace {

enum class Shape { kLayers, kChains, kGroups };

// Assembly-like precedence graphs of `n` parts, deterministic for a shape and size.
// Layers: a base part, then layers of 4 parts, each resting on 1-2 parts of the layer below.
// Chains: a base carrying 6 stacks (a post, spacers, a nut...) and a cover on three of them.
// Groups: independent subassemblies of 8-12 parts, each built like Layers.
PrecedenceGraph AssemblyLike(Shape shape, int n) {
  std::mt19937 rng(n * 31 + static_cast<int>(shape));
  std::vector<Edge> edges;
  auto layered = [&](int first, int count) {
    std::vector<int> below{first};
    for (int next = first + 1; next < first + count;) {
      std::vector<int> layer;
      for (int k = 0; k < 4 && next < first + count; ++k) layer.push_back(next++);
      for (int p : layer) {
        std::uniform_int_distribution<size_t> pick(0, below.size() - 1);
        const int a = below[pick(rng)];
        const int b = below[pick(rng)];
        edges.push_back({Vertex(a), Vertex(p)});
        if (b != a) edges.push_back({Vertex(b), Vertex(p)});
      }
      below = layer;
    }
  };
  switch (shape) {
    case Shape::kLayers:
      layered(0, n);
      break;
    case Shape::kChains: {
      const int stacks = 6;
      const int cover = n - 1;
      for (int p = 1; p < cover; ++p)
        edges.push_back({Vertex(p <= stacks ? 0 : p - stacks), Vertex(p)});
      for (int s = 0; s < 3; ++s) edges.push_back({Vertex(cover - 1 - s), Vertex(cover)});
      break;
    }
    case Shape::kGroups:
      for (int first = 0; first < n;) {
        const int size = std::min(n - first, 8 + static_cast<int>(rng() % 5));
        layered(first, size);
        first += size;
      }
      break;
  }
  return PrecedenceGraph(n, edges);
}

void BM_ExactCount(benchmark::State& state) {
  const PrecedenceGraph g =
      AssemblyLike(static_cast<Shape>(state.range(0)), static_cast<int>(state.range(1)));
  SequenceCount count;
  for (auto _ : state) {
    count = CountSequences(g);
    benchmark::DoNotOptimize(count.lower.get_mpz_t());
  }
  size_t nodes = 0;
  for (size_t s : count.lattice_sizes) nodes += s;
  state.counters["lattice_nodes"] = static_cast<double>(nodes);
  state.counters["count_digits"] = static_cast<double>(count.lower.get_str().size());
  state.counters["exact"] = count.exact;
}
BENCHMARK(BM_ExactCount)
    ->ArgNames({"shape", "parts"})
    ->ArgsProduct({{0, 1, 2}, {40, 60}})
    ->Unit(benchmark::kMillisecond);

PrecedenceGraph Pendulum() {
  // Table 2's direct constraints between parts (P1 = vertex 0).
  constexpr std::pair<int, int> kEdges[] = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {1, 6},
                                            {2, 6}, {5, 7}, {3, 8}, {4, 8}, {6, 8}, {7, 8}};
  std::vector<Edge> edges;
  for (const auto& [before, after] : kEdges) edges.push_back({Vertex(before), Vertex(after)});
  return PrecedenceGraph(9, edges);
}

void BM_StreamPendulum(benchmark::State& state) {
  const AssemblyTree tree(Pendulum());
  int64_t sequences = 0;
  for (auto _ : state) {
    AssemblyTree::Cursor cursor = tree.Begin();
    do {
      benchmark::DoNotOptimize(cursor.sequence().data());
      ++sequences;
    } while (cursor.Next());
  }
  state.SetItemsProcessed(sequences);
}
BENCHMARK(BM_StreamPendulum);

void BM_KthSequence(benchmark::State& state) {
  const PrecedenceGraph g =
      AssemblyLike(static_cast<Shape>(state.range(0)), static_cast<int>(state.range(1)));
  const AssemblyTree tree(g);
  const SequenceIndex index(g);
  gmp_randclass random(gmp_randinit_mt);
  random.seed(7);
  for (auto _ : state) {
    state.PauseTiming();
    const mpz_class rank = random.get_z_range(index.total());
    state.ResumeTiming();
    benchmark::DoNotOptimize(tree.Sequence(index, rank).data());
  }
}
BENCHMARK(BM_KthSequence)
    ->ArgNames({"shape", "parts"})
    ->ArgsProduct({{0, 1, 2}, {40, 60}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace asmv::planner

BENCHMARK_MAIN();
