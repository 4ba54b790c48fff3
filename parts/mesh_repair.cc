#include "parts/mesh_repair.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

#include "parts/mesh_internal.h"
#include "tools/base/error.h"

namespace asmv::parts {
namespace {

struct BoundaryEdge {
  int triangle;
  int corner;
};

// Edges used by exactly one valid triangle (three distinct indices in range), in
// triangle order.
std::vector<BoundaryEdge> BoundaryEdges(const TriangleMesh& mesh) {
  struct DirectedEdge {
    std::uint64_t key;
    int triangle, corner;
  };
  std::vector<DirectedEdge> edges;
  const int n = static_cast<int>(mesh.vertices.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if ((tri.array() < 0).any() || (tri.array() >= n).any()) continue;
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::uint64_t>(tri[k]),
                 w = static_cast<std::uint64_t>(tri[(k + 1) % 3]);
      edges.push_back({std::min(u, w) << 32 | std::max(u, w), t, k});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const DirectedEdge& a, const DirectedEdge& b) {
    return a.key < b.key || (a.key == b.key && (a.triangle < b.triangle ||
                                                (a.triangle == b.triangle && a.corner < b.corner)));
  });
  std::vector<BoundaryEdge> boundary;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 1) boundary.push_back({edges[i].triangle, edges[i].corner});
    i = j;
  }
  std::sort(boundary.begin(), boundary.end(), [](const BoundaryEdge& a, const BoundaryEdge& b) {
    return a.triangle < b.triangle || (a.triangle == b.triangle && a.corner < b.corner);
  });
  return boundary;
}

struct Cell {
  std::int64_t x, y, z;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  size_t operator()(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9e3779b97f4a7c15ull;
    h ^= static_cast<std::uint64_t>(c.y) * 0xc2b2ae3d27d4eb4full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.z) * 0x165667b19e3779f9ull + (h << 6) + (h >> 2);
    return h;
  }
};

}  // namespace

std::vector<TJunction> FindTJunctions(const TriangleMesh& mesh, double tolerance_m) {
  const std::vector<BoundaryEdge> boundary = BoundaryEdges(mesh);
  if (boundary.empty()) return {};
  auto endpoints = [&](const BoundaryEdge& e) {
    const Eigen::Vector3i& t = mesh.triangles[e.triangle];
    return std::pair<int, int>(t[e.corner], t[(e.corner + 1) % 3]);
  };

  // Boundary vertices in a uniform grid whose cells are as large as a mean boundary edge,
  // so that an edge meets a handful of cells.
  std::vector<int> boundary_vertices;
  double total_length = 0.0;
  for (const BoundaryEdge& e : boundary) {
    const auto [a, b] = endpoints(e);
    boundary_vertices.push_back(a);
    boundary_vertices.push_back(b);
    total_length += (mesh.vertices[b] - mesh.vertices[a]).norm();
  }
  std::sort(boundary_vertices.begin(), boundary_vertices.end());
  boundary_vertices.erase(std::unique(boundary_vertices.begin(), boundary_vertices.end()),
                          boundary_vertices.end());
  const double cell = std::max(total_length / boundary.size(), 1e-12);
  auto cell_of = [&](const Eigen::Vector3d& p) {
    return Cell{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                static_cast<std::int64_t>(std::floor(p.y() / cell)),
                static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  std::unordered_map<Cell, std::vector<int>, CellHash> grid;
  for (int v : boundary_vertices) {
    if (mesh.vertices[v].allFinite()) grid[cell_of(mesh.vertices[v])].push_back(v);
  }

  std::vector<TJunction> junctions;
  for (const BoundaryEdge& e : boundary) {
    // Named copies, not a structured binding: the lambda below captures them (clang 14
    // cannot capture bindings).
    const auto ends = endpoints(e);
    const int ia = ends.first, ib = ends.second;
    const Eigen::Vector3d a = mesh.vertices[ia], d = mesh.vertices[ib] - a;
    const double length_squared = d.squaredNorm();
    if (!(length_squared > 0.0) || !std::isfinite(length_squared)) continue;
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(tolerance_m);
    const Cell lo = cell_of(a.cwiseMin(a + d) - margin), hi = cell_of(a.cwiseMax(a + d) + margin);
    std::vector<std::pair<double, int>> on_edge;
    auto test = [&](int v) {
      if (v == ia || v == ib) return;
      const Eigen::Vector3d p = mesh.vertices[v] - a;
      const double s = p.dot(d) / length_squared;
      if (s <= 0.0 || s >= 1.0) return;
      if ((p - s * d).norm() > tolerance_m) return;
      // Not at an endpoint either (a vertex duplicating an endpoint is no junction).
      if (s * s * length_squared <= tolerance_m * tolerance_m ||
          (1 - s) * (1 - s) * length_squared <= tolerance_m * tolerance_m) {
        return;
      }
      on_edge.emplace_back(s, v);
    };
    const double cells =
        double(hi.x - lo.x + 1) * double(hi.y - lo.y + 1) * double(hi.z - lo.z + 1);
    if (cells > static_cast<double>(boundary_vertices.size())) {
      // An edge much longer than the others: testing every vertex is cheaper.
      for (int v : boundary_vertices) {
        if (mesh.vertices[v].allFinite()) test(v);
      }
    } else {
      for (std::int64_t x = lo.x; x <= hi.x; ++x) {
        for (std::int64_t y = lo.y; y <= hi.y; ++y) {
          for (std::int64_t z = lo.z; z <= hi.z; ++z) {
            const auto it = grid.find(Cell{x, y, z});
            if (it == grid.end()) continue;
            for (int v : it->second) test(v);
          }
        }
      }
    }
    if (on_edge.empty()) continue;
    std::sort(on_edge.begin(), on_edge.end());
    TJunction junction{e.triangle, e.corner, {}};
    for (const auto& [s, v] : on_edge) junction.on_edge.push_back(v);
    junctions.push_back(std::move(junction));
  }
  return junctions;
}

std::vector<std::pair<int, int>> OpenEdges(const TriangleMesh& mesh) {
  using internal::DirectedEdgeKey;
  std::unordered_map<std::uint64_t, int> net;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      ++net[DirectedEdgeKey(t[k], t[(k + 1) % 3])];
      --net[DirectedEdgeKey(t[(k + 1) % 3], t[k])];
    }
  }
  std::vector<std::pair<int, int>> open;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (net[DirectedEdgeKey(t[k], t[(k + 1) % 3])] > 0) open.emplace_back(t[k], t[(k + 1) % 3]);
    }
  }
  return open;
}

TJunctionRepair SplitTJunctions(TriangleMesh mesh, double tolerance_m) {
  using Eigen::Vector3d;
  using Eigen::Vector3i;
  using internal::DirectedEdgeKey;
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles[i][k] < 0 || mesh.triangles[i][k] >= n) {
        throw Error("triangle " + std::to_string(i) + " refers to vertex " +
                    std::to_string(mesh.triangles[i][k]) + ", but there are " + std::to_string(n) +
                    " vertices");
      }
    }
  }
  TJunctionRepair repair;
  for (int pass = 0; pass < 4; ++pass) {
    const std::vector<std::pair<int, int>> open = OpenEdges(mesh);
    if (open.empty()) break;
    std::vector<int> ends;
    for (const auto& [a, b] : open) ends.push_back(a), ends.push_back(b);
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    std::unordered_map<std::uint64_t, char> is_open;
    for (const auto& [a, b] : open) is_open[DirectedEdgeKey(a, b)] = 1;
    std::vector<Vector3i> triangles;
    std::size_t split_now = 0;
    for (const Vector3i& t : mesh.triangles) {
      std::vector<int> polygon;
      bool split = false;
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        polygon.push_back(a);
        if (!is_open.count(DirectedEdgeKey(a, b))) continue;
        const Vector3d pa = mesh.vertices[a], ab = mesh.vertices[b] - pa;
        const double len2 = ab.squaredNorm();
        std::vector<std::pair<double, int>> on_edge;
        for (int v : ends) {
          if (v == a || v == b) continue;
          const double s = (mesh.vertices[v] - pa).dot(ab) / len2;
          if (s <= 0.0 || s >= 1.0) continue;
          if ((pa + s * ab - mesh.vertices[v]).norm() <= tolerance_m) on_edge.emplace_back(s, v);
        }
        std::sort(on_edge.begin(), on_edge.end());
        for (const auto& [s, v] : on_edge) polygon.push_back(v);
        split = split || !on_edge.empty();
      }
      if (!split) {
        triangles.push_back(t);
        continue;
      }
      // Fan from the centroid: the polygon is the triangle with extra points on its edges.
      const int centre = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) /
                              3.0);
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        triangles.emplace_back(centre, polygon[i], polygon[(i + 1) % polygon.size()]);
      }
      ++split_now;
    }
    mesh.triangles = std::move(triangles);
    repair.split_triangles += split_now;
    if (split_now == 0) break;
  }
  repair.mesh = std::move(mesh);
  return repair;
}

}  // namespace asmv::parts
