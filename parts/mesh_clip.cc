#include "parts/mesh_clip.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "parts/mesh_internal.h"
#include "parts/polygon_triangulation.h"

namespace asmv::parts::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3i;

// Cyclic loops from directed edges; at a vertex with several unused outgoing edges
// (loops touching at a point) the loop turns the sharpest way that keeps its interior
// on the left, so loops come out weakly simple.
std::vector<std::vector<int>> TraceLoops(const std::vector<Vector2d>& p,
                                         const std::vector<std::pair<int, int>>& edges) {
  std::vector<int> order(edges.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return edges[a].first < edges[b].first; });
  std::vector<char> used(edges.size(), 0);
  auto outgoing = [&](int v) {
    auto lo = std::lower_bound(order.begin(), order.end(), v,
                               [&](int e, int value) { return edges[e].first < value; });
    std::vector<int> out;
    for (auto it = lo; it != order.end() && edges[*it].first == v; ++it) out.push_back(*it);
    return out;
  };
  std::vector<std::vector<int>> loops;
  for (std::size_t e0 = 0; e0 < edges.size(); ++e0) {
    if (used[e0]) continue;
    std::vector<int> loop{edges[e0].first};
    used[e0] = 1;
    int cur = static_cast<int>(e0);
    bool closed = false;
    while (true) {
      const int v = edges[cur].second;
      const Vector2d back = p[edges[cur].first] - p[v];
      int chosen = -1;
      double best_angle = std::numeric_limits<double>::infinity();
      std::vector<int> candidates = outgoing(v);
      for (int e : candidates) {
        if (used[e] && e != static_cast<int>(e0)) continue;
        const Vector2d d = p[edges[e].second] - p[v];
        // Clockwise angle from `back` to `d`, in (0, 2 pi].
        double angle = std::atan2(back.x() * d.y() - back.y() * d.x(), back.dot(d));
        angle = angle >= 0.0 ? 2.0 * M_PI - angle : -angle;
        if (angle == 0.0) angle = 2.0 * M_PI;
        if (angle < best_angle) best_angle = angle, chosen = e;
      }
      if (chosen < 0) break;  // broken loop (should not happen for a closed input)
      if (chosen == static_cast<int>(e0)) {
        closed = true;
        break;
      }
      used[chosen] = 1;
      loop.push_back(edges[chosen].first);
      cur = chosen;
    }
    if (closed && loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

// Triangles (indices into `pool`) filling the planar region bounded by the directed
// `boundary` edges, which run counter-clockwise seen from the side `normal` points to.
std::vector<Vector3i> TriangulatePlanar(const std::vector<Vector3d>& pool,
                                        const std::vector<std::pair<int, int>>& boundary,
                                        const Vector3d& normal) {
  // Plane basis (u, v) with u x v = normal, so counter-clockwise in 2D is
  // counter-clockwise seen from that side.
  const Vector3d helper = std::abs(normal.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d u = normal.cross(helper).normalized();
  const Vector3d v = normal.cross(u);
  std::unordered_map<int, int> local;
  std::vector<int> global;
  std::vector<Vector2d> p2;
  auto local_index = [&](int g) {
    auto [it, inserted] = local.emplace(g, static_cast<int>(global.size()));
    if (inserted) {
      global.push_back(g);
      p2.emplace_back(u.dot(pool[g]), v.dot(pool[g]));
    }
    return it->second;
  };
  std::vector<std::pair<int, int>> local_edges;
  for (const auto& [a, b] : boundary) {
    const int la = local_index(a);
    const int lb = local_index(b);
    local_edges.emplace_back(la, lb);
  }
  // Loops the triangulator cannot place (a loop of no area: the cross-section of a fin
  // or of two faces back to back) are left out, so the side stays open and the
  // decomposition takes another plane: covering them (e.g. by a fan) folds the cap over
  // itself, which keeps the side closed but not a solid.
  const std::vector<Vector3i> local_triangles = TriangulateLoops(p2, TraceLoops(p2, local_edges));
  // A cap folded over itself (AreasOf) is closed but not a solid, and the piece it bounds
  // looks concave however it is cut: it is left out as a whole (the caller sees the side
  // open). (Testing each triangle's own sign instead refuses so many more caps that the
  // repaired IndustReal gears no longer meet their threshold.)
  const TriangleAreas areas = AreasOf(p2, local_triangles);
  constexpr double kBackwardsShare = 1e-9;  // rounding of the 2D areas, well above it a fold
  if (areas.covered - areas.signed_sum > kBackwardsShare * areas.covered) return {};
  std::vector<Vector3i> triangles;
  for (const Vector3i& t : local_triangles) {
    triangles.emplace_back(global[t[0]], global[t[1]], global[t[2]]);
  }
  return triangles;
}

// Closes the open boundary (which lies in the plane) of a side with a cap whose outward
// normal is `cap_normal`, then keeps only the vertices the side uses.
TriangleMesh AssembleSide(const std::vector<Vector3d>& pool, const std::vector<char>& on_plane,
                          std::vector<Vector3i> triangles, const Vector3d& cap_normal) {
  if (triangles.empty()) return {};
  std::unordered_map<std::uint64_t, int> count;
  for (const Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (on_plane[a] && on_plane[b]) ++count[DirectedEdgeKey(a, b)];
    }
  }
  std::unordered_map<std::uint64_t, int> emitted;
  std::vector<std::pair<int, int>> cap_edges;  // reversed boundary edges
  for (const Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (!(on_plane[a] && on_plane[b])) continue;
      auto reverse = count.find(DirectedEdgeKey(b, a));
      const int excess =
          count[DirectedEdgeKey(a, b)] - (reverse == count.end() ? 0 : reverse->second);
      int& done = emitted[DirectedEdgeKey(a, b)];
      if (done < excess) {
        ++done;
        cap_edges.emplace_back(b, a);
      }
    }
  }
  if (!cap_edges.empty()) {
    for (const Vector3i& t : TriangulatePlanar(pool, cap_edges, cap_normal)) triangles.push_back(t);
  }
  return CompactMesh(pool, std::move(triangles));
}

// Collapses the short edges of the cross-section (between vertices on the plane and cut
// points of one triangle), and drops the triangles this collapses, so that neither side
// has two vertices at one place (which would leave the cap's loops touching themselves
// through zero-length edges). An edge is short when it is at most `weld_m` long, or when
// it joins a vertex v on the plane to the cut point of the opposite edge a-b of a sliver
// triangle (v within `on_plane_m` of the segment a-b), whose cut point lies at v however
// steeply the edge crosses the plane. Only points joined by an edge are joined, so two
// parts of the surface that merely come close stay apart. Each set of joined points is
// represented by its smallest index (vertices of the mesh before cut points).
void WeldCrossSection(const TriangleMesh& mesh, const std::vector<int>& side,
                      const std::unordered_map<std::uint64_t, int>& cuts, double on_plane_m,
                      double weld_m, const std::vector<Vector3d>& pool,
                      std::vector<Vector3i>& below, std::vector<Vector3i>& above) {
  DisjointSets sets(pool.size());
  bool joined = false;
  for (const Vector3i& t : mesh.triangles) {
    int points[3], count = 0, apex = -1, on_plane = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (side[a] == 0) points[count++] = a, apex = k, ++on_plane;
      if (side[a] * side[b] < 0) {
        points[count++] = cuts.at(DirectedEdgeKey(std::min(a, b), std::max(a, b)));
      }
    }
    if (count != 2) continue;  // no cross-section segment, or a triangle in the plane
    bool short_edge = (pool[points[0]] - pool[points[1]]).norm() <= weld_m;
    if (!short_edge && on_plane == 1) {
      // One vertex on the plane, the opposite edge cut: a sliver when its height is tiny.
      const Vector3d& v = mesh.vertices[t[apex]];
      const Vector3d& a = mesh.vertices[t[(apex + 1) % 3]];
      const Vector3d ab = mesh.vertices[t[(apex + 2) % 3]] - a;
      const double length2 = ab.squaredNorm();
      if (length2 > 0.0) {
        const Vector3d av = v - a;
        const double height2 = av.squaredNorm() - std::pow(av.dot(ab), 2) / length2;
        short_edge = height2 <= on_plane_m * on_plane_m;
      }
    }
    if (short_edge) {
      sets.Join(points[0], points[1]);
      joined = true;
    }
  }
  if (!joined) return;
  for (std::vector<Vector3i>* triangles : {&below, &above}) {
    std::vector<Vector3i> kept;
    kept.reserve(triangles->size());
    for (const Vector3i& t : *triangles) {
      const Vector3i w(static_cast<int>(sets.Find(t[0])), static_cast<int>(sets.Find(t[1])),
                       static_cast<int>(sets.Find(t[2])));
      if (w[0] != w[1] && w[1] != w[2] && w[2] != w[0]) kept.push_back(w);
    }
    *triangles = std::move(kept);
  }
}

}  // namespace

ClipResult ClipMesh(const TriangleMesh& mesh, const Plane& plane, double on_plane_tolerance_m,
                    double weld_m) {
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<double> s(n);
  std::vector<int> side(n);
  for (int i = 0; i < n; ++i) {
    s[i] = plane.normal.dot(mesh.vertices[i]) - plane.offset;
    side[i] = std::abs(s[i]) <= on_plane_tolerance_m ? 0 : (s[i] < 0.0 ? -1 : 1);
  }
  // Vertices on the plane are moved onto it, so that both caps are flat and the sides'
  // volumes add up to that of the mesh so moved (ClipResult::volume_m3).
  std::vector<Vector3d> pool = mesh.vertices;
  std::vector<char> on_plane(n);
  for (int i = 0; i < n; ++i) {
    on_plane[i] = side[i] == 0;
    if (on_plane[i]) pool[i] -= s[i] * plane.normal;
  }
  std::unordered_map<std::uint64_t, int> cuts;
  auto cut_point = [&](int a, int b) {
    if (a > b) std::swap(a, b);  // the same point whichever triangle asks first
    auto [it, inserted] = cuts.emplace(DirectedEdgeKey(a, b), static_cast<int>(pool.size()));
    if (inserted) {
      const double t = s[a] / (s[a] - s[b]);
      pool.push_back(mesh.vertices[a] + t * (mesh.vertices[b] - mesh.vertices[a]));
      on_plane.push_back(1);
    }
    return it->second;
  };
  std::vector<Vector3i> below, above;
  for (const Vector3i& t : mesh.triangles) {
    const int s0 = side[t[0]], s1 = side[t[1]], s2 = side[t[2]];
    const int lo = std::min({s0, s1, s2}), hi = std::max({s0, s1, s2});
    // A triangle in the plane is left out: each side's cap covers the cross-section its
    // other triangles bound, including the faces in the plane that bounded it (slivers in
    // the plane, whose normal says nothing reliable, and faces that earlier caps left
    // back to back never reach a side).
    if (lo == 0 && hi == 0) continue;
    if (lo >= 0) {
      above.push_back(t);
      continue;
    }
    if (hi <= 0) {
      below.push_back(t);
      continue;
    }
    int poly_below[4], poly_above[4], nb = 0, na = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (side[a] <= 0) poly_below[nb++] = a;
      if (side[a] >= 0) poly_above[na++] = a;
      if (side[a] * side[b] < 0) {
        const int x = cut_point(a, b);
        poly_below[nb++] = x;
        poly_above[na++] = x;
      }
    }
    for (int k = 1; k + 1 < nb; ++k)
      below.emplace_back(poly_below[0], poly_below[k], poly_below[k + 1]);
    for (int k = 1; k + 1 < na; ++k)
      above.emplace_back(poly_above[0], poly_above[k], poly_above[k + 1]);
  }
  WeldCrossSection(mesh, side, cuts, on_plane_tolerance_m, weld_m, pool, below, above);
  ClipResult result;
  double six_volume = 0.0;
  for (const Vector3i& t : mesh.triangles) {
    six_volume += pool[t[0]].dot(pool[t[1]].cross(pool[t[2]]));
  }
  result.volume_m3 = six_volume / 6.0;
  result.below = AssembleSide(pool, on_plane, std::move(below), plane.normal);
  result.above = AssembleSide(pool, on_plane, std::move(above), -plane.normal);
  return result;
}

int MergeCoplanarFaces(TriangleMesh& mesh, double tolerance_m) {
  const int nt = static_cast<int>(mesh.triangles.size());
  const int nv = static_cast<int>(mesh.vertices.size());
  std::unordered_map<std::uint64_t, int> triangle_of_edge;
  for (int i = 0; i < nt; ++i) {
    const Vector3i& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) triangle_of_edge[DirectedEdgeKey(t[k], t[(k + 1) % 3])] = i;
  }
  auto across = [&](int a, int b) {  // the triangle on the other side of edge a -> b
    auto it = triangle_of_edge.find(DirectedEdgeKey(b, a));
    return it == triangle_of_edge.end() ? -1 : it->second;
  };
  // Regions: triangles joined across edges while all their corners lie within the
  // tolerance of the first triangle's plane and they face the same way.
  std::vector<int> region(nt, -1);
  std::vector<Vector3d> region_normal;
  for (int seed = 0; seed < nt; ++seed) {
    if (region[seed] >= 0) continue;
    const Vector3i& t0 = mesh.triangles[seed];
    const Vector3d n0 = (mesh.vertices[t0[1]] - mesh.vertices[t0[0]])
                            .cross(mesh.vertices[t0[2]] - mesh.vertices[t0[0]]);
    const int id = static_cast<int>(region_normal.size());
    region_normal.push_back(n0.norm() > 0.0 ? Vector3d(n0.normalized()) : Vector3d::Zero());
    region[seed] = id;
    const Vector3d& n = region_normal.back();
    if (n == Vector3d::Zero()) continue;
    const double offset = n.dot(mesh.vertices[t0[0]]);
    std::vector<int> stack{seed};
    while (!stack.empty()) {
      const Vector3i t = mesh.triangles[stack.back()];
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int g = across(t[k], t[(k + 1) % 3]);
        if (g < 0 || region[g] >= 0) continue;
        const Vector3i& u = mesh.triangles[g];
        const Vector3d m = (mesh.vertices[u[1]] - mesh.vertices[u[0]])
                               .cross(mesh.vertices[u[2]] - mesh.vertices[u[0]]);
        bool flat = m.dot(n) > 0.0;
        for (int j = 0; flat && j < 3; ++j) {
          flat = std::abs(n.dot(mesh.vertices[u[j]]) - offset) <= tolerance_m;
        }
        if (!flat) continue;
        region[g] = id;
        stack.push_back(g);
      }
    }
  }
  // A vertex can go when every triangle around it is in one region (inside a flat
  // region), or in two regions whose common boundary runs straight through it.
  std::vector<std::vector<int>> regions_at(nv);
  std::vector<std::vector<int>> boundary_neighbours(nv);
  for (int i = 0; i < nt; ++i) {
    const Vector3i& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      std::vector<int>& r = regions_at[t[k]];
      if (std::find(r.begin(), r.end(), region[i]) == r.end()) r.push_back(region[i]);
      const int a = t[k], b = t[(k + 1) % 3];
      const int g = across(a, b);
      if (g < 0 || region[g] != region[i]) {
        boundary_neighbours[a].push_back(b);
        boundary_neighbours[b].push_back(a);
      }
    }
  }
  std::vector<char> removable(nv, 0);
  std::vector<char> region_changes(region_normal.size(), 0);
  for (int v = 0; v < nv; ++v) {
    const std::vector<int>& r = regions_at[v];
    bool remove = false;
    if (r.size() == 1) {
      remove = boundary_neighbours[v].empty();
    } else if (r.size() == 2) {
      std::vector<int> nb = boundary_neighbours[v];
      std::sort(nb.begin(), nb.end());
      nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
      if (nb.size() == 2 && boundary_neighbours[v].size() == 4) {
        const Vector3d& a = mesh.vertices[nb[0]];
        const Vector3d& b = mesh.vertices[nb[1]];
        const Vector3d& p = mesh.vertices[v];
        const Vector3d ab = b - a;
        const double s = (p - a).dot(ab) / ab.squaredNorm();
        remove = s > 0.0 && s < 1.0 && (a + s * ab - p).norm() <= tolerance_m;
      }
    }
    if (!remove || region_normal[r[0]] == Vector3d::Zero()) continue;
    if (r.size() == 2 && region_normal[r[1]] == Vector3d::Zero()) continue;
    removable[v] = 1;
    for (int id : r) region_changes[id] = 1;
  }
  // Each changed region: its boundary with the removable vertices skipped, triangulated
  // afresh.
  std::vector<std::vector<std::pair<int, int>>> boundary(region_normal.size());
  for (int i = 0; i < nt; ++i) {
    if (!region_changes[region[i]]) continue;
    const Vector3i& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const int g = across(a, b);
      if (g >= 0 && region[g] == region[i]) continue;
      if (removable[a]) continue;  // reached from the edge that ends at it
      int end = b;
      // Walk on along the straight boundary past removable vertices.
      int from = a;
      int guard = 0;
      while (removable[end] && guard++ < nv) {
        const std::vector<int>& nb = boundary_neighbours[end];
        int next = -1;
        for (int c : nb) {
          if (c != from) next = c;
        }
        from = end;
        end = next;
      }
      boundary[region[i]].emplace_back(a, end);
    }
  }
  std::vector<Vector3i> kept;
  int merged = 0;
  for (int i = 0; i < nt; ++i) {
    if (!region_changes[region[i]]) kept.push_back(mesh.triangles[i]);
  }
  for (std::size_t id = 0; id < region_normal.size(); ++id) {
    if (!region_changes[id]) continue;
    ++merged;
    for (const Vector3i& t : TriangulatePlanar(mesh.vertices, boundary[id], region_normal[id]))
      kept.push_back(t);
  }
  if (merged == 0) return 0;
  mesh = CompactMesh(mesh.vertices, std::move(kept));  // only the vertices still used
  return merged;
}

double MeshVolume(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0.0;
  const Vector3d& o = mesh.vertices.front();
  double six_volume = 0.0;
  for (const Vector3i& t : mesh.triangles) {
    six_volume +=
        (mesh.vertices[t[0]] - o).dot((mesh.vertices[t[1]] - o).cross(mesh.vertices[t[2]] - o));
  }
  return six_volume / 6.0;
}

}  // namespace asmv::parts::internal
