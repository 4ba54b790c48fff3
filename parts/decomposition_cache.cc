#include "parts/decomposition_cache.h"



#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "tools/base/file_read.h"
#include "tools/base/atomic_file.h"
#include "tools/base/error.h"
#include "tools/base/fnv1a.h"
#include "tools/base/log.h"

namespace asmv::parts::internal {
namespace {

constexpr char kMagic[8] = {'A', 'S', 'M', 'V', 'C', 'D', 'E', 'C'};
constexpr std::uint32_t kFormatVersion = 3;
// Bump when the decomposition algorithm changes its results: old files then miss.
// 2: slivers dropped and counted, flat regions of each side merged after a cut, hulls
//    without inverted faces.
// 3: decomposed in the canonical frame, work budget, relative threshold.
// 4: the hull-to-piece distance bounded from the certified concavity where that suffices
//    (its fidelity figure and the work spent change; a mesh stopped by its budget gets
//    other pieces).
// 5: cut sides closed (cross-section points joined, faces in the plane covered by the
//    caps), cuts checked by their edges, vertices within the CAD flatness taken as on the
//    plane, flakes dropped, canonical frame (axes on large faces' normals) by default.
// 6: a cap the triangulator folds over itself (a triangle facing backwards) leaves its side
//    open, so the cut is not taken.
constexpr std::uint64_t kAlgorithmVersion = 6;

// A second, independent hash: splitmix64 finalizer chained over 8-byte words.
struct MixHash {
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  std::uint64_t pending = 0;
  int filled = 0;
  static std::uint64_t Mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  void Add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      pending |= static_cast<std::uint64_t>(bytes[i]) << (8 * filled);
      if (++filled == 8) Flush();
    }
  }
  void Flush() {
    state = Mix(state ^ pending) + 0x9e3779b97f4a7c15ull;
    pending = 0;
    filled = 0;
  }
  std::uint64_t Value() {
    Flush();
    return state;
  }
};

class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.append(p, sizeof(T));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& bytes, std::size_t end) : bytes_(bytes), end_(end) {}
  template <typename T>
  bool Get(T& value) {
    if (end_ - pos_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool GetFinite(double& value) { return Get(value) && std::isfinite(value); }
  bool AtEnd() const { return pos_ == end_; }
  std::size_t remaining() const { return end_ - pos_; }

 private:
  const std::string& bytes_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

std::uint64_t Checksum(const std::string& bytes, std::size_t size) {
  Fnv1a h;
  h.Add(bytes.data(), size);
  return h.value();
}

std::optional<Decomposition> Parse(const std::string& bytes, const CacheKey& key) {
  if (bytes.size() < sizeof(kMagic) + sizeof(std::uint64_t)) return std::nullopt;
  const std::size_t body = bytes.size() - sizeof(std::uint64_t);
  std::uint64_t stored_sum = 0;
  std::memcpy(&stored_sum, bytes.data() + body, sizeof(stored_sum));
  if (stored_sum != Checksum(bytes, body)) return std::nullopt;
  Reader in(bytes, body);
  char magic[8];
  for (char& c : magic) {
    if (!in.Get(c)) return std::nullopt;
  }
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) return std::nullopt;
  std::uint32_t version = 0;
  CacheKey stored;
  if (!in.Get(version) || version != kFormatVersion) return std::nullopt;
  if (!in.Get(stored.primary) || !in.Get(stored.secondary)) return std::nullopt;
  if (stored.primary != key.primary || stored.secondary != key.secondary) return std::nullopt;
  Decomposition d;
  DecompositionFidelity& f = d.fidelity;
  std::uint8_t met = 0, exhausted = 0;
  if (!in.Get(f.piece_count) || !in.GetFinite(f.mesh_volume_m3) ||
      !in.GetFinite(f.hull_volume_m3) || !in.GetFinite(f.volume_error) ||
      !in.GetFinite(f.max_concavity_m) || !in.GetFinite(f.max_excess_m) ||
      !in.GetFinite(f.excess_sample_step_m) || !in.Get(met) || met > 1 ||
      !in.Get(f.t_junctions_repaired) || !in.Get(f.degenerate_triangles_dropped) ||
      !in.Get(f.slivers_dropped) || f.slivers_dropped < 0 || !in.GetFinite(f.sliver_volume_m3) ||
      !in.GetFinite(f.threshold_m) || !in.GetFinite(f.resolution_m) || !in.Get(f.work) ||
      !in.Get(exhausted) || exhausted > 1) {
    return std::nullopt;
  }
  f.threshold_met = met == 1;
  f.work_budget_exhausted = exhausted == 1;
  std::uint32_t pieces = 0;
  if (!in.Get(pieces) || static_cast<int>(pieces) != f.piece_count || f.piece_count < 0) {
    return std::nullopt;
  }
  for (std::uint32_t i = 0; i < pieces; ++i) {
    std::uint32_t count = 0;
    if (!in.Get(count) || count < 4 || count > in.remaining() / (3 * sizeof(double))) {
      return std::nullopt;
    }
    ConvexPiece piece;
    piece.points_P.resize(count);
    for (Eigen::Vector3d& p : piece.points_P) {
      if (!in.GetFinite(p.x()) || !in.GetFinite(p.y()) || !in.GetFinite(p.z())) return std::nullopt;
    }
    d.pieces.push_back(std::move(piece));
  }
  if (!in.AtEnd()) return std::nullopt;
  return d;
}

}  // namespace

CacheKey MakeCacheKey(const TriangleMesh& mesh, const DecompositionOptions& options) {
  Fnv1a a;
  MixHash b;
  auto add = [&](const void* data, std::size_t size) {
    a.Add(data, size);
    b.Add(data, size);
  };
  const std::uint64_t header[4] = {kFormatVersion, kAlgorithmVersion, mesh.vertices.size(),
                                   mesh.triangles.size()};
  add(header, sizeof(header));
  for (const Eigen::Vector3d& v : mesh.vertices) add(v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3i& t : mesh.triangles) add(t.data(), 3 * sizeof(int));
  add(&options.max_concavity_m, sizeof(double));
  add(&options.concavity_resolution_m, sizeof(double));
  add(&options.max_pieces, sizeof(int));
  add(&options.reflex_edge_candidates, sizeof(int));
  add(&options.max_concavity_fraction, sizeof(double));
  const std::uint8_t canonical = options.canonical_frame ? 1 : 0;
  add(&canonical, sizeof(canonical));
  add(&options.max_work, sizeof(options.max_work));
  return {a.value(), b.Value()};
}

std::string CacheFilePath(const std::string& dir, const CacheKey& key) {
  char name[64];
  std::snprintf(name, sizeof(name), "convex-%016llx.asmvcd",
                static_cast<unsigned long long>(key.primary));
  return (std::filesystem::path(dir) / name).string();
}

std::optional<Decomposition> LoadCachedDecomposition(const std::string& dir, const CacheKey& key) {
  const std::string path = CacheFilePath(dir, key);
  const std::optional<std::string> bytes = ReadFileBytes(path);
  if (!bytes) return std::nullopt;
  std::optional<Decomposition> d = Parse(*bytes, key);
  if (!d) log::Warning(path + ": ignoring an invalid convex decomposition cache file");
  return d;
}

void StoreCachedDecomposition(const std::string& dir, const CacheKey& key,
                              const Decomposition& decomposition) {
  const std::string path = CacheFilePath(dir, key);
  Writer out;
  for (char c : kMagic) out.Put(c);
  out.Put(kFormatVersion);
  out.Put(key.primary);
  out.Put(key.secondary);
  const DecompositionFidelity& f = decomposition.fidelity;
  out.Put(f.piece_count);
  for (double v : {f.mesh_volume_m3, f.hull_volume_m3, f.volume_error, f.max_concavity_m,
                   f.max_excess_m, f.excess_sample_step_m}) {
    out.Put(v);
  }
  out.Put(static_cast<std::uint8_t>(f.threshold_met ? 1 : 0));
  out.Put(f.t_junctions_repaired);
  out.Put(f.degenerate_triangles_dropped);
  out.Put(f.slivers_dropped);
  out.Put(f.sliver_volume_m3);
  out.Put(f.threshold_m);
  out.Put(f.resolution_m);
  out.Put(f.work);
  out.Put(static_cast<std::uint8_t>(f.work_budget_exhausted ? 1 : 0));
  out.Put(static_cast<std::uint32_t>(decomposition.pieces.size()));
  for (const ConvexPiece& piece : decomposition.pieces) {
    out.Put(static_cast<std::uint32_t>(piece.points_P.size()));
    for (const Eigen::Vector3d& p : piece.points_P) out.Put(p.x()), out.Put(p.y()), out.Put(p.z());
  }
  out.Put(Checksum(out.bytes(), out.bytes().size()));
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  WriteFileAtomically(path, out.bytes());
}

}  // namespace asmv::parts::internal
