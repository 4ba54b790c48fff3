#pragma once
// Convex hull of a 3D point set (quickhull), deterministic and tolerant of coplanar and
// duplicate points.

#include <Eigen/Core>

#include <vector>

namespace asmv::parts {

/// A closed convex polyhedron: `vertices` (a subset of the input points, in input order)
/// and outward triangles (counter-clockwise seen from outside) indexing them. Coplanar
/// faces are not merged. Metres, in the frame of the input points.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

/// Convex hull of `points`. A point closer than `tolerance_m` to the plane of a hull face
/// counts as lying on it and does not become a vertex, so coplanar, collinear and
/// duplicate points are handled; the result then differs from the exact hull by at most
/// about `tolerance_m`. `tolerance_m <= 0` picks 1e-8 of the bounding-box diagonal
/// (at least 1e-15 m). When the points span no volume (fewer than four points farther
/// than the tolerance from a common plane) the hull is empty (no vertices, no
/// triangles). Same input, same output bits.
ConvexHull ComputeConvexHull(const std::vector<Eigen::Vector3d>& points,
                             double tolerance_m = 0.0);

/// True when ComputeConvexHull(points) (default tolerance) is not empty: the points span a
/// volume. A few passes over the points (the hull's first simplex) unless they nearly lie on
/// one plane, where it builds the hull.
bool SpansVolume(const std::vector<Eigen::Vector3d>& points);

/// Volume enclosed by `hull` (m^3); 0 for an empty hull.
double ConvexHullVolume(const ConvexHull& hull);

}  // namespace asmv::parts
