#pragma once
// Builders of closed, outward-oriented triangle meshes (boxes, cylinders, tubes,
// extrusions, solids of revolution) and STL writers. They make test meshes and the
// meshes of the shipped scenes.
//
// Every builder returns a closed two-manifold mesh: each edge is shared by exactly two
// triangles, triangles are counter-clockwise seen from outside, and no vertex is
// duplicated. All lengths are metres. Builders throw asmv::Error for invalid arguments
// (non-positive sizes, too few segments, self-touching profiles they can detect).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "parts/mesh.h"

namespace asmv::parts {

/// A simple polygon in a plane: vertices in order (either orientation), last joined to
/// first, no repeated vertex. Metres.
using Polygon2d = std::vector<Eigen::Vector2d>;

/// Box with edge lengths `size_m` (x, y, z), centred at the origin, axis-aligned.
TriangleMesh MakeBox(const Eigen::Vector3d& size_m);

/// Solid cylinder of radius `radius_m` and length `length_m` along z, centred at the
/// origin. The round surface is a prism over a regular `segments`-gon inscribed in the
/// circle (vertices on the circle, the first at +x). `segments` >= 3.
TriangleMesh MakeCylinder(double radius_m, double length_m, int segments);

/// Hollow cylinder (tube) along z, centred at the origin: outer and inner surfaces are
/// prisms over regular `segments`-gons inscribed in circles of the two radii.
/// 0 < inner_radius_m < outer_radius_m.
TriangleMesh MakeTube(double inner_radius_m, double outer_radius_m, double length_m, int segments);

/// A regular `segments`-gon inscribed in the circle of `radius_m` about `center_m`, first
/// vertex at angle 0, counter-clockwise. Use it for round holes in MakeExtrusion.
Polygon2d MakeCirclePolygon(double radius_m, int segments,
                            const Eigen::Vector2d& center_m = Eigen::Vector2d::Zero());

/// Prism: the region inside `outline` and outside every polygon in `holes`, in the xy
/// plane, extruded from z = 0 to z = height_m. Holes must lie strictly inside the outline
/// and must not touch each other (a hole that opens to the edge is part of the outline).
/// The caps are triangulated by ear clipping.
TriangleMesh MakeExtrusion(const Polygon2d& outline, const std::vector<Polygon2d>& holes,
                           double height_m);

/// Solid of revolution about the z axis. `profile_rz` is a simple polygon in the (r, z)
/// half-plane, r >= 0 (metres); points with r == 0 lie on the axis, and the edges between
/// two such points are the axis itself (no surface). Each other edge sweeps a band of
/// `segments` quads (a fan where it meets the axis). Example, a stepped shaft:
/// {(0,0), (r1,0), (r1,h1), (r2,h1), (r2,h2), (0,h2)}. A profile off the axis gives a
/// ring (a flange or a tube).
TriangleMesh MakeRevolvedProfile(const std::vector<Eigen::Vector2d>& profile_rz, int segments);

/// The mesh with every vertex mapped by `X_AB`: input in frame B, result in frame A.
TriangleMesh TransformMesh(const Eigen::Isometry3d& X_AB, const TriangleMesh& mesh_B);

/// Appends `other` to `mesh` (vertices and re-indexed triangles; no vertex joining).
/// Two closed meshes that do not intersect give one closed mesh of two shells.
void AppendMesh(const TriangleMesh& other, TriangleMesh& mesh);

/// Writes `mesh` as binary STL (float32 coordinates, facet normals from the triangles)
/// to `path`, through a temporary file renamed at the end, so that a failed write leaves
/// no partial file. Coordinates are written in metres as they are. Throws asmv::Error
/// naming `path` when it cannot be written.
void WriteBinaryStl(const TriangleMesh& mesh, const std::string& path);

/// The bytes WriteBinaryStl writes (for writing several files all or nothing).
std::string BinaryStlBytes(const TriangleMesh& mesh);

/// Same as WriteBinaryStl in ASCII STL (`solid <solid_name>`, 9 significant digits).
void WriteAsciiStl(const TriangleMesh& mesh, const std::string& path,
                   const std::string& solid_name = "part");

}  // namespace asmv::parts
