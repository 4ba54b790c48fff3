#pragma once
// Triangle meshes of parts, imported from the files users export from CAD.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace asmv::parts {

/// An indexed triangle mesh. Vertices in metres, in the frame the mesh is expressed in
/// (normally the part frame P). Triangles index `vertices`, counter-clockwise seen from
/// outside for a consistently oriented closed mesh.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

/// The mesh of `triangles` (indices into `vertices`) with only the vertices they use,
/// renumbered in the order the triangles first use them (triangle by triangle, corner by
/// corner). Every index must lie in [0, vertices.size()).
TriangleMesh CompactMesh(const std::vector<Eigen::Vector3d>& vertices,
                         std::vector<Eigen::Vector3i> triangles);

}  // namespace asmv::parts
