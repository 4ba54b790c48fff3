// RepairMesh (mesh_repair.h): weld, drop degenerate and duplicate triangles, split
// non-manifold edges, close T-junctions, orient, fill holes.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>

#include "parts/mesh_internal.h"
#include "parts/mesh_repair.h"
#include "parts/polygon_triangulation.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::parts {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;
using internal::DirectedEdgeKey;
using internal::DisjointSets;

std::uint64_t UndirectedKey(int a, int b) { return DirectedEdgeKey(std::min(a, b), std::max(a, b)); }

void Validate(const TriangleMesh& mesh, const MeshRepairOptions& options) {
  const int n = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < n; ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw Error("mesh repair: vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      if (v < 0 || v >= n) {
        throw Error("mesh repair: triangle " + std::to_string(t) + " refers to vertex " +
                    std::to_string(v) + ", but there are " + std::to_string(n) + " vertices");
      }
    }
  }
  if (!(options.weld_tolerance_m >= 0) || !std::isfinite(options.weld_tolerance_m)) {
    throw Error("mesh repair: the weld tolerance must be a non-negative length");
  }
  if (options.max_hole_edges < 3) throw Error("mesh repair: the largest hole to fill must have 3 edges or more");
}

// Each vertex joined to the first vertex (index order) within `tolerance` of it; returns
// how many were joined.
std::size_t Weld(TriangleMesh& mesh, double tolerance) {
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<int> target(n);
  std::size_t joined = 0;
  // Grid of cells `tolerance` wide holding the kept vertices; a vertex is compared with the
  // kept vertices of the 27 cells around it. Cell indices are clamped, which only puts
  // far-apart vertices in one cell (they are still compared by distance).
  const double cell = tolerance > 0 ? tolerance : 1.0;
  auto index = [&](double x) {
    const double c = std::floor(x / cell);
    return static_cast<std::int64_t>(std::clamp(c, -4.0e18, 4.0e18));
  };
  std::map<std::array<std::int64_t, 3>, std::vector<int>> grid;
  for (int i = 0; i < n; ++i) {
    const Vector3d& p = mesh.vertices[i];
    const std::array<std::int64_t, 3> c = {index(p.x()), index(p.y()), index(p.z())};
    int found = -1;
    for (std::int64_t dx = -1; dx <= 1 && found < 0; ++dx) {
      for (std::int64_t dy = -1; dy <= 1 && found < 0; ++dy) {
        for (std::int64_t dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if ((mesh.vertices[j] - p).norm() <= tolerance && (found < 0 || j < found)) found = j;
          }
        }
      }
    }
    if (found >= 0) {
      target[i] = found;
      ++joined;
    } else {
      target[i] = i;
      grid[c].push_back(i);
    }
  }
  for (Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) t[k] = target[t[k]];
  }
  return joined;
}

void DropDegenerate(TriangleMesh& mesh, MeshRepairReport& report) {
  std::vector<Vector3i> kept;
  std::map<std::array<int, 3>, int> seen;
  for (const Vector3i& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++report.degenerate_triangles_dropped;
      continue;
    }
    std::array<int, 3> sorted = {t[0], t[1], t[2]};
    std::sort(sorted.begin(), sorted.end());
    if (!seen.emplace(sorted, 1).second) {
      ++report.duplicate_triangles_dropped;
      continue;
    }
    kept.push_back(t);
  }
  mesh.triangles = std::move(kept);
}

// Uses of each undirected edge: (triangle, corner) with the edge from corner to corner + 1.
struct EdgeUse {
  int triangle, corner;
};
std::map<std::uint64_t, std::vector<EdgeUse>> EdgeUses(const TriangleMesh& mesh) {
  std::map<std::uint64_t, std::vector<EdgeUse>> uses;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    for (int k = 0; k < 3; ++k) {
      uses[UndirectedKey(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])].push_back({t, k});
    }
  }
  return uses;
}

// Corner index (3 per triangle) of triangle t's use of vertex v.
int CornerOf(const TriangleMesh& mesh, int t, int v) {
  for (int k = 0; k < 3; ++k) {
    if (mesh.triangles[t][k] == v) return 3 * t + k;
  }
  return -1;
}

// Pairs the triangles around a non-manifold edge u-v (u < v) so that each pair bounds one
// solid wedge: sorted by angle around u -> v, a triangle running v -> u has its solid side
// towards increasing angle, so it pairs with the next one if that runs u -> v. Those left
// unpaired stay on their own.
std::vector<std::pair<int, int>> PairAroundEdge(const TriangleMesh& mesh, int u, int v,
                                                const std::vector<EdgeUse>& uses) {
  const Vector3d e = (mesh.vertices[v] - mesh.vertices[u]).normalized();
  Vector3d x = e.unitOrthogonal();
  const Vector3d y = e.cross(x);
  struct Around {
    double angle;
    int triangle;
    bool forward;  // runs u -> v
  };
  std::vector<Around> around;
  for (const EdgeUse& use : uses) {
    const Vector3i& t = mesh.triangles[use.triangle];
    const int w = t[(use.corner + 2) % 3];
    const Vector3d d = mesh.vertices[w] - mesh.vertices[u];
    around.push_back({std::atan2(d.dot(y), d.dot(x)), use.triangle, t[use.corner] == u});
  }
  std::stable_sort(around.begin(), around.end(),
                   [](const Around& a, const Around& b) { return a.angle < b.angle; });
  const std::size_t n = around.size();
  std::vector<char> paired(n, 0);
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (paired[i] || paired[j] || around[i].forward || !around[j].forward) continue;
    paired[i] = paired[j] = 1;
    pairs.emplace_back(around[i].triangle, around[j].triangle);
  }
  return pairs;
}

void SplitNonManifold(TriangleMesh& mesh, MeshRepairReport& report) {
  const auto uses = EdgeUses(mesh);
  DisjointSets corners(3 * mesh.triangles.size());
  auto join = [&](int t1, int t2, int u, int v) {
    corners.Join(CornerOf(mesh, t1, u), CornerOf(mesh, t2, u));
    corners.Join(CornerOf(mesh, t1, v), CornerOf(mesh, t2, v));
  };
  std::vector<char> split_vertex(mesh.vertices.size(), 0);
  for (const auto& [key, list] : uses) {
    const int u = static_cast<int>(key >> 32), v = static_cast<int>(key & 0xffffffffu);
    if (list.size() == 2) join(list[0].triangle, list[1].triangle, u, v);
    if (list.size() <= 2) continue;
    ++report.non_manifold_edges_split;
    split_vertex[u] = split_vertex[v] = 1;
    for (const auto& [t1, t2] : PairAroundEdge(mesh, u, v, list)) join(t1, t2, u, v);
  }
  if (report.non_manifold_edges_split == 0) return;
  // At each vertex of a split edge, each group of corners joined across edges keeps (the
  // group of the first corner) or gets (the others) a vertex of its own.
  std::unordered_map<std::size_t, int> copy_of_group;
  std::vector<int> first_group(mesh.vertices.size(), -1);
  for (int c = 0; c < static_cast<int>(3 * mesh.triangles.size()); ++c) {
    int& vertex = mesh.triangles[c / 3][c % 3];
    if (!split_vertex[vertex]) continue;
    const std::size_t group = corners.Find(c);
    if (first_group[vertex] < 0) first_group[vertex] = static_cast<int>(group);
    if (static_cast<int>(group) == first_group[vertex]) continue;
    auto [it, added] = copy_of_group.emplace(group, static_cast<int>(mesh.vertices.size()));
    if (added) {
      const Vector3d p = mesh.vertices[vertex];
      mesh.vertices.push_back(p);
      ++report.vertices_added_by_split;
    }
    vertex = it->second;
  }
}

// Signed volume of the triangles `members` about the mean of their vertices.
double ShellVolume(const TriangleMesh& mesh, const std::vector<int>& members) {
  Vector3d centre = Vector3d::Zero();
  for (int t : members) {
    for (int k = 0; k < 3; ++k) centre += mesh.vertices[mesh.triangles[t][k]];
  }
  centre /= 3.0 * members.size();
  double six = 0;
  for (int t : members) {
    const Vector3i& tri = mesh.triangles[t];
    six += (mesh.vertices[tri[0]] - centre)
               .dot((mesh.vertices[tri[1]] - centre).cross(mesh.vertices[tri[2]] - centre));
  }
  return six / 6.0;
}

std::size_t Orient(TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.triangles.size());
  const auto uses = EdgeUses(mesh);
  // Neighbours across manifold edges, with whether they run the edge the same way.
  std::vector<std::vector<std::pair<int, bool>>> neighbours(n);
  for (const auto& [key, list] : uses) {
    if (list.size() != 2) continue;
    const Vector3i& a = mesh.triangles[list[0].triangle];
    const Vector3i& b = mesh.triangles[list[1].triangle];
    const bool same = a[list[0].corner] == b[list[1].corner];
    neighbours[list[0].triangle].push_back({list[1].triangle, same});
    neighbours[list[1].triangle].push_back({list[0].triangle, same});
  }
  std::vector<int> flip(n, -1);
  std::size_t flipped = 0;
  for (int seed = 0; seed < n; ++seed) {
    if (flip[seed] >= 0) continue;
    std::vector<int> shell = {seed};
    flip[seed] = 0;
    for (std::size_t i = 0; i < shell.size(); ++i) {
      const int t = shell[i];
      for (const auto& [other, same] : neighbours[t]) {
        if (flip[other] >= 0) continue;
        flip[other] = flip[t] ^ (same ? 1 : 0);
        shell.push_back(other);
      }
    }
    for (int t : shell) {
      if (flip[t]) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    }
    const bool inside_out = ShellVolume(mesh, shell) < 0;
    for (int t : shell) {
      if (inside_out) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
      if (flip[t] != (inside_out ? 1 : 0)) ++flipped;
    }
  }
  return flipped;
}

// Fills the loop (vertex indices, in the order the mesh's triangles run its edges) with
// triangles running the other way; false when the triangulation fails.
bool FillLoop(TriangleMesh& mesh, std::vector<int> loop, std::size_t& added) {
  std::reverse(loop.begin(), loop.end());
  const int k = static_cast<int>(loop.size());
  Vector3d normal = Vector3d::Zero(), centre = Vector3d::Zero();
  for (int i = 0; i < k; ++i) {
    const Vector3d& p = mesh.vertices[loop[i]];
    const Vector3d& q = mesh.vertices[loop[(i + 1) % k]];
    normal += p.cross(q);
    centre += p;
  }
  centre /= k;
  if (normal.norm() > 0) {
    normal.normalize();
    const Vector3d x = normal.unitOrthogonal(), y = normal.cross(x);
    std::vector<Eigen::Vector2d> points;
    for (int v : loop) {
      const Vector3d d = mesh.vertices[v] - centre;
      points.emplace_back(d.dot(x), d.dot(y));
    }
    std::vector<int> indices(k);
    std::iota(indices.begin(), indices.end(), 0);
    const double area = internal::LoopArea(points, indices);
    const std::vector<Vector3i> triangles = internal::TriangulateLoops(points, {indices});
    // The triangles cover the loop once, none of them facing backwards (AreasOf).
    const double covered = internal::AreasOf(points, triangles).covered;
    constexpr double kAreaTolerance = 1e-9;  // relative: rounding of the projected points
    if (area > 0 && static_cast<int>(triangles.size()) == k - 2 &&
        std::abs(covered - area) <= kAreaTolerance * area) {
      for (const Vector3i& t : triangles) mesh.triangles.emplace_back(loop[t[0]], loop[t[1]], loop[t[2]]);
      added += triangles.size();
      return true;
    }
  }
  // Not a simple polygon seen along its normal: a fan around its centre.
  const int c = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(centre);
  for (int i = 0; i < k; ++i) mesh.triangles.emplace_back(loop[i], loop[(i + 1) % k], c);
  added += k;
  return true;
}

void FillHoles(TriangleMesh& mesh, const MeshRepairOptions& options, MeshRepairReport& report) {
  std::unordered_map<std::uint64_t, int> directed;
  for (const Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[DirectedEdgeKey(t[k], t[(k + 1) % 3])];
  }
  // Open edges a -> b (no b -> a), in triangle order; outgoing open edges of each vertex.
  std::vector<std::pair<int, int>> open;
  std::map<int, std::vector<int>> outgoing;  // vertex -> indices into open
  for (const Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (directed.count(DirectedEdgeKey(b, a))) continue;
      outgoing[a].push_back(static_cast<int>(open.size()));
      open.emplace_back(a, b);
    }
  }
  std::vector<char> used(open.size(), 0);
  std::vector<std::vector<int>> loops;
  for (std::size_t start = 0; start < open.size(); ++start) {
    if (used[start]) continue;
    std::vector<int> loop;
    std::vector<int> edges = {static_cast<int>(start)};
    used[start] = 1;
    loop.push_back(open[start].first);
    int at = open[start].second;
    bool closed = false;
    while (true) {
      if (at == open[start].first) {
        closed = true;
        break;
      }
      int next = -1;
      for (int e : outgoing[at]) {
        if (!used[e]) {
          next = e;
          break;
        }
      }
      if (next < 0) break;
      used[next] = 1;
      edges.push_back(next);
      loop.push_back(at);
      at = open[next].second;
    }
    RefusedHole hole;
    hole.edges = static_cast<int>(edges.size());
    for (int e : edges) {
      hole.perimeter_m += (mesh.vertices[open[e].second] - mesh.vertices[open[e].first]).norm();
      hole.centre_m += mesh.vertices[open[e].first];
    }
    hole.centre_m /= static_cast<double>(edges.size());
    hole.closed_loop = closed;
    if (!closed || hole.edges > options.max_hole_edges) {
      report.refused_holes.push_back(hole);
      continue;
    }
    loops.push_back(std::move(loop));
  }
  for (std::vector<int>& loop : loops) {
    if (FillLoop(mesh, std::move(loop), report.fill_triangles_added)) ++report.holes_filled;
  }
}

std::string Mm(double metres) { return Significant(1e3 * metres, 4) + " mm"; }

}  // namespace

bool MeshRepairReport::changed() const {
  return vertices_welded + degenerate_triangles_dropped + duplicate_triangles_dropped +
             non_manifold_edges_split + triangles_flipped + t_junction_triangles_split +
             holes_filled >
         0;
}

MeshRepair RepairMesh(const TriangleMesh& input, const MeshRepairOptions& options) {
  Validate(input, options);
  MeshRepair result;
  TriangleMesh mesh = input;
  MeshRepairReport& report = result.report;
  if (options.weld) report.vertices_welded = Weld(mesh, options.weld_tolerance_m);
  if (options.drop_degenerate) DropDegenerate(mesh, report);
  if (options.split_non_manifold) SplitNonManifold(mesh, report);
  // T-junctions first: their open edges would cut the surface into pieces oriented apart.
  if (options.split_t_junctions) {
    TJunctionRepair split = SplitTJunctions(std::move(mesh), options.weld_tolerance_m);
    mesh = std::move(split.mesh);
    report.t_junction_triangles_split = split.split_triangles;
  }
  if (options.orient) report.triangles_flipped = Orient(mesh);
  if (options.fill_holes) FillHoles(mesh, options, report);
  result.mesh = CompactMesh(mesh.vertices, std::move(mesh.triangles));
  return result;
}

std::vector<std::string> DescribeRepair(const MeshRepairReport& report,
                                        const MeshRepairOptions& options, const std::string& name) {
  std::vector<std::string> lines;
  auto line = [&](std::size_t count, const std::string& what) {
    if (count > 0) lines.push_back(name + ": " + what);
  };
  const std::string n = std::to_string(report.vertices_welded);
  line(report.vertices_welded, "welded " + n + " vertices within " + Mm(options.weld_tolerance_m));
  line(report.degenerate_triangles_dropped, "dropped " + std::to_string(report.degenerate_triangles_dropped) +
                                                " degenerate triangles (two corners at one vertex)");
  line(report.duplicate_triangles_dropped,
       "dropped " + std::to_string(report.duplicate_triangles_dropped) + " duplicate triangles");
  line(report.non_manifold_edges_split,
       "split " + std::to_string(report.non_manifold_edges_split) +
           " edges shared by more than two triangles (" +
           std::to_string(report.vertices_added_by_split) + " vertices added)");
  line(report.triangles_flipped, "flipped " + std::to_string(report.triangles_flipped) +
                                     " triangles to orient the surface outward");
  line(report.t_junction_triangles_split, "split " + std::to_string(report.t_junction_triangles_split) +
                                              " triangles at T-junctions");
  line(report.holes_filled, "filled " + std::to_string(report.holes_filled) + " holes with " +
                                std::to_string(report.fill_triangles_added) + " triangles");
  for (const RefusedHole& hole : report.refused_holes) {
    // The centre in millimetres to the micrometre.
    auto mm = [](double metres) { return Trimmed(std::round(1e6 * metres) / 1e3 + 0.0, 3); };
    const Vector3d& c = hole.centre_m;
    const std::string where = "(" + mm(c.x()) + ", " + mm(c.y()) + ", " + mm(c.z()) + ") mm";
    lines.push_back(name + ": " +
                    (hole.closed_loop
                         ? "did not fill a hole of " + std::to_string(hole.edges) + " edges (perimeter " +
                               Mm(hole.perimeter_m) + ") around " + where + ": more than " +
                               std::to_string(options.max_hole_edges) + " edges"
                         : "did not fill " + std::to_string(hole.edges) +
                               " open edges that form no loop, around " + where));
  }
  return lines;
}

}  // namespace asmv::parts
