#include "parts/convex_hull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace asmv::parts {
namespace {

using Eigen::Vector3d;

struct Face {
  std::array<int, 3> v;   // input point indices, counter-clockwise seen from outside
  std::array<int, 3> nb;  // nb[i]: face across edge v[i] -> v[(i + 1) % 3]
  Vector3d normal;
  double offset = 0.0;       // plane: normal . x = offset
  std::vector<int> outside;  // points farther than the tolerance above this face
  bool alive = true;
  int visit = -1;  // iteration at which it was found visible
};

// The corners of the first simplex of a hull of `points` at tolerance `eps`, none when the
// points span no volume: the two farthest apart of the extreme points along the axes (the
// first extreme point along a direction, lowest index among ties), the point farthest from
// their line and the point farthest from the plane of the three, each farther than `eps`.
std::optional<std::array<int, 4>> SimplexCorners(const std::vector<Vector3d>& p, double eps) {
  const int n = static_cast<int>(p.size());
  if (n < 4) return std::nullopt;
  std::array<int, 6> extreme{0, 0, 0, 0, 0, 0};
  for (int i = 1; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (p[i][k] < p[extreme[2 * k]][k]) extreme[2 * k] = i;
      if (p[i][k] > p[extreme[2 * k + 1]][k]) extreme[2 * k + 1] = i;
    }
  }
  int a = extreme[0], b = extreme[1];
  double best = -1.0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      const double d = (p[extreme[i]] - p[extreme[j]]).squaredNorm();
      if (d > best) best = d, a = extreme[i], b = extreme[j];
    }
  }
  if (std::sqrt(best) <= eps) return std::nullopt;
  const Vector3d ab = (p[b] - p[a]).normalized();
  int c = -1;
  best = eps;
  for (int i = 0; i < n; ++i) {
    const Vector3d ap = p[i] - p[a];
    const double d = (ap - ab * ab.dot(ap)).norm();
    if (d > best) best = d, c = i;
  }
  if (c < 0) return std::nullopt;
  const Vector3d normal = (p[b] - p[a]).cross(p[c] - p[a]).normalized();
  int d = -1;
  best = eps;
  for (int i = 0; i < n; ++i) {
    const double dist = std::abs(normal.dot(p[i] - p[a]));
    if (dist > best) best = dist, d = i;
  }
  if (d < 0) return std::nullopt;
  return std::array<int, 4>{a, b, c, d};
}

class Quickhull {
 public:
  Quickhull(const std::vector<Vector3d>& points, double tolerance) : p_(points), eps_(tolerance) {}

  ConvexHull Run() {
    if (!BuildSimplex()) return {};
    std::vector<int> stack;
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f) stack.push_back(f);
    int iteration = 0;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      if (!faces_[f].alive || faces_[f].outside.empty()) continue;
      AddPoint(f, iteration++, stack);
      if (faces_[f].alive && !faces_[f].outside.empty()) stack.push_back(f);
    }
    return Collect();
  }

 private:
  double Distance(const Face& f, int i) const { return f.normal.dot(p_[i]) - f.offset; }

  int NewFace(int a, int b, int c) {
    Face f;
    f.v = {a, b, c};
    f.nb = {-1, -1, -1};
    const Vector3d n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    const double len = n.norm();
    f.normal = len > 0.0 ? Vector3d(n / len) : Vector3d::Zero();
    f.offset = f.normal.dot(p_[a]);
    faces_.push_back(std::move(f));
    return static_cast<int>(faces_.size()) - 1;
  }

  bool BuildSimplex() {
    const std::optional<std::array<int, 4>> corners = SimplexCorners(p_, eps_);
    if (!corners) return false;
    const int n = static_cast<int>(p_.size());
    auto [a, b, c, d] = *corners;
    const Vector3d normal = (p_[b] - p_[a]).cross(p_[c] - p_[a]).normalized();
    // Orient so that d lies below face (a, b, c).
    if (normal.dot(p_[d] - p_[a]) > 0.0) std::swap(b, c);
    const int f0 = NewFace(a, b, c);
    const int f1 = NewFace(a, d, b);
    const int f2 = NewFace(b, d, c);
    const int f3 = NewFace(c, d, a);
    // Neighbours across each edge (v[i] -> v[i+1]).
    faces_[f0].nb = {f1, f2, f3};  // ab, bc, ca
    faces_[f1].nb = {f3, f2, f0};  // ad, db, ba
    faces_[f2].nb = {f1, f3, f0};  // bd, dc, cb
    faces_[f3].nb = {f2, f1, f0};  // cd, da, ac
    for (int i = 0; i < n; ++i) {
      if (i == a || i == b || i == c || i == d) continue;
      for (int f = f0; f <= f3; ++f) {
        if (Distance(faces_[f], i) > eps_) {
          faces_[f].outside.push_back(i);
          break;
        }
      }
    }
    return true;
  }

  void AddPoint(int start, int iteration, std::vector<int>& stack) {
    Face& sf = faces_[start];
    int eye = sf.outside.front();
    double best = Distance(sf, eye);
    for (int i : sf.outside) {
      const double d = Distance(sf, i);
      if (d > best) best = d, eye = i;
    }
    // Visible faces: connected region around `start` seeing the eye, including faces
    // whose plane passes within the tolerance of it. Leaving such a coplanar face out
    // would join the eye to its edge by a new face lying in its plane but facing the
    // other way (an inverted face); taking it in replaces it by a fan from the eye.
    std::vector<int> visible{start};
    faces_[start].visit = iteration;
    struct HorizonEdge {
      int a, b, outer;
    };
    std::vector<HorizonEdge> horizon;
    for (std::size_t k = 0; k < visible.size(); ++k) {
      const Face& f = faces_[visible[k]];
      for (int e = 0; e < 3; ++e) {
        const int g = f.nb[e];
        if (faces_[g].visit == iteration) continue;
        if (Distance(faces_[g], eye) >= -eps_) {
          faces_[g].visit = iteration;
          visible.push_back(g);
        }
      }
    }
    for (int fi : visible) {
      const Face& f = faces_[fi];
      for (int e = 0; e < 3; ++e) {
        const int g = f.nb[e];
        if (faces_[g].visit != iteration) horizon.push_back({f.v[e], f.v[(e + 1) % 3], g});
      }
    }
    // The horizon must be one simple loop; with near-degenerate input it can fail to be.
    // The eye is then dropped: it lies within a few tolerances of the hull.
    std::vector<int> starts;
    for (const HorizonEdge& h : horizon) starts.push_back(h.a);
    std::sort(starts.begin(), starts.end());
    if (std::adjacent_find(starts.begin(), starts.end()) != starts.end()) {
      std::vector<int>& out = faces_[start].outside;
      out.erase(std::find(out.begin(), out.end(), eye));
      for (int fi : visible) faces_[fi].visit = -1;
      return;
    }
    std::vector<int> created;
    for (const HorizonEdge& h : horizon) {
      const int nf = NewFace(h.a, h.b, eye);
      faces_[nf].nb[0] = h.outer;
      Face& outer = faces_[h.outer];
      for (int e = 0; e < 3; ++e) {
        if (outer.v[e] == h.b && outer.v[(e + 1) % 3] == h.a) outer.nb[e] = nf;
      }
      created.push_back(nf);
    }
    for (std::size_t i = 0; i < horizon.size(); ++i) {
      for (std::size_t j = 0; j < horizon.size(); ++j) {
        if (horizon[j].a == horizon[i].b) faces_[created[i]].nb[1] = created[j];
        if (horizon[j].b == horizon[i].a) faces_[created[i]].nb[2] = created[j];
      }
    }
    std::vector<int> orphans;
    for (int fi : visible) {
      Face& f = faces_[fi];
      f.alive = false;
      for (int i : f.outside) {
        if (i != eye) orphans.push_back(i);
      }
      f.outside.clear();
      f.outside.shrink_to_fit();
    }
    std::sort(orphans.begin(), orphans.end());
    for (int i : orphans) {
      for (int nf : created) {
        if (Distance(faces_[nf], i) > eps_) {
          faces_[nf].outside.push_back(i);
          break;
        }
      }
    }
    for (int nf : created) stack.push_back(nf);
  }

  ConvexHull Collect() const {
    std::vector<int> used;
    for (const Face& f : faces_) {
      if (f.alive) used.insert(used.end(), f.v.begin(), f.v.end());
    }
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::vector<int> remap(p_.size(), -1);
    ConvexHull hull;
    for (int i : used) {
      remap[i] = static_cast<int>(hull.vertices.size());
      hull.vertices.push_back(p_[i]);
    }
    for (const Face& f : faces_) {
      if (f.alive) hull.triangles.emplace_back(remap[f.v[0]], remap[f.v[1]], remap[f.v[2]]);
    }
    return hull;
  }

  const std::vector<Vector3d>& p_;
  const double eps_;
  std::vector<Face> faces_;
};

// Near-degenerate sets (many nearly coplanar points) can, at some tolerances, fold a face
// over points of the set; such a hull is rebuilt at twice the tolerance, kAttempts - 1
// times at most. After the last attempt the hull is returned as it is: its vertices are points of the
// set, and a face may still lie over another of its vertices by more than kAbove times that
// tolerance.
constexpr int kAttempts = 4;
constexpr double kAbove = 4.0;  // tolerances above a face that make a hull invalid

double DefaultTolerance(const std::vector<Vector3d>& points) {
  Vector3d lo = points.front(), hi = points.front();
  for (const Vector3d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return std::max(1e-8 * (hi - lo).norm(), 1e-15);
}

}  // namespace

ConvexHull ComputeConvexHull(const std::vector<Eigen::Vector3d>& points, double tolerance_m) {
  if (points.empty()) return {};
  double tolerance = tolerance_m > 0.0 ? tolerance_m : DefaultTolerance(points);
  ConvexHull hull;
  for (int attempt = 0; attempt < kAttempts; ++attempt, tolerance *= 2.0) {
    hull = Quickhull(points, tolerance).Run();
    bool valid = true;
    for (const Eigen::Vector3i& t : hull.triangles) {
      const Vector3d& a = hull.vertices[t[0]];
      const Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
      const double len = n.norm();
      if (!(len > 0.0)) continue;
      for (const Vector3d& p : hull.vertices) {
        if (n.dot(p - a) > kAbove * tolerance * len) {
          valid = false;
          break;
        }
      }
      if (!valid) break;
    }
    if (valid) break;
  }
  return hull;
}

bool SpansVolume(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return false;
  // A simplex found at the last attempt's tolerance is found at every smaller one (its
  // corners do not depend on the tolerance, only the tests), so every attempt starts a hull.
  // A started hull comes out empty only when a point lies within the tolerance of every
  // face's plane (all faces see it and leave no horizon). The faces' areas times a point's
  // distances to their planes add up to -3 V, so that needs V / S at most the tolerance over
  // 3, which a hull containing a simplex of inradius (3 V / S of the simplex) above the
  // tolerance does not have.
  const double last = DefaultTolerance(points) * std::ldexp(1.0, kAttempts - 1);
  if (const std::optional<std::array<int, 4>> corners = SimplexCorners(points, last)) {
    const auto& [a, b, c, d] = *corners;
    const Vector3d &pa = points[a], &pb = points[b], &pc = points[c], &pd = points[d];
    const double six_volume = std::abs((pb - pa).dot((pc - pa).cross(pd - pa)));
    const double twice_area = (pb - pa).cross(pc - pa).norm() + (pb - pa).cross(pd - pa).norm() +
                              (pc - pa).cross(pd - pa).norm() + (pc - pb).cross(pd - pb).norm();
    if (six_volume > last * twice_area) return true;  // inradius 3 V / S = 6 V / 2 S
  }
  return !ComputeConvexHull(points).vertices.empty();
}

double ConvexHullVolume(const ConvexHull& hull) {
  if (hull.triangles.empty()) return 0.0;
  const Vector3d& o = hull.vertices.front();
  double six_volume = 0.0;
  for (const Eigen::Vector3i& t : hull.triangles) {
    six_volume +=
        (hull.vertices[t[0]] - o).dot((hull.vertices[t[1]] - o).cross(hull.vertices[t[2]] - o));
  }
  return six_volume / 6.0;
}

}  // namespace asmv::parts
