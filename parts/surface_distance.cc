#include "parts/surface_distance.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <initializer_list>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "parts/mesh_internal.h"

namespace asmv::parts::internal {

using Eigen::Vector3d;

Vector3d ClosestPointOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                const Vector3d& c) {
  // Voronoi regions of the corners, then of the edges, else the face.
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double denom = d1 - d3;
    return denom > 0.0 ? Vector3d(a + (d1 / denom) * ab) : a;
  }
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double denom = d2 - d6;
    return denom > 0.0 ? Vector3d(a + (d2 / denom) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double denom = (d4 - d3) + (d5 - d6);
    return denom > 0.0 ? Vector3d(b + ((d4 - d3) / denom) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate triangle: nearest of its three edges.
    auto on_segment = [&](const Vector3d& s, const Vector3d& t) {
      const Vector3d st = t - s;
      const double len2 = st.squaredNorm();
      const double u = len2 > 0.0 ? std::clamp((p - s).dot(st) / len2, 0.0, 1.0) : 0.0;
      return Vector3d(s + u * st);
    };
    Vector3d best = on_segment(a, b);
    for (const Vector3d& q : {on_segment(b, c), on_segment(c, a)}) {
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    }
    return best;
  }
  return a + ab * (vb / sum) + ac * (vc / sum);
}

TriangleTree::TriangleTree(const TriangleMesh& mesh) : mesh_(mesh) {
  order_.resize(mesh.triangles.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (!order_.empty()) Build(0, static_cast<int>(order_.size()));
}

int TriangleTree::Build(int first, int count) {
  Node node;
  node.lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  Vector3d clo = node.lo, chi = node.hi;
  for (int i = first; i < first + count; ++i) {
    const Eigen::Vector3i& t = mesh_.triangles[order_[i]];
    Vector3d centre = Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      node.lo = node.lo.cwiseMin(mesh_.vertices[t[k]]);
      node.hi = node.hi.cwiseMax(mesh_.vertices[t[k]]);
      centre += mesh_.vertices[t[k]] / 3.0;
    }
    clo = clo.cwiseMin(centre), chi = chi.cwiseMax(centre);
  }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (count <= 4) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  auto centre = [&](int tri) {
    const Eigen::Vector3i& t = mesh_.triangles[tri];
    return mesh_.vertices[t[0]][axis] + mesh_.vertices[t[1]][axis] + mesh_.vertices[t[2]][axis];
  };
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half,
                   order_.begin() + first + count, [&](int x, int y) {
                     const double cx = centre(x), cy = centre(y);
                     return cx < cy || (cx == cy && x < y);
                   });
  const int left = Build(first, half);
  const int right = Build(first + half, count - half);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

TriangleTree::Hit TriangleTree::Nearest(const Vector3d& p, double max_distance) const {
  Hit hit{std::numeric_limits<double>::infinity(), -1};
  if (nodes_.empty()) return hit;
  auto box_distance2 = [&](const Node& n) {
    const Vector3d d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0);
    return d.squaredNorm();
  };
  // Until a triangle is found, one at exactly `max_distance` still counts.
  double best2 = max_distance * max_distance;
  auto beyond = [&](double d2) { return hit.triangle < 0 ? d2 > best2 : d2 >= best2; };
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    ++visits_;
    if (beyond(box_distance2(n))) continue;
    if (n.left < 0) {
      visits_ += n.count;
      for (int i = n.first; i < n.first + n.count; ++i) {
        const Eigen::Vector3i& t = mesh_.triangles[order_[i]];
        const Vector3d q = ClosestPointOnTriangle(p, mesh_.vertices[t[0]], mesh_.vertices[t[1]],
                                                  mesh_.vertices[t[2]]);
        const double d2 = (q - p).squaredNorm();
        if (!beyond(d2)) best2 = d2, hit.triangle = order_[i];
      }
      continue;
    }
    // Visit the nearer child first (pushed last).
    const double dl = box_distance2(nodes_[n.left]), dr = box_distance2(nodes_[n.right]);
    if (dl < dr) {
      stack[top++] = n.right;
      stack[top++] = n.left;
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  if (hit.triangle >= 0) hit.distance = std::sqrt(best2);
  return hit;
}

bool TriangleTree::AnyBoxWithin(const Vector3d& lo, const Vector3d& hi, double margin) const {
  if (nodes_.empty()) return false;
  auto near = [&](const Vector3d& box_lo, const Vector3d& box_hi) {
    return ((lo.array() - margin) <= box_hi.array()).all() &&
           ((box_lo.array() - margin) <= hi.array()).all();
  };
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!near(n.lo, n.hi)) continue;
    if (n.left >= 0) {
      stack[top++] = n.left;
      stack[top++] = n.right;
      continue;
    }
    for (int i = n.first; i < n.first + n.count; ++i) {
      const Eigen::Vector3i& t = mesh_.triangles[order_[i]];
      const Vector3d t_lo =
          mesh_.vertices[t[0]].cwiseMin(mesh_.vertices[t[1]]).cwiseMin(mesh_.vertices[t[2]]);
      const Vector3d t_hi =
          mesh_.vertices[t[0]].cwiseMax(mesh_.vertices[t[1]]).cwiseMax(mesh_.vertices[t[2]]);
      if (near(t_lo, t_hi)) return true;
    }
  }
  return false;
}

namespace {

struct Sample {
  Vector3d p;
  double d;
  int triangle;
};

// Flat regions of the surface: connected triangles in one plane. A hull triangle whose
// corners lie in one region and that no edge of the region's outline crosses is covered
// by the region (distance 0 everywhere), which no single-triangle bound can show when it
// straddles the region's inner edges.
struct FlatRegions {
  std::vector<int> region_of;       // per triangle
  std::vector<Vector3d> normal;     // per region
  std::vector<double> offset;
  std::vector<std::vector<std::pair<Vector3d, Vector3d>>> outline;  // boundary segments

  FlatRegions(const TriangleMesh& mesh, double tolerance) {
    const int n = static_cast<int>(mesh.triangles.size());
    std::unordered_map<std::uint64_t, int> face_of;
    std::vector<Vector3d> tri_normal(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3i& t = mesh.triangles[i];
      const Vector3d v = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                             .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      tri_normal[i] = v.norm() > 0.0 ? Vector3d(v.normalized()) : Vector3d::Zero();
      for (int k = 0; k < 3; ++k) face_of.emplace(DirectedEdgeKey(t[k], t[(k + 1) % 3]), i);
    }
    region_of.assign(n, -1);
    for (int seed = 0; seed < n; ++seed) {
      if (region_of[seed] >= 0) continue;
      const int r = static_cast<int>(normal.size());
      const Vector3d nr = tri_normal[seed];
      const double dr = nr.dot(mesh.vertices[mesh.triangles[seed][0]]);
      normal.push_back(nr);
      offset.push_back(dr);
      outline.emplace_back();
      std::vector<int> stack{seed};
      region_of[seed] = r;
      std::vector<int> members;
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        members.push_back(i);
        const Eigen::Vector3i& t = mesh.triangles[i];
        for (int k = 0; k < 3; ++k) {
          auto it = face_of.find(DirectedEdgeKey(t[(k + 1) % 3], t[k]));
          if (it == face_of.end() || region_of[it->second] >= 0) continue;
          const int j = it->second;
          const Eigen::Vector3i& u = mesh.triangles[j];
          bool flat = nr.dot(tri_normal[j]) > 1.0 - 1e-12 || nr.isZero();
          for (int m = 0; m < 3 && flat; ++m) {
            flat = std::abs(nr.dot(mesh.vertices[u[m]]) - dr) <= tolerance;
          }
          if (!flat || nr.isZero()) continue;
          region_of[j] = r;
          stack.push_back(j);
        }
      }
      for (int i : members) {
        const Eigen::Vector3i& t = mesh.triangles[i];
        for (int k = 0; k < 3; ++k) {
          auto it = face_of.find(DirectedEdgeKey(t[(k + 1) % 3], t[k]));
          if (it == face_of.end() || region_of[it->second] != r) {
            outline[r].emplace_back(mesh.vertices[t[k]], mesh.vertices[t[(k + 1) % 3]]);
          }
        }
      }
    }
  }
};

double Orient2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Whether segment (p, q) enters the interior of triangle (a, b, c) by more than
// `tolerance`, all in one plane (projected by dropping the axis `drop`). A segment along
// an edge of the triangle does not enter it.
bool SegmentEntersTriangle(const Vector3d& p3, const Vector3d& q3, const Vector3d& a3,
                           const Vector3d& b3, const Vector3d& c3, int drop, double tolerance) {
  auto flat = [&](const Vector3d& v) {
    return Eigen::Vector2d(v[(drop + 1) % 3], v[(drop + 2) % 3]);
  };
  Eigen::Vector2d a = flat(a3), b = flat(b3), c = flat(c3);
  if (Orient2(a, b, c) < 0.0) std::swap(b, c);
  const Eigen::Vector2d p = flat(p3), q = flat(q3);
  const Eigen::Vector2d corners[3] = {a, b, c};
  // Signed distance of x from the line through edge k (positive inside).
  auto side = [&](int k, const Eigen::Vector2d& x) {
    const Eigen::Vector2d& s = corners[k];
    const Eigen::Vector2d& t = corners[(k + 1) % 3];
    const double len = (t - s).norm();
    return len > 0.0 ? Orient2(s, t, x) / len : 0.0;
  };
  // Clip the segment to the triangle shrunk by `tolerance` (Cyrus-Beck).
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double sp = side(k, p) - tolerance, sq = side(k, q) - tolerance;
    if (sp <= 0.0 && sq <= 0.0) return false;
    if (sp < 0.0) lo = std::max(lo, sp / (sp - sq));
    if (sq < 0.0) hi = std::min(hi, sp / (sp - sq));
    if (lo >= hi) return false;
  }
  return true;
}

class HullExcess {
 public:
  HullExcess(const TriangleTree& tree, double resolution, double tolerance, double stop_above,
             WorkBudget* budget)
      : tree_(tree), resolution_(resolution), tolerance_(tolerance), stop_above_(stop_above),
        budget_(budget), regions_(tree.mesh(), tolerance) {}

  Sample At(const Vector3d& p) const {
    const TriangleTree::Hit hit = tree_.Nearest(p);
    return {p, hit.distance, hit.triangle};
  }

  // As At, searching only as far as the nearest of the samples' triangles (the samples are
  // neighbours of p, so their triangles are near): the same hit, with fewer nodes visited.
  Sample Near(const Vector3d& p, std::initializer_list<const Sample*> samples) const {
    double reach2 = std::numeric_limits<double>::infinity();
    for (const Sample* s : samples) {
      if (s->triangle < 0) continue;
      const Eigen::Vector3i& t = tree_.mesh().triangles[s->triangle];
      reach2 = std::min(reach2, (ClosestPointOnTriangle(p, tree_.mesh().vertices[t[0]],
                                                        tree_.mesh().vertices[t[1]],
                                                        tree_.mesh().vertices[t[2]]) -
                                 p)
                                    .squaredNorm());
    }
    // Widened by a relative kReachMargin, so that rounding of the square root never leaves
    // the nearest triangle out.
    constexpr double kReachMargin = 1e-9;
    const double reach = std::sqrt(reach2) * (1.0 + kReachMargin) + tolerance_;
    const TriangleTree::Hit hit = tree_.Nearest(p, reach);
    if (hit.triangle < 0) return At(p);
    return {p, hit.distance, hit.triangle};
  }

  // True when the triangle lies in the flat region of the centre's nearest triangle.
  bool Covered(const Sample& a, const Sample& b, const Sample& c, const Sample& centre) const {
    if (centre.triangle < 0 || centre.d > tolerance_) return false;
    const int r = regions_.region_of[centre.triangle];
    const Vector3d& n = regions_.normal[r];
    for (const Sample* s : {&a, &b, &c}) {
      if (s->d > tolerance_ || std::abs(n.dot(s->p) - regions_.offset[r]) > tolerance_) return false;
    }
    int drop = 0;
    n.cwiseAbs().maxCoeff(&drop);
    for (const auto& [p, q] : regions_.outline[r]) {
      if (SegmentEntersTriangle(p, q, a.p, b.p, c.p, drop, tolerance_)) return false;
    }
    return true;
  }

  void Refine(const Sample& a, const Sample& b, const Sample& c, int level) {
    worst_ = std::max({worst_, a.d, b.d, c.d});
    if (worst_ > stop_above_) return;
    if (budget_ && !budget_->Spend(1 + tree_.TakeVisits())) return;
    const double longest =
        std::max({(b.p - a.p).norm(), (c.p - b.p).norm(), (a.p - c.p).norm()});
    double bound = std::min({a.d, b.d, c.d}) + longest;
    // Within the resolution of the largest value found: nothing to gain here.
    const double enough = worst_ + resolution_;
    if (bound <= enough) return;
    const Sample centre = Near((a.p + b.p + c.p) / 3.0, {&a, &b, &c});
    worst_ = std::max(worst_, centre.d);
    if (Covered(a, b, c, centre)) return;
    // The distance to one surface triangle is convex, so its maximum on this triangle is
    // at a corner; it bounds the distance to the whole surface.
    for (int t : {centre.triangle, a.triangle, b.triangle, c.triangle}) {
      if (t < 0 || bound <= enough) continue;
      const Eigen::Vector3i& tri = tree_.mesh().triangles[t];
      const Vector3d& x = tree_.mesh().vertices[tri[0]];
      const Vector3d& y = tree_.mesh().vertices[tri[1]];
      const Vector3d& z = tree_.mesh().vertices[tri[2]];
      double corner = 0.0;
      for (const Sample* s : {&a, &b, &c}) {
        corner = std::max(corner, (ClosestPointOnTriangle(s->p, x, y, z) - s->p).norm());
      }
      bound = std::min(bound, corner);
    }
    if (bound <= enough || longest <= resolution_ || level >= 30) return;
    const Sample ab = Near(0.5 * (a.p + b.p), {&a, &b}), bc = Near(0.5 * (b.p + c.p), {&b, &c}),
                 ca = Near(0.5 * (c.p + a.p), {&c, &a});
    Refine(a, ab, ca, level + 1);
    Refine(ab, b, bc, level + 1);
    Refine(ca, bc, c, level + 1);
    Refine(ab, bc, ca, level + 1);
  }

  double worst() const { return worst_; }

 private:
  const TriangleTree& tree_;
  const double resolution_;
  const double tolerance_;
  const double stop_above_;
  WorkBudget* const budget_;
  const FlatRegions regions_;
  double worst_ = 0.0;
};

}  // namespace

double MaxDistanceFromHull(const ConvexHull& hull, const TriangleTree& tree,
                           double resolution_m, double stop_above_m, WorkBudget* budget) {
  // Points this close to the surface or a region's plane count as on it (rounding of
  // coordinates, far below any length that matters for collision).
  const double tolerance = 1e-3 * resolution_m;
  HullExcess excess(tree, resolution_m, tolerance, stop_above_m, budget);
  std::vector<Sample> corners;
  for (const Vector3d& v : hull.vertices) corners.push_back(excess.At(v));
  for (const Eigen::Vector3i& t : hull.triangles) {
    excess.Refine(corners[t[0]], corners[t[1]], corners[t[2]], 0);
    if (excess.worst() > stop_above_m || (budget && budget->exhausted())) break;
  }
  return excess.worst();
}

}  // namespace asmv::parts::internal
