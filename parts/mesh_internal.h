#pragma once
// Internal to parts: small building blocks of the mesh algorithms (edge keys, union-find).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace asmv::parts::internal {

/// One key per directed edge a -> b of non-negative vertex indices, for maps of edges.
inline std::uint64_t DirectedEdgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

/// Union-find over 0..n-1 with path halving. Joining makes the smaller root the root of
/// both sets, so each set's root is its smallest element whatever the order of joins.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  /// The root (smallest element) of i's set.
  std::size_t Find(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void Join(std::size_t a, std::size_t b) {
    a = Find(a), b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace asmv::parts::internal
