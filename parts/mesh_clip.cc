#include "parts/mesh_clip.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>

namespace asmv::parts::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3i;

std::uint64_t EdgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

double Cross(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

double SignedArea(const std::vector<Vector2d>& p, const std::vector<int>& loop) {
  double twice = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vector2d& a = p[loop[i]];
    const Vector2d& b = p[loop[(i + 1) % loop.size()]];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

bool PointInLoop(const std::vector<Vector2d>& p, const std::vector<int>& loop,
                 const Vector2d& q) {
  bool inside = false;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Vector2d& a = p[loop[i]];
    const Vector2d& b = p[loop[j]];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

// Inside or on the boundary of the counter-clockwise triangle (a, b, c).
bool InTriangle(const Vector2d& q, const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  return Cross(a, b, q) >= 0.0 && Cross(b, c, q) >= 0.0 && Cross(c, a, q) >= 0.0;
}

// Joins `hole` (clockwise) into `poly` (counter-clockwise) by a bridge from the hole's
// rightmost vertex to a vertex of `poly` it can see (ray to +x, then the reflex vertex
// inside the search triangle closest in angle to the ray).
void BridgeHole(const std::vector<Vector2d>& p, const std::vector<int>& hole,
                std::vector<int>& poly) {
  std::size_t mi = 0;
  for (std::size_t i = 1; i < hole.size(); ++i) {
    const Vector2d& a = p[hole[i]];
    const Vector2d& m = p[hole[mi]];
    if (a.x() > m.x() || (a.x() == m.x() && a.y() < m.y())) mi = i;
  }
  const Vector2d m = p[hole[mi]];
  double best_x = std::numeric_limits<double>::infinity();
  std::size_t best_edge = poly.size();
  Vector2d hit = m;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vector2d& a = p[poly[i]];
    const Vector2d& b = p[poly[(i + 1) % poly.size()]];
    if (!(a.y() <= m.y() && m.y() <= b.y() && a.y() < b.y())) continue;
    const double x = a.x() + (m.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    if (x < m.x() || x >= best_x) continue;
    best_x = x;
    best_edge = i;
    hit = Vector2d(x, m.y());
  }
  if (best_edge == poly.size()) return;  // no visible edge: leave the hole out
  std::size_t pi = best_edge;
  {
    const std::size_t pj = (best_edge + 1) % poly.size();
    if (p[poly[pj]].x() > p[poly[pi]].x()) pi = pj;
  }
  const Vector2d ray_end = p[poly[pi]];
  if (ray_end != hit) {
    // Any reflex vertex inside triangle (m, hit, ray_end) blocks the view; take the one
    // with the smallest angle to the ray.
    Vector2d a = m, b = hit, c = ray_end;
    if (Cross(a, b, c) < 0.0) std::swap(b, c);
    double best_cos = -2.0, best_dist = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vector2d& q = p[poly[i]];
      const Vector2d& qp = p[poly[(i + poly.size() - 1) % poly.size()]];
      const Vector2d& qn = p[poly[(i + 1) % poly.size()]];
      if (Cross(qp, q, qn) > 0.0 || q == ray_end || !InTriangle(q, a, b, c)) continue;
      const Vector2d d = q - m;
      const double len = d.norm();
      if (len == 0.0) continue;
      const double cos = d.x() / len;
      if (cos > best_cos || (cos == best_cos && len < best_dist)) {
        best_cos = cos, best_dist = len, pi = i;
      }
    }
  }
  std::vector<int> merged(poly.begin(), poly.begin() + static_cast<std::ptrdiff_t>(pi) + 1);
  for (std::size_t k = 0; k <= hole.size(); ++k) merged.push_back(hole[(mi + k) % hole.size()]);
  merged.push_back(poly[pi]);
  merged.insert(merged.end(), poly.begin() + static_cast<std::ptrdiff_t>(pi) + 1, poly.end());
  poly = std::move(merged);
}

// Ear clipping of a (weakly) simple counter-clockwise polygon given as indices.
void EarClip(const std::vector<Vector2d>& p, const std::vector<int>& poly,
             std::vector<Vector3i>& out) {
  const int n = static_cast<int>(poly.size());
  if (n < 3) return;
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) prev[i] = (i + n - 1) % n, next[i] = (i + 1) % n;
  std::vector<char> removed(n, 0), convex(n, 0);
  auto pt = [&](int i) -> const Vector2d& { return p[poly[i]]; };
  auto update = [&](int i) { convex[i] = Cross(pt(prev[i]), pt(i), pt(next[i])) > 0.0; };
  for (int i = 0; i < n; ++i) update(i);
  std::vector<int> blockers;  // vertices that were not convex when last listed
  for (int i = 0; i < n; ++i) {
    if (!convex[i]) blockers.push_back(i);
  }
  auto is_ear = [&](int i) {
    if (!convex[i]) return false;
    const Vector2d& a = pt(prev[i]);
    const Vector2d& b = pt(i);
    const Vector2d& c = pt(next[i]);
    for (int j : blockers) {
      if (removed[j] || convex[j] || j == i || j == prev[i] || j == next[i]) continue;
      const Vector2d& q = pt(j);
      if (q == a || q == b || q == c) continue;
      if (InTriangle(q, a, b, c)) return false;
    }
    return true;
  };
  int remaining = n, i = 0, misses = 0;
  while (remaining > 3) {
    if (is_ear(i) || misses >= remaining) {
      if (misses >= remaining) {
        // No clean ear (near-degenerate input): clip the most convex corner.
        int best = i;
        double best_cross = -std::numeric_limits<double>::infinity();
        int k = i;
        for (int c = 0; c < remaining; ++c, k = next[k]) {
          const double cr = Cross(pt(prev[k]), pt(k), pt(next[k]));
          if (cr > best_cross) best_cross = cr, best = k;
        }
        i = best;
      }
      out.emplace_back(poly[prev[i]], poly[i], poly[next[i]]);
      removed[i] = 1;
      next[prev[i]] = next[i];
      prev[next[i]] = prev[i];
      update(prev[i]);
      update(next[i]);
      --remaining;
      misses = 0;
      i = prev[i];
      if (blockers.size() > 64 && 4 * remaining < static_cast<int>(blockers.size())) {
        std::vector<int> kept;
        for (int j : blockers) {
          if (!removed[j] && !convex[j]) kept.push_back(j);
        }
        blockers = std::move(kept);
      }
    } else {
      i = next[i];
      ++misses;
    }
  }
  out.emplace_back(poly[prev[i]], poly[i], poly[next[i]]);
}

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

// Closes the open boundary (which lies in the plane) of a side with a cap whose outward
// normal is `cap_normal`, then keeps only the vertices the side uses.
TriangleMesh AssembleSide(const std::vector<Vector3d>& pool, const std::vector<char>& on_plane,
                          std::vector<Vector3i> triangles, const Vector3d& cap_normal) {
  TriangleMesh side;
  if (triangles.empty()) return side;
  std::unordered_map<std::uint64_t, int> count;
  for (const Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (on_plane[a] && on_plane[b]) ++count[EdgeKey(a, b)];
    }
  }
  std::unordered_map<std::uint64_t, int> emitted;
  std::vector<std::pair<int, int>> cap_edges;  // reversed boundary edges
  for (const Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (!(on_plane[a] && on_plane[b])) continue;
      auto reverse = count.find(EdgeKey(b, a));
      const int excess = count[EdgeKey(a, b)] - (reverse == count.end() ? 0 : reverse->second);
      int& done = emitted[EdgeKey(a, b)];
      if (done < excess) {
        ++done;
        cap_edges.emplace_back(b, a);
      }
    }
  }
  if (!cap_edges.empty()) {
    // Plane basis (u, v) with u x v = cap_normal, so counter-clockwise in 2D is
    // counter-clockwise seen from outside.
    const Vector3d helper = std::abs(cap_normal.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
    const Vector3d u = cap_normal.cross(helper).normalized();
    const Vector3d v = cap_normal.cross(u);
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
    for (const auto& [a, b] : cap_edges) {
      const int la = local_index(a);
      const int lb = local_index(b);
      local_edges.emplace_back(la, lb);
    }
    const std::vector<std::vector<int>> loops = TraceLoops(p2, local_edges);
    for (const Vector3i& t : TriangulateLoops(p2, loops)) {
      triangles.emplace_back(global[t[0]], global[t[1]], global[t[2]]);
    }
  }
  std::unordered_map<int, int> remap;
  for (Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      auto [it, inserted] = remap.emplace(t[k], static_cast<int>(side.vertices.size()));
      if (inserted) side.vertices.push_back(pool[t[k]]);
      t[k] = it->second;
    }
  }
  side.triangles = std::move(triangles);
  return side;
}

}  // namespace

std::vector<Vector3i> TriangulateLoops(const std::vector<Vector2d>& points,
                                       const std::vector<std::vector<int>>& loops) {
  std::vector<double> area(loops.size());
  std::vector<int> outers, holes;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    area[i] = SignedArea(points, loops[i]);
    if (area[i] > 0.0) outers.push_back(static_cast<int>(i));
    if (area[i] < 0.0) holes.push_back(static_cast<int>(i));
  }
  std::vector<std::vector<int>> holes_of(loops.size());
  for (int h : holes) {
    const std::vector<int>& hole = loops[h];
    const Vector2d probe = 0.5 * (points[hole[0]] + points[hole[1]]);
    int owner = -1;
    for (int o : outers) {
      if (PointInLoop(points, loops[o], probe) && (owner < 0 || area[o] < area[owner])) owner = o;
    }
    if (owner >= 0) holes_of[owner].push_back(h);
  }
  std::vector<Vector3i> triangles;
  for (int o : outers) {
    std::vector<int> poly = loops[o];
    std::vector<int>& hs = holes_of[o];
    auto max_x = [&](int h) {
      double x = -std::numeric_limits<double>::infinity();
      for (int i : loops[h]) x = std::max(x, points[i].x());
      return x;
    };
    std::stable_sort(hs.begin(), hs.end(), [&](int a, int b) { return max_x(a) > max_x(b); });
    for (int h : hs) BridgeHole(points, loops[h], poly);
    EarClip(points, poly, triangles);
  }
  return triangles;
}

ClipResult ClipMesh(const TriangleMesh& mesh, const Plane& plane, double on_plane_tolerance_m) {
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<double> s(n);
  std::vector<int> side(n);
  for (int i = 0; i < n; ++i) {
    s[i] = plane.normal.dot(mesh.vertices[i]) - plane.offset;
    side[i] = std::abs(s[i]) <= on_plane_tolerance_m ? 0 : (s[i] < 0.0 ? -1 : 1);
  }
  std::vector<Vector3d> pool = mesh.vertices;
  std::vector<char> on_plane(n);
  for (int i = 0; i < n; ++i) on_plane[i] = side[i] == 0;
  std::unordered_map<std::uint64_t, int> cuts;
  auto cut_point = [&](int a, int b) {
    if (a > b) std::swap(a, b);  // the same point whichever triangle asks first
    auto [it, inserted] = cuts.emplace(EdgeKey(a, b), static_cast<int>(pool.size()));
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
    if (lo == 0 && hi == 0) {
      // In the plane: it bounds the side its outward normal points away from.
      const Vector3d normal = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                  .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      (normal.dot(plane.normal) > 0.0 ? below : above).push_back(t);
      continue;
    }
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
    for (int k = 1; k + 1 < nb; ++k) below.emplace_back(poly_below[0], poly_below[k], poly_below[k + 1]);
    for (int k = 1; k + 1 < na; ++k) above.emplace_back(poly_above[0], poly_above[k], poly_above[k + 1]);
  }
  ClipResult result;
  result.below = AssembleSide(pool, on_plane, std::move(below), plane.normal);
  result.above = AssembleSide(pool, on_plane, std::move(above), -plane.normal);
  return result;
}

double MeshVolume(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0.0;
  const Vector3d& o = mesh.vertices.front();
  double six_volume = 0.0;
  for (const Vector3i& t : mesh.triangles) {
    six_volume += (mesh.vertices[t[0]] - o)
                      .dot((mesh.vertices[t[1]] - o).cross(mesh.vertices[t[2]] - o));
  }
  return six_volume / 6.0;
}

}  // namespace asmv::parts::internal
