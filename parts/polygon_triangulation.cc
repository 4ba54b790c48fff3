#include "parts/polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace asmv::parts::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3i;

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

bool PointInLoop(const std::vector<Vector2d>& p, const std::vector<int>& loop, const Vector2d& q) {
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
}  // namespace

double LoopArea(const std::vector<Vector2d>& points, const std::vector<int>& loop) {
  return SignedArea(points, loop);
}

TriangleAreas AreasOf(const std::vector<Vector2d>& points, const std::vector<Vector3i>& triangles) {
  TriangleAreas areas;
  for (const Vector3i& t : triangles) {
    const Vector2d e1 = points[t[1]] - points[t[0]], e2 = points[t[2]] - points[t[0]];
    const double area = 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
    areas.covered += std::abs(area);
    areas.signed_sum += area;
  }
  return areas;
}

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
}  // namespace asmv::parts::internal
