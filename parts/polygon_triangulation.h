#pragma once
// Internal to parts: triangulation of planar polygons with holes, shared by the extrusion
// caps (shapes.cc) and the cut cross-sections of the convex decomposition (mesh_clip.cc).
//
// Method: each hole is joined to its outer boundary by a bridge from the hole's
// rightmost vertex to a boundary vertex it can see (ray to +x, then the reflex vertex
// closest in angle to the ray), holes taken from right to left, and the resulting weakly
// simple polygon is ear-clipped. Near-degenerate input never makes it fail: with no
// clean ear left the most convex corner is clipped, so callers that need a guarantee
// check the result (AreasOf).

#include <Eigen/Core>
#include <vector>

namespace asmv::parts::internal {

/// Triangulates the polygons formed by `loops` (each a cyclic list of indices into
/// `points`): loops with positive signed area are outer boundaries, the others holes,
/// each hole inside the smallest outer boundary containing it (a hole inside none is
/// left out). Returns counter-clockwise triangles indexing `points` that use exactly the
/// loops' edges as their boundary.
std::vector<Eigen::Vector3i> TriangulateLoops(const std::vector<Eigen::Vector2d>& points,
                                              const std::vector<std::vector<int>>& loops);

/// Signed area of the loop (indices into `points`), positive when counter-clockwise.
double LoopArea(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& loop);

/// The areas of `triangles` (indices into `points`): `covered` adds their absolute areas,
/// `signed_sum` their signed ones. The triangles TriangulateLoops returns have the loops'
/// signed area as `signed_sum`, to rounding (their boundary is the loops' edges; a hole
/// inside no outer loop is left out), also when the ear clipper, stuck on a near-degenerate
/// or self-crossing loop, clipped a corner that was no ear and left a triangle facing
/// backwards: the result then folds over itself, and only `covered`, larger by twice what
/// faces backwards, shows it.
struct TriangleAreas {
  double covered = 0.0;
  double signed_sum = 0.0;
};
TriangleAreas AreasOf(const std::vector<Eigen::Vector2d>& points,
                      const std::vector<Eigen::Vector3i>& triangles);

}  // namespace asmv::parts::internal
