#pragma once
// Internal to the convex decomposition: the on-disk cache of decompositions.
//
// One file per decomposition, `<dir>/convex-<key>.asmvcd`, where <key> is a 64-bit hash
// (hex) of the mesh's vertex and triangle bytes, the options that change the result and
// the algorithm version. Layout (little-endian, as written by this machine):
//   8 bytes magic "ASMVCDEC", u32 format version, u64 key, u64 second key (a different
//   hash of the same bytes), fidelity (i32 pieces, 6 f64, u8 threshold_met, 3 i32, f64,
//   threshold and resolution f64, i64 work, u8 work budget exhausted),
//   u32 piece count, per piece u32 point count and 3 f64 per point, then a u64 checksum
//   of everything before it.
// A file that fails any check (size, magic, version, keys, checksum, non-finite values)
// is ignored, never trusted.

#include <cstdint>
#include <optional>
#include <string>

#include "parts/convex_decomposition.h"

namespace asmv::parts::internal {

struct CacheKey {
  std::uint64_t primary = 0;
  std::uint64_t secondary = 0;
};

/// The key of decomposing `mesh` with `options` (cache_dir and mesh_name excluded).
CacheKey MakeCacheKey(const TriangleMesh& mesh, const DecompositionOptions& options);

/// The file of `key` in `dir`.
std::string CacheFilePath(const std::string& dir, const CacheKey& key);

/// The cached decomposition, or nullopt when absent or not valid (a warning is logged for
/// a file that exists but is not valid).
std::optional<Decomposition> LoadCachedDecomposition(const std::string& dir, const CacheKey& key);

/// Writes `decomposition` (through a temporary file renamed into place). Throws
/// asmv::Error naming the file when it cannot be written.
void StoreCachedDecomposition(const std::string& dir, const CacheKey& key,
                              const Decomposition& decomposition);

}  // namespace asmv::parts::internal
