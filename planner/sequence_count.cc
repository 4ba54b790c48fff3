#include "planner/sequence_count.h"

#include <algorithm>

#include "tools/base/error.h"

namespace asmv::planner {
namespace {

// (sum of sizes)! / prod(size!)
mpz_class Multinomial(const std::vector<int>& sizes) {
  int total = 0;
  mpz_class denominator = 1;
  for (int s : sizes) {
    total += s;
    denominator *= Factorial(s);
  }
  return Factorial(total) / denominator;
}

// Product of |level|! over the longest-path levels of `graph`.
mpz_class LevelLowerBound(const PrecedenceGraph& graph) {
  const int n = graph.part_count();
  std::vector<int> level(n, 0);
  std::vector<int> indegree(n);
  std::vector<int> order;
  for (int v = 0; v < n; ++v) {
    indegree[v] = static_cast<int>(graph.predecessors(Vertex(v)).size());
    if (indegree[v] == 0) order.push_back(v);
  }
  for (size_t k = 0; k < order.size(); ++k) {
    for (Vertex w : graph.successors(Vertex(order[k]))) {
      level[w.value()] = std::max(level[w.value()], level[order[k]] + 1);
      if (--indegree[w.value()] == 0) order.push_back(w.value());
    }
  }
  std::vector<int> level_sizes(n, 0);
  for (int v = 0; v < n; ++v) ++level_sizes[level[v]];
  mpz_class bound = 1;
  for (int s : level_sizes) bound *= Factorial(s);
  return bound;
}

// n! / prod |chain|! over a greedy chain partition of `graph` (each chain follows closure
// edges, so it is a chain of the order).
mpz_class ChainUpperBound(const PrecedenceGraph& graph) {
  const int n = graph.part_count();
  const std::vector<PartSet> ancestors = graph.AncestorSets();
  std::vector<int> order(n);
  for (int v = 0; v < n; ++v) order[v] = v;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return ancestors[a].count() < ancestors[b].count(); });
  std::vector<int> chain_tail;  // last vertex of each chain
  std::vector<int> chain_sizes;
  for (int v : order) {
    size_t chosen = chain_tail.size();
    for (size_t c = 0; c < chain_tail.size(); ++c) {
      if (ancestors[v].contains(Vertex(chain_tail[c]))) {
        chosen = c;
        break;
      }
    }
    if (chosen == chain_tail.size()) {
      chain_tail.push_back(v);
      chain_sizes.push_back(1);
    } else {
      chain_tail[chosen] = v;
      ++chain_sizes[chosen];
    }
  }
  return Multinomial(chain_sizes);
}

}  // namespace

mpz_class Factorial(int n) {
  mpz_class result;
  mpz_fac_ui(result.get_mpz_t(), static_cast<unsigned long>(n));
  return result;
}

SequenceIndex::SequenceIndex(const PrecedenceGraph& graph, const LatticeOptions& options)
    : component_of_(graph.part_count()) {
  std::vector<int> sizes;
  total_ = 1;
  for (const std::vector<Vertex>& parts : graph.Components()) {
    std::optional<SubassemblyLattice> lattice =
        SubassemblyLattice::Build(graph.Subgraph(parts), options);
    if (!lattice) {
      throw Error("the lattice of subassemblies of a group of " + std::to_string(parts.size()) +
                  " parts exceeds the memory budget of " +
                  std::to_string(options.memory_budget_bytes >> 20) + " MiB");
    }
    for (size_t k = 0; k < parts.size(); ++k) {
      component_of_[parts[k].value()] = {static_cast<int>(components_.size()), static_cast<int>(k)};
    }
    total_ *= lattice->Completions(lattice->empty_node());
    sizes.push_back(static_cast<int>(parts.size()));
    components_.push_back({parts, std::move(*lattice)});
  }
  total_ *= Multinomial(sizes);
}

mpz_class SequenceIndex::Completions(const PartSet& placed) const {
  ASMV_CHECK(placed.size() == part_count());
  mpz_class product = 1;
  std::vector<int> remaining;
  remaining.reserve(components_.size());
  for (const Component& component : components_) {
    PartSet local(static_cast<int>(component.parts.size()));
    for (size_t k = 0; k < component.parts.size(); ++k) {
      if (placed.contains(component.parts[k])) local.insert(Vertex(static_cast<int>(k)));
    }
    const auto node = component.lattice.Find(local);
    if (!node) return 0;
    product *= component.lattice.Completions(*node);
    remaining.push_back(static_cast<int>(component.parts.size()) - local.count());
  }
  return product * Multinomial(remaining);
}

std::vector<int> SequenceIndex::component_sizes() const {
  std::vector<int> sizes;
  for (const Component& c : components_) sizes.push_back(static_cast<int>(c.parts.size()));
  return sizes;
}

std::vector<size_t> SequenceIndex::lattice_sizes() const {
  std::vector<size_t> sizes;
  for (const Component& c : components_) sizes.push_back(c.lattice.size());
  return sizes;
}

SequenceCount CountSequences(const PrecedenceGraph& graph, const LatticeOptions& options) {
  SequenceCount count;
  count.exact = true;
  count.lower = 1;
  count.upper = 1;
  for (const std::vector<Vertex>& parts : graph.Components()) {
    const PrecedenceGraph component = graph.Subgraph(parts);
    count.component_sizes.push_back(static_cast<int>(parts.size()));
    if (std::optional<SubassemblyLattice> lattice = SubassemblyLattice::Build(component, options)) {
      count.lattice_sizes.push_back(lattice->size());
      count.lower *= lattice->Completions(lattice->empty_node());
      count.upper *= lattice->Completions(lattice->empty_node());
      continue;
    }
    count.exact = false;
    count.lattice_sizes.push_back(0);
    count.lower *= LevelLowerBound(component);
    count.upper *= ChainUpperBound(component);
    if (!count.note.empty()) count.note += "; ";
    count.note += "the subassembly lattice of a group of " + std::to_string(parts.size()) +
                  " parts exceeds the memory budget of " +
                  std::to_string(options.memory_budget_bytes >> 20) + " MiB";
  }
  const mpz_class interleavings = Multinomial(count.component_sizes);
  count.lower *= interleavings;
  count.upper *= interleavings;
  return count;
}

}  // namespace asmv::planner
