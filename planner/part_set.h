#pragma once
// A set of parts (a subassembly) as a bitset over precedence-graph vertices 0..n-1.

#include <bit>
#include <cstdint>
#include <vector>

#include "planner/part_index.h"

namespace asmv::planner {

/// A fixed-size set of graph vertices 0..size()-1 (vertex k is part P(k+1)).
class PartSet {
 public:
  PartSet() = default;
  explicit PartSet(int size) : size_(size), words_((size + 63) / 64, 0) {}

  int size() const { return size_; }
  bool contains(Vertex v) const { return (words_[v.value() >> 6] >> (v.value() & 63)) & 1u; }
  void insert(Vertex v) { words_[v.value() >> 6] |= uint64_t{1} << (v.value() & 63); }
  void erase(Vertex v) { words_[v.value() >> 6] &= ~(uint64_t{1} << (v.value() & 63)); }

  int count() const {
    int total = 0;
    for (uint64_t w : words_) total += std::popcount(w);
    return total;
  }
  bool empty() const { return count() == 0; }
  /// True when every member of this set is in `other`.
  bool IsSubsetOf(const PartSet& other) const {
    for (size_t k = 0; k < words_.size(); ++k) {
      if (words_[k] & ~other.words_[k]) return false;
    }
    return true;
  }
  PartSet& operator|=(const PartSet& other) {
    for (size_t k = 0; k < words_.size(); ++k) words_[k] |= other.words_[k];
    return *this;
  }
  /// Members in increasing order.
  std::vector<Vertex> Members() const {
    std::vector<Vertex> out;
    for (size_t k = 0; k < words_.size(); ++k) {
      for (uint64_t w = words_[k]; w != 0; w &= w - 1) {
        out.push_back(Vertex(static_cast<int>(k * 64) + std::countr_zero(w)));
      }
    }
    return out;
  }
  const std::vector<uint64_t>& words() const { return words_; }
  bool operator==(const PartSet& other) const = default;

 private:
  int size_ = 0;
  std::vector<uint64_t> words_;
};

}  // namespace asmv::planner
