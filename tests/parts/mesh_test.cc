#include "parts/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "parts/mesh_internal.h"

namespace asmv::parts {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;
using ::testing::ElementsAre;

TEST(MeshTest, CompactMeshKeepsTheUsedVerticesInOrderOfFirstUse) {
  // Vertices 0..5 at x = index; the triangles use 4, 1, 5 and 5, 1, 2 (0 and 3 unused), so
  // by first use 4 -> 0, 1 -> 1, 5 -> 2, 2 -> 3.
  std::vector<Vector3d> vertices;
  for (int i = 0; i < 6; ++i) vertices.emplace_back(i, 0, 0);
  const TriangleMesh mesh = CompactMesh(vertices, {{4, 1, 5}, {5, 1, 2}});
  EXPECT_THAT(mesh.vertices, ElementsAre(Vector3d(4, 0, 0), Vector3d(1, 0, 0), Vector3d(5, 0, 0),
                                         Vector3d(2, 0, 0)));
  EXPECT_THAT(mesh.triangles, ElementsAre(Vector3i(0, 1, 2), Vector3i(2, 1, 3)));
}

TEST(MeshTest, CompactMeshOfNoTrianglesIsEmpty) {
  const TriangleMesh mesh = CompactMesh({Vector3d::Zero(), Vector3d::UnitX()}, {});
  EXPECT_TRUE(mesh.vertices.empty());
  EXPECT_TRUE(mesh.triangles.empty());
}

TEST(MeshInternalTest, DirectedEdgeKeysTellTheDirectionsApart) {
  EXPECT_NE(internal::DirectedEdgeKey(1, 2), internal::DirectedEdgeKey(2, 1));
  EXPECT_EQ(internal::DirectedEdgeKey(1, 2), (std::uint64_t{1} << 32) | 2);
}

TEST(MeshInternalTest, DisjointSetsRootIsTheSmallestElement) {
  // Joins 4-2, 5-4, 1-3 in that order: sets {2, 4, 5}, {1, 3}, {0}.
  internal::DisjointSets sets(6);
  sets.Join(4, 2);
  sets.Join(5, 4);
  sets.Join(1, 3);
  EXPECT_EQ(sets.Find(5), 2u);
  EXPECT_EQ(sets.Find(4), 2u);
  EXPECT_EQ(sets.Find(3), 1u);
  EXPECT_EQ(sets.Find(0), 0u);
  sets.Join(5, 3);  // {1, 2, 3, 4, 5}
  for (std::size_t i = 1; i < 6; ++i) EXPECT_EQ(sets.Find(i), 1u) << i;
}

}  // namespace
}  // namespace asmv::parts
