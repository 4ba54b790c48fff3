#include "parts/mesh.h"

namespace asmv::parts {

TriangleMesh CompactMesh(const std::vector<Eigen::Vector3d>& vertices,
                         std::vector<Eigen::Vector3i> triangles) {
  TriangleMesh mesh;
  std::vector<int> renumbered(vertices.size(), -1);
  for (Eigen::Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      int& index = renumbered[t[k]];
      if (index < 0) {
        index = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(vertices[t[k]]);
      }
      t[k] = index;
    }
  }
  mesh.triangles = std::move(triangles);
  return mesh;
}

}  // namespace asmv::parts
