#pragma once
// Internal to the convex decomposition: exact splitting of a closed triangle mesh by a
// plane, with the cut cross-section capped so that both sides stay closed, and the
// triangulation of planar polygons with holes that the caps need.

#include <Eigen/Core>

#include <vector>

#include "parts/mesh.h"

namespace asmv::parts::internal {

/// The plane normal . x = offset (metres); `normal` has unit length. "Below" is the side
/// normal . x < offset.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

/// The two sides of a mesh split by a plane; either may be empty.
struct ClipResult {
  TriangleMesh below;
  TriangleMesh above;
};

/// Splits the closed, outward-oriented `mesh` by `plane`. Vertices closer than
/// `on_plane_tolerance_m` to the plane count as lying on it (so no sliver triangles are
/// made next to them). Edges crossing the plane are split once (shared by both
/// triangles), and each side's open boundary in the plane is closed with a cap
/// triangulated from its loops, holes included. Each side is closed when the input is
/// (every directed edge matched by its reverse).
ClipResult ClipMesh(const TriangleMesh& mesh, const Plane& plane, double on_plane_tolerance_m);

/// Triangulates the polygons formed by `loops` (each a cyclic list of indices into
/// `points`): loops with positive signed area are outer boundaries, the others holes,
/// each hole inside the smallest outer boundary containing it. Returns counter-clockwise
/// triangles indexing `points` that use exactly the loops' edges as their boundary.
std::vector<Eigen::Vector3i> TriangulateLoops(const std::vector<Eigen::Vector2d>& points,
                                              const std::vector<std::vector<int>>& loops);

/// Signed volume of a closed mesh (m^3), positive when outward oriented.
double MeshVolume(const TriangleMesh& mesh);

}  // namespace asmv::parts::internal
