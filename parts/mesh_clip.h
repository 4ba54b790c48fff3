#pragma once
// Internal to the convex decomposition: exact splitting of a closed triangle mesh by a
// plane, with the cut cross-section capped (polygon_triangulation.h) so that both sides
// stay closed.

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
  /// Volume of the mesh with its vertices on the plane moved onto it (m^3): what the two
  /// sides' volumes add up to.
  double volume_m3 = 0.0;
};

/// Splits the closed, outward-oriented `mesh` by `plane`. Vertices closer than
/// `on_plane_tolerance_m` to the plane count as lying on it and are moved onto it (so no
/// sliver triangles are made next to them, and both caps are flat; ClipResult::volume_m3
/// is the volume of the mesh so moved). Edges crossing the plane are split once (shared
/// by both triangles); points of the cross-section joined by an edge of at most `weld_m`,
/// or by an edge of a sliver triangle (its height within the tolerance), are one vertex
/// (the triangles that collapses are dropped), so no side has two vertices at one place.
/// Triangles in the plane are left out: each side's open boundary in the plane is closed
/// with a cap triangulated afresh from its loops, holes included (covering the faces in
/// the plane that bounded that side). Each side is closed when the input is (every
/// directed edge matched by its reverse), except where a loop of the cross-section has no
/// area (a fin, or two faces back to back): the triangulator leaves such a loop out and
/// the side is open there, for the caller to notice; and where the triangulation of a cap
/// would face a triangle backwards (folding the cap over itself), that cap is left out.
ClipResult ClipMesh(const TriangleMesh& mesh, const Plane& plane, double on_plane_tolerance_m,
                    double weld_m);

/// Re-triangulates the flat regions of the closed mesh (connected triangles within
/// `tolerance_m` of one plane, facing the same way) that contain a vertex no other face
/// needs: one inside a region, or one on a straight boundary between two regions. Such
/// vertices are dropped, so repeated cuts do not pile up long thin cap triangles.
/// Returns the number of regions re-triangulated. A region whose triangulation would face a
/// triangle backwards is left without triangles (the mesh open there). The caller checks
/// the result (volume, closedness) and keeps the input when it fails.
int MergeCoplanarFaces(TriangleMesh& mesh, double tolerance_m);

/// Signed volume of a closed mesh (m^3), positive when outward oriented.
double MeshVolume(const TriangleMesh& mesh);

}  // namespace asmv::parts::internal
