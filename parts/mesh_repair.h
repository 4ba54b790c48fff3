#pragma once
// Repair of the one defect of CAD exports that leaves no visible gap but makes a surface
// open: T-junctions, where a vertex of one face lies on an edge of its neighbour (a
// subdivided wall meeting an unsubdivided face). Splitting the long edge's triangle at those
// vertices closes the surface without moving any vertex.

#include <cstddef>
#include <utility>
#include <vector>

#include "parts/mesh.h"

namespace asmv::parts {

/// A boundary edge (used by one triangle only) with boundary vertices lying on it.
struct TJunction {
  int triangle = 0;          ///< the triangle that owns the edge
  int corner = 0;            ///< the edge runs from corner `corner` to corner `corner + 1`
  std::vector<int> on_edge;  ///< vertex indices strictly inside the edge, in order from its start
};

/// Boundary edges of `mesh` that have other boundary vertices within `tolerance_m` of them
/// (strictly between the endpoints). Sorted by triangle, then corner. This is what CheckMesh
/// counts and reports; SplitTJunctions below closes them.
std::vector<TJunction> FindTJunctions(const TriangleMesh& mesh, double tolerance_m = 1e-6);

/// Every use of a directed edge a -> b (vertex indices) of `mesh` that its triangles use
/// more often than the reverse edge b -> a, in triangle order, corner by corner. Empty when
/// every edge is matched by its reverse: the surface is closed and consistently oriented.
std::vector<std::pair<int, int>> OpenEdges(const TriangleMesh& mesh);

/// The result of SplitTJunctions.
struct TJunctionRepair {
  /// The input's vertices, in order, followed by the centroid of each split triangle; the
  /// split triangles replaced by their fans.
  TriangleMesh mesh;
  std::size_t split_triangles = 0;  ///< over all passes
};

/// Closes T-junctions: every triangle with an open edge (OpenEdges) on which endpoints of
/// other open edges lie, within `tolerance_m` and strictly between the edge's ends, becomes
/// a fan around its centroid through its corners and, along each of its open edges, those
/// vertices in order; the fan keeps the triangle's plane and orientation. All the edges of
/// a triangle are split in one pass; passes repeat while open edges are left and a pass
/// splits something, four at most. A mesh without open edges comes back unchanged. The
/// convex decomposition closes its input with this (tolerance 1e-7 of the bounding-box
/// diagonal). Throws asmv::Error when a triangle indexes a vertex that does not exist.
TJunctionRepair SplitTJunctions(TriangleMesh mesh, double tolerance_m = 1e-6);

}  // namespace asmv::parts
