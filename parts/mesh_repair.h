#pragma once
// Repair of the one defect of CAD exports that leaves no visible gap but makes a surface
// open: T-junctions, where a vertex of one face lies on an edge of its neighbour (a
// subdivided wall meeting an unsubdivided face). Splitting the long edge at those vertices
// closes the surface without moving any vertex.

#include <cstddef>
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
/// (strictly between the endpoints). Sorted by triangle, then corner.
std::vector<TJunction> FindTJunctions(const TriangleMesh& mesh, double tolerance_m = 1e-6);

/// The result of SplitTJunctions.
struct TJunctionRepair {
  TriangleMesh mesh;            ///< same vertices; T-junction triangles split into fans
  std::size_t split_edges = 0;  ///< edges split (over all passes)
  std::size_t added_triangles = 0;
};

/// Splits every T-junction edge of `mesh` at the vertices lying on it: the owning
/// triangle (a, b, c) with vertices v1..vk on a->b becomes (a, v1, c), (v1, v2, c), ...,
/// (vk, b, c), which keeps its orientation. Repeats until no edge is left to split (a
/// triangle may have T-junctions on several edges). Vertices are never moved or added;
/// a closed mesh comes back unchanged. `tolerance_m`: how far off the edge a vertex may
/// be and still lie on it (the default, 1 um, covers coordinates printed to 6 decimals).
TJunctionRepair SplitTJunctions(const TriangleMesh& mesh, double tolerance_m = 1e-6);

}  // namespace asmv::parts
