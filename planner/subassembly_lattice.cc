#include "planner/subassembly_lattice.h"

#include <algorithm>

#include "tools/base/error.h"

namespace asmv::planner {
namespace {

uint64_t HashWords(const uint64_t* words, size_t count) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (size_t k = 0; k < count; ++k) {
    h ^= words[k] + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
  }
  return h;
}

// Bytes a node costs beyond its words: a hash slot at load <= 1/2, a transition offset, and
// two arbitrary-precision counts (one limb each, at least).
constexpr size_t kNodeOverheadBytes =
    2 * sizeof(uint32_t) + sizeof(size_t) + 2 * (sizeof(mpz_class) + 8);

}  // namespace

std::optional<SubassemblyLattice> SubassemblyLattice::Build(const PrecedenceGraph& graph,
                                                            const LatticeOptions& options) {
  ASMV_CHECK(!graph.FindCycle());
  SubassemblyLattice lattice;
  const int n = graph.part_count();
  const size_t words = std::max<size_t>(1, (n + 63) / 64);
  lattice.part_count_ = n;
  lattice.words_per_node_ = words;

  std::vector<uint64_t> predecessor_words(n * words, 0);
  for (int p = 0; p < n; ++p) {
    for (Vertex q : graph.predecessors(Vertex(p)))
      predecessor_words[p * words + (q.value() >> 6)] |= uint64_t{1} << (q.value() & 63);
  }
  const size_t node_bytes = words * sizeof(uint64_t) + kNodeOverheadBytes;
  const size_t transition_bytes = sizeof(Transition);

  lattice.hash_slots_.assign(1024, 0);
  auto insert = [&](const uint64_t* node) -> NodeId {
    if (auto found = lattice.FindWords(node)) return *found;
    const NodeId id = static_cast<NodeId>(lattice.node_words_.size() / words);
    lattice.node_words_.insert(lattice.node_words_.end(), node, node + words);
    if (2 * (id + 1) > lattice.hash_slots_.size()) {
      std::vector<uint32_t> slots(lattice.hash_slots_.size() * 2, 0);
      const size_t mask = slots.size() - 1;
      for (NodeId k = 0; k <= id; ++k) {
        size_t s = HashWords(&lattice.node_words_[k * words], words) & mask;
        while (slots[s] != 0) s = (s + 1) & mask;
        slots[s] = k + 1;
      }
      lattice.hash_slots_ = std::move(slots);
    } else {
      const size_t mask = lattice.hash_slots_.size() - 1;
      size_t s = HashWords(node, words) & mask;
      while (lattice.hash_slots_[s] != 0) s = (s + 1) & mask;
      lattice.hash_slots_[s] = id + 1;
    }
    return id;
  };

  std::vector<uint64_t> current(words, 0);
  insert(current.data());
  // Nodes are discovered level by level, so scanning them in id order is a breadth-first
  // walk and every transition goes from a lower id to a higher one.
  for (NodeId node = 0; node < lattice.node_words_.size() / words; ++node) {
    const size_t used = (lattice.node_words_.size() / words) * node_bytes +
                        lattice.transitions_.size() * transition_bytes;
    if (used > options.memory_budget_bytes) return std::nullopt;
    lattice.transitions_begin_.push_back(lattice.transitions_.size());
    std::copy_n(&lattice.node_words_[node * words], words, current.data());
    for (int p = 0; p < n; ++p) {
      if ((current[p >> 6] >> (p & 63)) & 1u) continue;
      bool addable = true;
      for (size_t k = 0; k < words && addable; ++k) {
        addable = (predecessor_words[p * words + k] & ~current[k]) == 0;
      }
      if (!addable) continue;
      current[p >> 6] |= uint64_t{1} << (p & 63);
      const NodeId target = insert(current.data());
      current[p >> 6] &= ~(uint64_t{1} << (p & 63));
      lattice.transitions_.push_back({Vertex(p), target});
    }
  }
  lattice.transitions_begin_.push_back(lattice.transitions_.size());

  const size_t count = lattice.size();
  lattice.completions_.assign(count, mpz_class(0));
  lattice.arrivals_.assign(count, mpz_class(0));
  lattice.completions_[count - 1] = 1;
  for (size_t node = count - 1; node-- > 0;) {
    for (const Transition& t : lattice.Transitions(static_cast<NodeId>(node))) {
      lattice.completions_[node] += lattice.completions_[t.target];
    }
  }
  lattice.arrivals_[0] = 1;
  for (size_t node = 0; node < count; ++node) {
    for (const Transition& t : lattice.Transitions(static_cast<NodeId>(node))) {
      lattice.arrivals_[t.target] += lattice.arrivals_[node];
    }
  }
  return lattice;
}

PartSet SubassemblyLattice::Parts(NodeId node) const {
  PartSet parts(part_count_);
  for (int p = 0; p < part_count_; ++p) {
    if ((node_words_[node * words_per_node_ + (p >> 6)] >> (p & 63)) & 1u) parts.insert(Vertex(p));
  }
  return parts;
}

std::optional<SubassemblyLattice::NodeId> SubassemblyLattice::Find(const PartSet& parts) const {
  ASMV_CHECK(parts.size() == part_count_);
  std::vector<uint64_t> words(words_per_node_, 0);
  std::copy(parts.words().begin(), parts.words().end(), words.begin());
  return FindWords(words.data());
}

std::optional<SubassemblyLattice::NodeId> SubassemblyLattice::FindWords(
    const uint64_t* words) const {
  const size_t mask = hash_slots_.size() - 1;
  for (size_t s = HashWords(words, words_per_node_) & mask; hash_slots_[s] != 0;
       s = (s + 1) & mask) {
    const NodeId id = hash_slots_[s] - 1;
    const uint64_t* candidate = &node_words_[id * words_per_node_];
    if (std::equal(candidate, candidate + words_per_node_, words)) return id;
  }
  return std::nullopt;
}

size_t SubassemblyLattice::memory_bytes() const {
  size_t bytes = node_words_.size() * sizeof(uint64_t) + hash_slots_.size() * sizeof(uint32_t) +
                 transitions_begin_.size() * sizeof(size_t) +
                 transitions_.size() * sizeof(Transition);
  for (const auto* counts : {&completions_, &arrivals_}) {
    for (const mpz_class& c : *counts)
      bytes += sizeof(mpz_class) + mpz_size(c.get_mpz_t()) * sizeof(mp_limb_t);
  }
  return bytes;
}

}  // namespace asmv::planner
