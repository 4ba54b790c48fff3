#include "parts/convex_decomposition.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "parts/convex_hull.h"
#include "parts/decomposition_cache.h"
#include "parts/mesh_clip.h"
#include "parts/mesh_internal.h"
#include "parts/mesh_repair.h"
#include "parts/surface_distance.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/base/number_format.h"
#include "tools/base/workers.h"

namespace asmv::parts {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;
using internal::DirectedEdgeKey;
using internal::Plane;

std::string Millimetres(const Vector3d& p) {
  std::string text = "(";
  for (int k = 0; k < 3; ++k) text += (k > 0 ? ", " : "") + Significant(1e3 * p[k], 6);
  return text + ") mm";
}

double Diagonal(const std::vector<Vector3d>& points) {
  if (points.empty()) return 0.0;
  Vector3d lo = points.front(), hi = points.front();
  for (const Vector3d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

// ---------------------------------------------------------------------------------------
// Input preparation: join identical vertices, drop degenerate triangles, close
// T-junctions, and insist on a closed outward mesh.

struct PreparedMesh {
  TriangleMesh mesh;
  int t_junctions = 0;
  int degenerate = 0;
};

PreparedMesh PrepareMesh(const TriangleMesh& input, const std::string& name) {
  if (input.triangles.empty()) {
    throw Error(name + ": convex decomposition needs a closed mesh; this one has no triangles");
  }
  const int n = static_cast<int>(input.vertices.size());
  for (int i = 0; i < n; ++i) {
    if (!input.vertices[i].allFinite()) {
      throw Error(name + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  for (std::size_t i = 0; i < input.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (input.triangles[i][k] < 0 || input.triangles[i][k] >= n) {
        throw Error(name + ": triangle " + std::to_string(i) + " refers to vertex " +
                    std::to_string(input.triangles[i][k]) + ", but there are " + std::to_string(n) +
                    " vertices");
      }
    }
  }
  // Join identical vertices (the lowest index represents them; -0 equals 0).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    const Vector3d& p = input.vertices[a];
    const Vector3d& q = input.vertices[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> representative(n);
  for (int k = 0; k < n; ++k) {
    const int i = order[k];
    representative[i] = (k > 0 && input.vertices[order[k - 1]] == input.vertices[i])
                            ? representative[order[k - 1]]
                            : i;
  }
  PreparedMesh prepared;
  std::vector<int> remap(n, -1);
  for (int i = 0; i < n; ++i) {
    if (representative[i] != i) continue;
    remap[i] = static_cast<int>(prepared.mesh.vertices.size());
    prepared.mesh.vertices.push_back(input.vertices[i]);
  }
  for (const Vector3i& t : input.triangles) {
    const Vector3i u(remap[representative[t[0]]], remap[representative[t[1]]],
                     remap[representative[t[2]]]);
    if (u[0] == u[1] || u[1] == u[2] || u[2] == u[0]) {
      ++prepared.degenerate;
      continue;
    }
    prepared.mesh.triangles.push_back(u);
  }
  const double t_junction_tolerance = 1e-7 * Diagonal(prepared.mesh.vertices);
  TJunctionRepair repair = SplitTJunctions(std::move(prepared.mesh), t_junction_tolerance);
  prepared.mesh = std::move(repair.mesh);
  prepared.t_junctions = static_cast<int>(repair.split_triangles);
  const std::vector<std::pair<int, int>> open = OpenEdges(prepared.mesh);
  if (!open.empty()) {
    const auto& [a, b] = open.front();
    throw Error(name + ": convex decomposition needs a closed mesh, but " +
                std::to_string(open.size()) + " edges have no matching opposite edge, e.g. " +
                Millimetres(prepared.mesh.vertices[a]) + " to " +
                Millimetres(prepared.mesh.vertices[b]));
  }
  const double volume = internal::MeshVolume(prepared.mesh);
  if (!(volume > 0.0)) {
    throw Error(name +
                ": convex decomposition needs a mesh enclosing a positive volume "
                "with outward triangles; its signed volume is " +
                std::to_string(volume * 1e9) + " mm^3" +
                (volume < 0.0 ? " (inward-oriented triangles?)" : ""));
  }
  return prepared;
}

// ---------------------------------------------------------------------------------------
// Concavity of a piece: the largest distance from a point of its surface to its hull's
// surface, f(p) = min_i (d_i - n_i . p) over the hull's face planes. f is concave and
// 1-Lipschitz. On a triangle it is at most min_i max_vertex (d_i - n_i . v), which is
// exact on hull faces; where that bound is too weak the triangle is subdivided.

struct HullPlanes {
  std::vector<Vector3d> normal;
  std::vector<double> offset;

  double Depth(const Vector3d& p) const {
    double depth = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < normal.size(); ++i) {
      depth = std::min(depth, offset[i] - normal[i].dot(p));
    }
    return depth;
  }
  double TriangleBound(const Vector3d& a, const Vector3d& b, const Vector3d& c) const {
    double bound = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < normal.size(); ++i) {
      const double da = offset[i] - normal[i].dot(a);
      const double db = offset[i] - normal[i].dot(b);
      const double dc = offset[i] - normal[i].dot(c);
      bound = std::min(bound, std::max({da, db, dc}));
    }
    return bound;
  }
};

HullPlanes PlanesOf(const ConvexHull& hull) {
  HullPlanes planes;
  for (const Vector3i& t : hull.triangles) {
    const Vector3d n = (hull.vertices[t[1]] - hull.vertices[t[0]])
                           .cross(hull.vertices[t[2]] - hull.vertices[t[0]]);
    const double len = n.norm();
    if (len == 0.0) continue;
    planes.normal.push_back(n / len);
    planes.offset.push_back(planes.normal.back().dot(hull.vertices[t[0]]));
  }
  return planes;
}

struct ConcavityCheck {
  bool exceeded = false;                // a sampled point is deeper than the threshold
  double bound = 0.0;                   // certified upper bound (meaningful when !exceeded)
  Vector3d deepest = Vector3d::Zero();  // where the threshold was exceeded
};

// Refines one triangle; returns true when a sample exceeds `threshold`.
bool RefineTriangle(const HullPlanes& planes, const Vector3d& a, const Vector3d& b,
                    const Vector3d& c, double threshold, double resolution, int level,
                    ConcavityCheck& check, internal::WorkBudget& budget) {
  if (!budget.Spend()) return false;  // the caller sees the budget spent
  const double bound = planes.TriangleBound(a, b, c);
  if (bound <= threshold) {
    check.bound = std::max(check.bound, bound);
    return false;
  }
  const Vector3d centre = (a + b + c) / 3.0;
  const double depth = planes.Depth(centre);
  if (depth > threshold) {
    check.exceeded = true;
    check.deepest = centre;
    return true;
  }
  const double radius = std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()});
  if (depth + radius <= threshold) {
    check.bound = std::max(check.bound, depth + radius);
    return false;
  }
  if (2.0 * radius <= resolution || level >= 24) {
    // Resolution reached: the 1-Lipschitz bound is within `resolution` of the samples.
    check.bound = std::max(check.bound, depth + radius);
    return false;
  }
  const Vector3d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
  return RefineTriangle(planes, a, ab, ca, threshold, resolution, level + 1, check, budget) ||
         RefineTriangle(planes, ab, b, bc, threshold, resolution, level + 1, check, budget) ||
         RefineTriangle(planes, ca, bc, c, threshold, resolution, level + 1, check, budget) ||
         RefineTriangle(planes, ab, bc, ca, threshold, resolution, level + 1, check, budget);
}

// ---------------------------------------------------------------------------------------
// Pieces and cut candidates.

struct ReflexEdge {
  int a, b;
  Vector3d n1, n2;  // outward normals of the faces on either side
  double depth;     // concavity at the edge midpoint
};

struct Piece {
  TriangleMesh mesh;
  int level = 0;
};

std::vector<ReflexEdge> FindReflexEdges(const TriangleMesh& mesh, const HullPlanes& planes,
                                        double tolerance) {
  std::unordered_map<std::uint64_t, int> face_of;  // directed edge -> triangle
  std::vector<Vector3d> normal(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Vector3i& t = mesh.triangles[i];
    const Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                           .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    const double len = n.norm();
    normal[i] = len > 0.0 ? Vector3d(n / len) : Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      auto [it, inserted] =
          face_of.emplace(DirectedEdgeKey(t[k], t[(k + 1) % 3]), static_cast<int>(i));
      if (!inserted) it->second = -1;  // non-manifold edge: not a candidate
    }
  }
  std::vector<ReflexEdge> edges;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Vector3i& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a > b) continue;  // each undirected edge once
      auto other = face_of.find(DirectedEdgeKey(b, a));
      if (other == face_of.end() || other->second < 0 || face_of[DirectedEdgeKey(a, b)] < 0)
        continue;
      const int j = other->second;
      // Faces at a negligible angle (cap triangles, rounding) do not make a reflex edge.
      if (normal[i].isZero() || normal[j].isZero() || (normal[i] - normal[j]).norm() < 1e-6) {
        continue;
      }
      const Vector3i& u = mesh.triangles[j];
      const int opposite = u[0] != a && u[0] != b ? u[0] : (u[1] != a && u[1] != b ? u[1] : u[2]);
      // Reflex: the neighbour's far vertex lies above this face's plane.
      if (normal[i].dot(mesh.vertices[opposite] - mesh.vertices[a]) <= tolerance) continue;
      const Vector3d mid = 0.5 * (mesh.vertices[a] + mesh.vertices[b]);
      edges.push_back({a, b, normal[i], normal[j], planes.Depth(mid)});
    }
  }
  return edges;
}

// The connected parts of a mesh (triangles sharing a vertex belong together), each with
// only its own vertices, in order of their first triangle.
std::vector<TriangleMesh> SplitComponents(TriangleMesh mesh) {
  internal::DisjointSets sets(mesh.vertices.size());
  for (const Vector3i& t : mesh.triangles) {
    for (int k = 1; k < 3; ++k) sets.Join(t[0], t[k]);
  }
  std::unordered_map<std::size_t, int> component_of_root;
  std::vector<std::vector<Vector3i>> triangles;
  for (const Vector3i& t : mesh.triangles) {
    auto [it, inserted] =
        component_of_root.emplace(sets.Find(t[0]), static_cast<int>(triangles.size()));
    if (inserted) triangles.emplace_back();
    triangles[it->second].push_back(t);
  }
  if (triangles.size() == 1) return {std::move(mesh)};
  std::vector<TriangleMesh> parts;
  for (std::vector<Vector3i>& tris : triangles)
    parts.push_back(CompactMesh(mesh.vertices, std::move(tris)));
  return parts;
}

struct SideStats {
  std::vector<Vector3d> points;
  double volume = 0.0;
};

// The two sides' points and volumes for a cut, without building the meshes.
std::array<SideStats, 2> MeasureCut(const TriangleMesh& mesh, const Plane& plane,
                                    double tolerance) {
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<double> s(n);
  std::vector<int> side(n);
  std::array<SideStats, 2> result;  // [0] below, [1] above
  for (int i = 0; i < n; ++i) {
    s[i] = plane.normal.dot(mesh.vertices[i]) - plane.offset;
    side[i] = std::abs(s[i]) <= tolerance ? 0 : (s[i] < 0.0 ? -1 : 1);
    if (side[i] <= 0) result[0].points.push_back(mesh.vertices[i]);
    if (side[i] >= 0) result[1].points.push_back(mesh.vertices[i]);
  }
  // Volumes from tetrahedra on a point of the plane: the caps add nothing.
  const Vector3d o = plane.offset * plane.normal;
  double six[2] = {0.0, 0.0};
  auto add = [&](int which, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
    six[which] += (a - o).dot((b - o).cross(c - o));
  };
  for (const Vector3i& t : mesh.triangles) {
    const int lo = std::min({side[t[0]], side[t[1]], side[t[2]]});
    const int hi = std::max({side[t[0]], side[t[1]], side[t[2]]});
    const Vector3d& p0 = mesh.vertices[t[0]];
    const Vector3d& p1 = mesh.vertices[t[1]];
    const Vector3d& p2 = mesh.vertices[t[2]];
    if (hi <= 0 && lo < 0) {
      add(0, p0, p1, p2);
      continue;
    }
    if (lo >= 0 && hi > 0) {
      add(1, p0, p1, p2);
      continue;
    }
    if (lo == 0 && hi == 0) continue;  // in the plane: no volume about o
    Vector3d below[4], above[4];
    int nb = 0, na = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (side[a] <= 0) below[nb++] = mesh.vertices[a];
      if (side[a] >= 0) above[na++] = mesh.vertices[a];
      if (side[a] * side[b] < 0) {
        const int lo_index = std::min(a, b), hi_index = std::max(a, b);
        const double u = s[lo_index] / (s[lo_index] - s[hi_index]);
        const Vector3d x =
            mesh.vertices[lo_index] + u * (mesh.vertices[hi_index] - mesh.vertices[lo_index]);
        below[nb++] = x;
        above[na++] = x;
        if (a < b) result[0].points.push_back(x), result[1].points.push_back(x);
      }
    }
    for (int k = 1; k + 1 < nb; ++k) add(0, below[0], below[k], below[k + 1]);
    for (int k = 1; k + 1 < na; ++k) add(1, above[0], above[k], above[k + 1]);
  }
  result[0].volume = six[0] / 6.0;
  result[1].volume = six[1] / 6.0;
  return result;
}

class Decomposer {
 public:
  Decomposer(const DecompositionOptions& options, std::string name, double diagonal)
      : options_(options),
        budget_{options.max_work, 0},
        name_(std::move(name)),
        plane_tolerance_(std::max(1e-9 * diagonal, 1e-12)),
        reflex_tolerance_(std::max(1e-9 * diagonal, 1e-12)),
        flat_tolerance_(
            std::max(std::min(kFlatnessFactor * diagonal, options.concavity_resolution_m),
                     plane_tolerance_)) {}

  Decomposition Run(const TriangleMesh& mesh) {
    Decomposition result;
    const double mesh_volume = internal::MeshVolume(mesh);
    std::vector<Piece> queue;  // depth-first: last in, first out
    std::vector<TriangleMesh> shells = SplitComponents(mesh);
    for (auto it = shells.rbegin(); it != shells.rend(); ++it) queue.push_back({std::move(*it), 0});
    int open_count = static_cast<int>(queue.size());  // pieces accepted or still to process
    double max_bound = 0.0, max_excess = 0.0;
    bool met = true;
    while (!queue.empty()) {
      Piece piece = std::move(queue.back());
      queue.pop_back();
      const ConvexHull hull = ComputeConvexHull(piece.mesh.vertices);
      const HullPlanes planes = PlanesOf(hull);
      if (hull.triangles.empty() || FaceWidth(hull, planes) <= options_.concavity_resolution_m ||
          MeanThickness(piece.mesh) <= options_.concavity_resolution_m) {
        // A sliver: no usable volume, and all of it within the resolution of the surface.
        // (The thickness test drops a compact piece only when it is tiny: a cube of side a
        // has a mean thickness of a / 3, so one of at most three times the resolution.)
        --open_count;
        ++result.fidelity.slivers_dropped;
        result.fidelity.sliver_volume_m3 += std::max(0.0, internal::MeshVolume(piece.mesh));
        continue;
      }
      if (budget_.exhausted()) {
        // Out of budget: accepted as it is, with the bound its hull's planes give.
        met = false;
        max_bound = std::max(max_bound, CoarseBound(piece.mesh, planes));
        result.pieces.push_back({hull.vertices});
        result.fidelity.hull_volume_m3 += ConvexHullVolume(hull);
        continue;
      }
      std::vector<ReflexEdge> reflex = FindReflexEdges(piece.mesh, planes, reflex_tolerance_);
      ConcavityCheck check = Check(piece.mesh, planes, reflex);
      if (budget_.exhausted()) check.exceeded = true;
      // The other direction: how far the hull's surface lies from the piece's (a thin
      // slab with a hole passes the first test, not this one).
      double excess = 0.0;
      if (!check.exceeded) excess = ExcessBound(piece.mesh, hull, planes, check.bound);
      if (!check.exceeded && !(excess <= options_.max_concavity_m)) {
        const internal::TriangleTree tree(piece.mesh);
        excess = internal::MaxDistanceFromHull(hull, tree, ExcessStep(), options_.max_concavity_m,
                                               &budget_);
        if (excess > options_.max_concavity_m || budget_.exhausted()) check.exceeded = true;
      }
      bool accept = !check.exceeded;
      std::array<TriangleMesh, 2> sides;
      if (!accept) {
        if (open_count >= options_.max_pieces || piece.level >= kMaxLevel || budget_.exhausted() ||
            !Split(piece.mesh, reflex, sides)) {
          accept = true;
          met = false;
          log::Debug(name_ +
                     ": a convex piece over the concavity threshold could not be split "
                     "further (level " +
                     std::to_string(piece.level) + ", " +
                     std::to_string(piece.mesh.triangles.size()) + " triangles, " +
                     std::to_string(reflex.size()) + " reflex edges)");
        }
      }
      if (accept) {
        max_bound =
            std::max(max_bound, check.exceeded ? CoarseBound(piece.mesh, planes) : check.bound);
        if (check.exceeded && !budget_.exhausted()) {
          const internal::TriangleTree tree(piece.mesh);
          excess = internal::MaxDistanceFromHull(hull, tree, ExcessStep(),
                                                 std::numeric_limits<double>::infinity(), &budget_);
        }
        max_excess = std::max(max_excess, excess);
        result.pieces.push_back({hull.vertices});
        result.fidelity.hull_volume_m3 += ConvexHullVolume(hull);
        continue;
      }
      // Each side may fall apart into several components; each is its own piece. Pushed
      // in reverse so that they are processed in order (below side first).
      std::vector<TriangleMesh> parts = SplitComponents(std::move(sides[0]));
      for (TriangleMesh& part : SplitComponents(std::move(sides[1])))
        parts.push_back(std::move(part));
      open_count += static_cast<int>(parts.size()) - 1;
      for (auto it = parts.rbegin(); it != parts.rend(); ++it)
        queue.push_back({std::move(*it), piece.level + 1});
    }
    DecompositionFidelity& f = result.fidelity;
    f.piece_count = static_cast<int>(result.pieces.size());
    f.mesh_volume_m3 = mesh_volume;
    f.volume_error = (f.hull_volume_m3 - mesh_volume) / mesh_volume;
    f.max_concavity_m = max_bound;
    f.max_excess_m = max_excess;
    f.excess_sample_step_m = ExcessStep();
    f.threshold_met = met && !budget_.exhausted();
    f.threshold_m = options_.max_concavity_m;
    f.resolution_m = options_.concavity_resolution_m;
    f.work = std::min(budget_.used, budget_.limit);
    f.work_budget_exhausted = budget_.exhausted();
    return result;
  }

 private:
  static constexpr int kMaxLevel = 64;

  // Smallest extent of the hull along one of its face normals (max - min of n . v over
  // its vertices, whatever the normal's sign): an upper bound of its minimum width that
  // is small exactly for the slivers plane cuts leave (nearly parallel faces close
  // together).
  static double FaceWidth(const ConvexHull& hull, const HullPlanes& planes) {
    double width = std::numeric_limits<double>::infinity();
    for (const Vector3d& n : planes.normal) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vector3d& v : hull.vertices)
        lo = std::min(lo, n.dot(v)), hi = std::max(hi, n.dot(v));
      width = std::min(width, hi - lo);
    }
    return width;
  }

  // Surface area of a mesh (m^2).
  static double Area(const TriangleMesh& mesh) {
    double area = 0.0;
    for (const Vector3i& t : mesh.triangles) {
      area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                        .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                        .norm();
    }
    return area;
  }

  // Twice the volume over the surface area: the thickness of a slab, and for a flake (two
  // faces back to back, folded or not) how little lies between its faces.
  static double MeanThickness(const TriangleMesh& mesh) {
    const double area = Area(mesh);
    return area > 0.0 ? 2.0 * internal::MeshVolume(mesh) / area : 0.0;
  }

  // Upper bound of the concavity without refinement (for pieces accepted over the
  // threshold).
  static double CoarseBound(const TriangleMesh& mesh, const HullPlanes& planes) {
    double bound = 0.0;
    for (const Vector3i& t : mesh.triangles) {
      bound = std::max(bound, planes.TriangleBound(mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                   mesh.vertices[t[2]]));
    }
    return bound;
  }

  // An upper bound of the largest distance from the hull's surface to the piece's surface
  // (what MaxDistanceFromHull samples), from the certified concavity bound `concavity` (e)
  // alone, or infinity when the argument does not apply. The points of the hull deeper than
  // e (a convex set) meet no point of the piece's surface, so they lie all inside the piece
  // or all outside it. When a point c at depth r > e lies inside the piece, they all do. A
  // hull vertex v is then within e |v - c| / r of that set (v + (e / r) (c - v) is deep
  // enough, the depth being concave); the distance to a convex set is convex, so no point of
  // the hull's surface is farther from it than the farthest vertex; and the segment from a
  // point of the hull's surface outside the piece to the set crosses the piece's surface. A
  // point of the hull's surface inside the piece lies within the hull's tolerance of its
  // surface. Costs one pass over the triangles (the winding number of c).
  double ExcessBound(const TriangleMesh& mesh, const ConvexHull& hull, const HullPlanes& planes,
                     double concavity) const {
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    if (hull.vertices.empty()) return kInfinity;
    // Candidates for c: the mean of the hull's vertices and the centroid of its volume.
    Vector3d mean = Vector3d::Zero();
    for (const Vector3d& v : hull.vertices) mean += v;
    mean /= static_cast<double>(hull.vertices.size());
    Vector3d moment = Vector3d::Zero();
    double six_volume = 0.0;
    for (const Vector3i& t : hull.triangles) {
      const Vector3d a = hull.vertices[t[0]] - mean, b = hull.vertices[t[1]] - mean,
                     c = hull.vertices[t[2]] - mean;
      const double v = a.dot(b.cross(c));
      six_volume += v;
      moment += v * (a + b + c) / 4.0;
    }
    Vector3d centre = mean;
    double depth = planes.Depth(mean);
    if (six_volume > 0.0) {
      const Vector3d centroid = mean + moment / six_volume;
      const double centroid_depth = planes.Depth(centroid);
      if (centroid_depth > depth) centre = centroid, depth = centroid_depth;
    }
    if (!(depth > kDeepFactor * concavity) || !(depth > 0.0)) return kInfinity;
    if (!budget_.Spend(static_cast<std::int64_t>(mesh.triangles.size()))) return kInfinity;
    // Winding number of the centre: 1 inside the closed outward mesh, 0 outside. The centre
    // is at least depth - concavity from the surface, so the sum is far from 1/2.
    double solid_angle = 0.0;
    for (const Vector3i& t : mesh.triangles) {
      const Vector3d a = mesh.vertices[t[0]] - centre, b = mesh.vertices[t[1]] - centre,
                     c = mesh.vertices[t[2]] - centre;
      const double la = a.norm(), lb = b.norm(), lc = c.norm();
      solid_angle += 2.0 * std::atan2(a.dot(b.cross(c)),
                                      la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
    }
    if (!(solid_angle > 2.0 * kPi)) return kInfinity;
    double reach = 0.0;
    for (const Vector3d& v : hull.vertices) reach = std::max(reach, (v - centre).norm());
    return std::max(0.0, concavity) * reach / depth +
           kHullToleranceFactor * Diagonal(mesh.vertices);
  }

  // Resolution of the hull-to-piece distance (the second test, for features thinner than
  // twice the threshold that the certified depth test cannot see): the threshold itself,
  // which keeps its cost low on large faces.
  double ExcessStep() const {
    return std::max(options_.concavity_resolution_m, options_.max_concavity_m);
  }

  ConcavityCheck Check(const TriangleMesh& mesh, const HullPlanes& planes,
                       const std::vector<ReflexEdge>& reflex) const {
    ConcavityCheck check;
    const double threshold = options_.max_concavity_m;
    for (const ReflexEdge& e : reflex) {
      if (e.depth > threshold) {
        check.exceeded = true;
        check.deepest = 0.5 * (mesh.vertices[e.a] + mesh.vertices[e.b]);
        return check;
      }
    }
    for (const Vector3i& t : mesh.triangles) {
      if (RefineTriangle(planes, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]],
                         threshold, options_.concavity_resolution_m, 0, check, budget_)) {
        return check;
      }
      if (budget_.exhausted()) return check;
    }
    return check;
  }

  // Picks the best cut and clips; false when no candidate splits the piece usefully.
  bool Split(const TriangleMesh& mesh, std::vector<ReflexEdge>& reflex,
             std::array<TriangleMesh, 2>& sides) const {
    std::vector<Plane> candidates;
    auto add = [&](Vector3d normal, const Vector3d& point) {
      const double len = normal.norm();
      if (!(len > 1e-9)) return;
      normal /= len;
      // Canonical orientation, so that the same plane is recognised as a duplicate.
      for (int k = 0; k < 3; ++k) {
        if (normal[k] != 0.0) {
          if (normal[k] < 0.0) normal = -normal;
          break;
        }
      }
      const Plane plane{normal, normal.dot(point)};
      for (const Plane& q : candidates) {
        if (q.normal.dot(plane.normal) > 1.0 - 1e-9 &&
            std::abs(q.offset - plane.offset) <= plane_tolerance_) {
          return;
        }
      }
      candidates.push_back(plane);
    };
    std::stable_sort(reflex.begin(), reflex.end(),
                     [](const ReflexEdge& x, const ReflexEdge& y) { return x.depth > y.depth; });
    const int k_edges =
        std::min<int>(options_.reflex_edge_candidates, static_cast<int>(reflex.size()));
    for (int i = 0; i < k_edges; ++i) add(reflex[i].n1 - reflex[i].n2, mesh.vertices[reflex[i].a]);
    for (int i = 0; i < k_edges; ++i) {
      add(reflex[i].n1, mesh.vertices[reflex[i].a]);
      add(reflex[i].n2, mesh.vertices[reflex[i].a]);
    }
    // Axis-aligned planes of the part frame through the deepest reflex edge, when they
    // contain it (a plane crossing a reflex edge cuts across the concavity, not into it).
    if (!reflex.empty()) {
      const ReflexEdge& e = reflex.front();
      const Vector3d dir = (mesh.vertices[e.b] - mesh.vertices[e.a]).normalized();
      for (int k = 0; k < 3; ++k) {
        if (std::abs(dir[k]) <= 1e-9) add(Vector3d::Unit(k), mesh.vertices[e.a]);
      }
    }
    const double volume = internal::MeshVolume(mesh);
    const double min_side = 1e-4 * volume;
    struct Scored {
      int index;
      double sum, worst;
    };
    std::vector<Scored> valid;
    auto evaluate = [&](std::size_t first) {
      for (std::size_t i = first; i < candidates.size(); ++i) {
        if (!budget_.Spend(static_cast<std::int64_t>(mesh.triangles.size()))) return;
        const std::array<SideStats, 2> cut = MeasureCut(mesh, candidates[i], flat_tolerance_);
        if (cut[0].volume <= min_side || cut[1].volume <= min_side) continue;
        double excess[2];
        for (int s = 0; s < 2; ++s) {
          excess[s] =
              std::max(0.0, ConvexHullVolume(ComputeConvexHull(cut[s].points)) - cut[s].volume);
        }
        valid.push_back(
            {static_cast<int>(i), excess[0] + excess[1], std::max(excess[0], excess[1])});
      }
    };
    evaluate(0);
    if (valid.empty()) {
      // No plane through a reflex edge splits the piece: halve it across each axis of its
      // bounding box instead.
      const std::size_t first = candidates.size();
      Vector3d lo = mesh.vertices.front(), hi = lo;
      for (const Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      for (int k = 0; k < 3; ++k) add(Vector3d::Unit(k), 0.5 * (lo + hi));
      evaluate(first);
    }
    // Least hull-minus-piece volume left on both sides together, then on the worse side;
    // earlier candidates (through deeper reflex edges) win near-ties. A clip whose cap
    // could not be closed (near-degenerate cross-sections) is skipped for the next best.
    std::vector<char> tried(valid.size(), 0);
    for (std::size_t attempt = 0; attempt < valid.size(); ++attempt) {
      int best = -1;
      for (std::size_t i = 0; i < valid.size(); ++i) {
        if (tried[i]) continue;
        const Scored& v = valid[i];
        if (best < 0 || v.sum < valid[best].sum * (1.0 - kTie) ||
            (v.sum <= valid[best].sum * (1.0 + kTie) &&
             v.worst < valid[best].worst * (1.0 - kTie))) {
          best = static_cast<int>(i);
        }
      }
      tried[best] = 1;
      internal::ClipResult clip = internal::ClipMesh(
          mesh, candidates[valid[best].index], flat_tolerance_, kWeldFactor * plane_tolerance_);
      if (clip.below.triangles.empty() || clip.above.triangles.empty()) continue;
      // Both sides must be closed (checked by their edges: an open side can still have
      // the right volume, and its later cuts fail) and add up to the piece's volume.
      if (!SidesClosed(clip.below, clip.above)) {
        log::Debug(name_ + ": skipped a cut that would leave a side with open edges");
        continue;
      }
      const double v0 = internal::MeshVolume(clip.below), v1 = internal::MeshVolume(clip.above);
      if (std::abs(v0 + v1 - clip.volume_m3) > 1e-6 * volume) {
        log::Debug(name_ + ": skipped a cut whose cross-section could not be capped (volume " +
                   std::to_string(1e9 * volume) + " mm^3 -> " + std::to_string(1e9 * v0) + " + " +
                   std::to_string(1e9 * v1) + ")");
        continue;
      }
      sides[0] = std::move(clip.below);
      sides[1] = std::move(clip.above);
      for (TriangleMesh& side : sides) Simplify(side);
      return true;
    }
    return false;
  }

  // Whether both sides of a cut are closed: every directed edge matched by its reverse.
  static bool SidesClosed(const TriangleMesh& below, const TriangleMesh& above) {
    return OpenEdges(below).empty() && OpenEdges(above).empty();
  }

  // Merges the side's flat regions (earlier caps crossed by this cut) when that keeps it
  // closed (as SidesClosed) with its volume to within a layer of the CAD flatness over its
  // surface (what moving its vertices by that much can change); otherwise leaves it as it
  // is.
  void Simplify(TriangleMesh& side) const {
    TriangleMesh merged = side;
    if (internal::MergeCoplanarFaces(merged, flat_tolerance_) == 0) return;
    const double before = internal::MeshVolume(side);
    const double allowed = std::max(kMergeVolumeTolerance * before, flat_tolerance_ * Area(side));
    if (!OpenEdges(merged).empty() ||
        !(std::abs(internal::MeshVolume(merged) - before) <= allowed)) {
      return;
    }
    side = std::move(merged);
  }

  static constexpr double kTie = 1e-3;  // relative score difference treated as a tie
  // Points of a cross-section joined by an edge this many plane tolerances long or shorter
  // are one point (ClipMesh's weld_m): the cut points of the edges around a vertex just
  // off the plane lie that close to each other, and kept apart they make needle triangles
  // whose planes tilt (and hull faces with them).
  static constexpr double kWeldFactor = 100.0;
  // Flatness of CAD faces, relative to the part's size, with a margin of 10: a face of an
  // exported part has its vertices up to about 1e-6 of the size off one plane (the ASAP
  // beam's base: 10-100 nm on its 154 mm diagonal), so cuts take vertices within this of
  // the plane as on it (moved onto it) and flat regions are merged within it. Capped at
  // the resolution, below which the decomposition ignores the shape anyway.
  static constexpr double kFlatnessFactor = 1e-5;
  // ExcessBound: the centre must be this many times deeper than the concavity bound (the
  // bound grows as concavity / depth; below this it is rarely under the threshold).
  static constexpr double kDeepFactor = 2.0;
  // ExcessBound: how far the hull may leave out points of the piece, relative to the
  // diagonal of its box (ComputeConvexHull's default tolerance is 1e-8 of it; twice that).
  static constexpr double kHullToleranceFactor = 2e-8;
  // Relative volume change accepted from re-triangulating flat regions: rounding only (a
  // wrong triangulation adds or loses whole triangles).
  static constexpr double kMergeVolumeTolerance = 1e-9;

  const DecompositionOptions& options_;
  // Spent by the const measurements too: the budget is bookkeeping, not state of the result.
  mutable internal::WorkBudget budget_;
  const std::string name_;
  const double plane_tolerance_;
  const double reflex_tolerance_;
  const double flat_tolerance_;
};

void ValidateOptions(const DecompositionOptions& options, const std::string& name) {
  auto bad = [&](const std::string& what) {
    throw Error(name + ": invalid decomposition option: " + what);
  };
  if (!(options.max_concavity_m > 0.0) || !std::isfinite(options.max_concavity_m)) {
    bad("max_concavity_m must be a positive length in metres");
  }
  if (!(options.concavity_resolution_m > 0.0) || !std::isfinite(options.concavity_resolution_m)) {
    bad("concavity_resolution_m must be a positive length in metres");
  }
  if (options.max_pieces < 1) bad("max_pieces must be at least 1");
  if (!(options.max_concavity_fraction >= 0.0 && options.max_concavity_fraction < 1.0)) {
    bad("max_concavity_fraction must be at least 0 and less than 1");
  }
  if (options.max_work < 0) bad("max_work must be 0 (automatic) or positive");
  if (options.reflex_edge_candidates < 1) bad("reflex_edge_candidates must be at least 1");
}

}  // namespace

Decomposition Decompose(const TriangleMesh& mesh, const DecompositionOptions& options) {
  const std::string name = options.mesh_name.empty() ? std::string("mesh") : options.mesh_name;
  ValidateOptions(options, name);
  const std::string& cache_dir = options.cache_dir;
  const internal::CacheKey key = internal::MakeCacheKey(mesh, options);
  if (!cache_dir.empty()) {
    if (std::optional<Decomposition> cached = internal::LoadCachedDecomposition(cache_dir, key)) {
      cached->loaded_from_cache = true;
      return *std::move(cached);
    }
  }
  PreparedMesh prepared = PrepareMesh(mesh, name);
  const Eigen::Isometry3d X_PC =
      options.canonical_frame ? CanonicalFrameOf(prepared.mesh) : Eigen::Isometry3d::Identity();
  if (options.canonical_frame) {
    // Coordinates in C are rounded to a power-of-two grid of about 1e-9 of the part's
    // size, so that the rounding of moving the mesh (about 1e-16 of its size) leaves them
    // the same bits, and with them every decision of the decomposition.
    const Eigen::Isometry3d X_CP = X_PC.inverse();
    double reach = 0.0;
    for (Vector3d& v : prepared.mesh.vertices) {
      v = X_CP * v;
      reach = std::max(reach, v.cwiseAbs().maxCoeff());
    }
    constexpr int kGridBits = 30;
    const double step = std::ldexp(1.0, std::ilogb(std::max(reach, 1e-300)) - kGridBits);
    for (Vector3d& v : prepared.mesh.vertices) {
      for (int k = 0; k < 3; ++k) v[k] = std::round(v[k] / step) * step;
    }
  }
  DecompositionOptions effective = options;
  if (effective.max_work == 0) {
    constexpr std::int64_t kBaseWork = 50'000'000, kWorkPerTriangle = 100'000;
    effective.max_work =
        kBaseWork + kWorkPerTriangle * static_cast<std::int64_t>(prepared.mesh.triangles.size());
  }
  if (options.max_concavity_fraction > 0.0) {
    Vector3d lo = prepared.mesh.vertices.front(), hi = lo;
    for (const Vector3d& v : prepared.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    const double ratio =
        DecompositionOptions{}.concavity_resolution_m / DecompositionOptions{}.max_concavity_m;
    effective.max_concavity_m = options.max_concavity_fraction * (hi - lo).maxCoeff();
    effective.concavity_resolution_m = ratio * effective.max_concavity_m;
  }
  Decomposer decomposer(effective, name, Diagonal(prepared.mesh.vertices));
  Decomposition result = decomposer.Run(prepared.mesh);
  if (options.canonical_frame) {
    for (ConvexPiece& piece : result.pieces) {
      for (Vector3d& p : piece.points_P) p = X_PC * p;
    }
  }
  result.fidelity.t_junctions_repaired = prepared.t_junctions;
  result.fidelity.degenerate_triangles_dropped = prepared.degenerate;
  if (result.fidelity.work_budget_exhausted) {
    log::Debug(name + ": the decomposition stopped at its work budget of " +
               std::to_string(effective.max_work) + " steps");
  }
  if (!cache_dir.empty()) {
    try {
      internal::StoreCachedDecomposition(cache_dir, key, result);
    } catch (const Error& e) {
      log::Warning(e.what());
    }
  }
  return result;
}

std::vector<Decomposition> DecomposeEach(const std::vector<const TriangleMesh*>& meshes,
                                         const std::vector<DecompositionOptions>& options,
                                         int jobs) {
  ASMV_CHECK(options.size() == 1 || options.size() == meshes.size());
  const std::size_t n = meshes.size();
  std::vector<Decomposition> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        results[i] = Decompose(*meshes[i], options.size() == 1 ? options[0] : options[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  RunWorkers(WorkerCount(jobs, static_cast<int>(n)), [&](int) { work(); });
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return results;
}

namespace {

// Of the vertices, the first (in index order) of those whose `measure` is largest (within
// a relative 1e-9, rounding), or -1 when every measure is zero.
template <typename Measure>
int FirstFarthest(const TriangleMesh& mesh, Measure measure) {
  double largest = 0.0;
  for (const Vector3d& v : mesh.vertices) largest = std::max(largest, measure(v));
  if (!(largest > 0.0)) return -1;
  constexpr double kTie = 1e-9;
  for (int i = 0; i < static_cast<int>(mesh.vertices.size()); ++i) {
    if (measure(mesh.vertices[i]) >= (1.0 - kTie) * largest) return i;
  }
  return -1;
}

}  // namespace

Eigen::Isometry3d CanonicalFrameOf(const TriangleMesh& mesh) {
  using Eigen::Matrix3d;
  // Moments of the volume, about the mean vertex (keeps the sums small).
  Vector3d origin = Vector3d::Zero();
  for (const Vector3d& v : mesh.vertices) origin += v;
  origin /= static_cast<double>(std::max<std::size_t>(1, mesh.vertices.size()));
  double volume = 0.0;
  Vector3d first = Vector3d::Zero();
  Matrix3d second = Matrix3d::Zero();
  for (const Vector3i& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t[0]] - origin, b = mesh.vertices[t[1]] - origin,
                   c = mesh.vertices[t[2]] - origin;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4.0;
    // Second moment of the tetrahedron (0, a, b, c): V / 20 (a a' + b b' + c c' + s s').
    second +=
        v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
  if (!(volume > 0.0) || !std::isfinite(volume)) {
    X_PC.translation() = origin;
    return X_PC;
  }
  const Vector3d centroid = first / volume;
  const Matrix3d spread = second - volume * centroid * centroid.transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(spread);
  const Vector3d lambda = eigen.eigenvalues();  // increasing
  const Matrix3d& Q = eigen.eigenvectors();
  const Vector3d p_PC = origin + centroid;
  auto offset = [&](const Vector3d& v) { return v - p_PC; };
  // The axis e pointing towards the first vertex farthest along +-e.
  auto signed_axis = [&](Vector3d e) {
    const int i =
        FirstFarthest(mesh, [&](const Vector3d& v) { return std::abs(e.dot(offset(v))); });
    if (i >= 0 && e.dot(offset(mesh.vertices[i])) < 0) e = -e;
    return e;
  };
  // The unit direction in the plane of u and w towards the first vertex farthest from it.
  auto in_plane = [&](const Vector3d& u, const Vector3d& w) {
    auto projected = [&](const Vector3d& v) {
      return Eigen::Vector2d(u.dot(offset(v)), w.dot(offset(v)));
    };
    const int i = FirstFarthest(mesh, [&](const Vector3d& v) { return projected(v).norm(); });
    if (i < 0) return u;
    const Eigen::Vector2d d = projected(mesh.vertices[i]).normalized();
    return Vector3d(d.x() * u + d.y() * w);
  };
  constexpr double kEqualSpread = 1e-6;  // relative to the largest: the axes are not defined
  const double tolerance = kEqualSpread * std::abs(lambda[2]);
  const bool equal01 = lambda[1] - lambda[0] <= tolerance;
  const bool equal12 = lambda[2] - lambda[1] <= tolerance;
  Vector3d x, y, z;
  if (!equal01 && !equal12) {
    x = signed_axis(Q.col(0));
    y = signed_axis(Q.col(1));
    z = x.cross(y);
  } else if (equal01 && !equal12) {
    z = signed_axis(Q.col(2));
    x = in_plane(Q.col(0), Q.col(1));
    y = z.cross(x);
  } else if (!equal01 && equal12) {
    x = signed_axis(Q.col(0));
    y = in_plane(Q.col(1), Q.col(2));
    z = x.cross(y);
  } else {
    const int i = FirstFarthest(mesh, [&](const Vector3d& v) { return offset(v).norm(); });
    x = i >= 0 ? offset(mesh.vertices[i]).normalized() : Vector3d::UnitX();
    const Vector3d u = x.unitOrthogonal();
    y = in_plane(u, x.cross(u));
    z = x.cross(y);
  }
  // CAD parts have large flat faces whose normals are the natural cut directions, while a
  // hole or a chamfer tilts the principal axes slightly off them (an ASAP beam post: 0.03
  // degrees, 7 um across its 12.7 mm side), which makes every axis-aligned cut leave a
  // sliver along a face. So each axis is turned onto the area-weighted mean normal of the
  // faces within kSnapRad of it, when they cover kSnapAreaFraction of the surface: a
  // property of the shape alone, so the frame stays independent of the placement.
  constexpr double kSnapRad = 1.0 * kRadPerDeg;  // well under a chamfer or a draft angle
  constexpr double kSnapAreaFraction = 0.05;     // a face that matters to the shape
  double total_area = 0.0;
  for (const Vector3i& t : mesh.triangles) {
    total_area += (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                      .norm();
  }
  // `e` turned onto its faces' normal, kept perpendicular to `keep_normal_to` (unit or zero).
  auto snapped = [&](const Vector3d& e, const Vector3d& keep_normal_to) {
    Vector3d sum = Vector3d::Zero();
    double area = 0.0;
    for (const Vector3i& t : mesh.triangles) {
      const Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                             .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      const double length = n.norm();
      if (!(length > 0.0)) continue;
      const double c = e.dot(n) / length;
      if (std::abs(c) < std::cos(kSnapRad)) continue;
      sum += c > 0 ? n : Vector3d(-n);
      area += length;
    }
    if (!(area >= kSnapAreaFraction * total_area)) return e;
    sum -= keep_normal_to.dot(sum) * keep_normal_to;
    return sum.norm() > 0.0 ? Vector3d(sum.normalized()) : e;
  };
  x = snapped(x.normalized(), Vector3d::Zero());
  y = snapped((y - x.dot(y) * x).normalized(), x);
  Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = R.col(0).cross(R.col(1));
  X_PC.linear() = R;
  X_PC.translation() = p_PC;
  return X_PC;
}

}  // namespace asmv::parts
