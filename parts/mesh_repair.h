#pragma once
// Repair of part meshes as CAD exports them. T-junctions, where a vertex of one face lies on
// an edge of its neighbour (a subdivided wall meeting an unsubdivided face), leave no
// visible gap but make a surface open: splitting the long edge's triangle at those vertices
// closes it without moving any vertex. RepairMesh adds welding, degenerate and duplicate
// triangles, non-manifold edges, orientation and hole filling, each step optional.

#include <Eigen/Core>
#include <cstddef>
#include <string>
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

namespace asmv::parts {

/// Steps of RepairMesh, each of which can be turned off. Lengths in metres.
struct MeshRepairOptions {
  /// Join vertices closer than `weld_tolerance_m` (each to the first vertex, in index
  /// order, within that distance).
  bool weld = true;
  double weld_tolerance_m = 1e-6;
  /// Drop triangles with two corners at one vertex (after welding), and triangles with
  /// the same three vertices as an earlier one (either orientation).
  bool drop_degenerate = true;
  /// Split every edge used by more than two triangles: its triangles are paired around the
  /// edge so that each pair bounds one solid wedge, and each pair past the first gets its
  /// own copies of the edge's vertices (two bodies touching along an edge become two).
  bool split_non_manifold = true;
  /// Flip triangles so that each shell is consistently oriented, outward (positive signed
  /// volume).
  bool orient = true;
  /// Close T-junctions (SplitTJunctions, tolerance `weld_tolerance_m`).
  bool split_t_junctions = true;
  /// Close each hole (a loop of open edges) of at most `max_hole_edges` edges by
  /// triangulating it; a larger hole is refused (MeshRepairReport::refused_holes).
  bool fill_holes = true;
  int max_hole_edges = 32;
};

/// A hole RepairMesh left open.
struct RefusedHole {
  int edges = 0;             ///< open edges around it
  double perimeter_m = 0.0;  ///< their total length
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  ///< mean of its vertices (mesh frame)
  bool closed_loop = true;  ///< false: the open edges do not form a loop (cannot be filled)
};

/// What RepairMesh did, step by step (counts refer to the step's input).
struct MeshRepairReport {
  std::size_t vertices_welded = 0;               ///< vertices joined to another
  std::size_t degenerate_triangles_dropped = 0;  ///< two corners at one vertex
  std::size_t duplicate_triangles_dropped = 0;   ///< same vertices as an earlier triangle
  std::size_t non_manifold_edges_split = 0;      ///< edges used by more than two triangles
  std::size_t vertices_added_by_split = 0;       ///< copies made by those splits
  std::size_t triangles_flipped = 0;             ///< to make orientation consistent, outward
  std::size_t t_junction_triangles_split = 0;    ///< SplitTJunctions' count
  std::size_t holes_filled = 0;
  std::size_t fill_triangles_added = 0;
  std::vector<RefusedHole> refused_holes;  ///< larger than max_hole_edges, or not a loop

  /// True when some step changed the mesh.
  bool changed() const;
};

/// The result of RepairMesh.
struct MeshRepair {
  TriangleMesh mesh;  ///< only the vertices its triangles use (CompactMesh)
  MeshRepairReport report;
};

/// Repairs the defects of meshes exported from CAD, in this order: weld, drop degenerate and
/// duplicate triangles, split non-manifold edges, close T-junctions, orient, fill holes
/// (each step as MeshRepairOptions says). Deterministic. A mesh that is closed and outward
/// comes back with the same triangles. Throws asmv::Error when a triangle indexes a vertex
/// that does not exist, a coordinate is not finite, or an option is out of range.
MeshRepair RepairMesh(const TriangleMesh& mesh, const MeshRepairOptions& options = {});

/// Readable lines, one per step that changed something ("welded 3 vertices within
/// 0.001 mm", ...) and one per refused hole (its size and place in millimetres), each
/// prefixed by `name`.
std::vector<std::string> DescribeRepair(const MeshRepairReport& report,
                                        const MeshRepairOptions& options, const std::string& name);

}  // namespace asmv::parts
