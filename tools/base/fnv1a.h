#pragma once
// 64-bit FNV-1a, fed in pieces: a fingerprint that tells one file, key or set from another
// (the trace's record of its CSVs, the decomposition cache's keys, the shards' shares). It
// detects accidents, not forgery.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace asmv {

class Fnv1a {
 public:
  /// Adds `size` bytes at `data`.
  Fnv1a& Add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) state_ = (state_ ^ bytes[i]) * kPrime;
    return *this;
  }
  Fnv1a& Add(std::string_view bytes) { return Add(bytes.data(), bytes.size()); }
  /// Adds the 8 bytes of `word`, least significant first whatever the machine's byte order.
  Fnv1a& AddLittleEndian(std::uint64_t word) {
    for (int byte = 0; byte < 8; ++byte) state_ = (state_ ^ ((word >> (8 * byte)) & 0xffu)) * kPrime;
    return *this;
  }
  std::uint64_t value() const { return state_; }

 private:
  static constexpr std::uint64_t kPrime = 0x100000001b3ull;
  std::uint64_t state_ = 0xcbf29ce484222325ull;  // the offset basis
};

}  // namespace asmv
