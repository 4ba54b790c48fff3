#pragma once
// Internal to parts: unsigned distance from points to a triangle surface (bounding-volume
// tree), used by the convex decomposition to measure how far piece hulls reach beyond their
// pieces, and by mate inference to find where two parts' surfaces come near.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

#include "parts/convex_hull.h"
#include "parts/mesh.h"

namespace asmv::parts::internal {

/// A budget of elementary steps shared by the parts of one decomposition.
struct WorkBudget {
  std::int64_t limit = std::numeric_limits<std::int64_t>::max();
  std::int64_t used = 0;
  /// Spends `steps`; false once the budget is spent.
  bool Spend(std::int64_t steps = 1) {
    used = used > limit - steps ? limit + 1 : used + steps;
    return used <= limit;
  }
  bool exhausted() const { return used > limit; }
};

/// Closest point to `p` on the triangle (a, b, c) (any shape, degenerate included).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Axis-aligned bounding-box tree over a mesh's triangles for distance queries.
class TriangleTree {
 public:
  /// Keeps a reference to `mesh`, which must outlive the tree.
  explicit TriangleTree(const TriangleMesh& mesh);
  /// Distance (metres) from `p` to the nearest point of the surface.
  double Distance(const Eigen::Vector3d& p) const { return Nearest(p).distance; }
  struct Hit {
    double distance;
    int triangle;  ///< index into the mesh's triangles
  };
  /// The nearest triangle to `p` and the distance to it (-1 and infinity when empty).
  Hit Nearest(const Eigen::Vector3d& p) const {
    return Nearest(p, std::numeric_limits<double>::infinity());
  }
  /// The nearest triangle to `p` when it lies within `max_distance` (metres), else -1 and
  /// infinity; parts of the tree farther than that are not searched. Of triangles equally
  /// near, the one the unbounded search returns.
  Hit Nearest(const Eigen::Vector3d& p, double max_distance) const;
  /// Whether the bounding box of some triangle comes within `margin` (metres, per axis) of
  /// the box [lo, hi].
  bool AnyBoxWithin(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double margin) const;
  const TriangleMesh& mesh() const { return mesh_; }
  /// Nodes visited and triangles tested by Nearest since the last call (a measure of the
  /// work done; a tree is used by one thread).
  std::int64_t TakeVisits() const {
    const std::int64_t visits = visits_;
    visits_ = 0;
    return visits;
  }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0, count = 0;  // leaf: triangles order_[first, first + count)
    int left = -1, right = -1;
  };
  int Build(int first, int count);
  const TriangleMesh& mesh_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
  mutable std::int64_t visits_ = 0;
};

/// Largest distance from the surface of `hull` to the surface in `tree`, by
/// branch-and-bound over the hull triangles: a triangle is subdivided while an upper
/// bound of the distance on it (the 1-Lipschitz bound, or the largest corner distance to
/// one triangle of the surface; zero where the triangle lies inside a flat region of the
/// surface) exceeds the largest sampled value by more than `resolution_m`, down to
/// triangles of that size. The result is a sampled value; the true maximum exceeds it by
/// at most `resolution_m`. Stops early, with some value above `stop_above_m`, as soon as
/// one is found, or when `budget` (if given; one unit per refined triangle, tree node
/// visited and surface triangle tested) is spent.
double MaxDistanceFromHull(const ConvexHull& hull, const TriangleTree& tree,
                           double resolution_m,
                           double stop_above_m = std::numeric_limits<double>::infinity(),
                           WorkBudget* budget = nullptr);

}  // namespace asmv::parts::internal
