#include "parts/mesh_repair.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "parts/mesh_check.h"
#include "parts/shapes.h"

namespace asmv::parts {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;

MATCHER_P(LineWith, text, "") { return std::string(arg).find(text) != std::string::npos; }

// A 0.1 m cube whose +x face has an extra vertex m in the middle of its bottom edge, while
// the bottom face still uses the whole edge: a T-junction at m. Corner c has bits x=1,
// y=2, z=4; faces counter-clockwise from outside.
TriangleMesh CubeWithTJunction() {
  TriangleMesh mesh;
  for (int c = 0; c < 8; ++c) {
    mesh.vertices.emplace_back(0.1 * (c & 1), 0.1 * ((c >> 1) & 1), 0.1 * ((c >> 2) & 1));
  }
  mesh.vertices.emplace_back(0.1, 0.05, 0.0);          // m = 8, on the edge c1-c3
  mesh.triangles = {{0, 2, 3}, {0, 3, 1},              // -z: edge 3->1 passes through m
                    {4, 5, 7}, {4, 7, 6},              // +z
                    {0, 1, 5}, {0, 5, 4},              // -y
                    {2, 6, 7}, {2, 7, 3},              // +y
                    {0, 4, 6}, {0, 6, 2},              // -x
                    {1, 8, 5}, {8, 3, 7}, {8, 7, 5}};  // +x, fan through m
  return mesh;
}

TEST(MeshRepairTest, FindsTheVertexOnTheOpenEdge) {
  const TriangleMesh mesh = CubeWithTJunction();
  const MeshReport report = CheckMesh(mesh);
  EXPECT_EQ(report.boundary_edges, 3u);  // 3->1 below; 1-m and m-3 on the side
  EXPECT_EQ(report.t_junction_edges, 1u);
  EXPECT_THAT(report.warnings, Contains(LineWith("1 open edges have vertices lying on them")));
  const std::vector<TJunction> junctions = FindTJunctions(mesh);
  ASSERT_EQ(junctions.size(), 1u);
  EXPECT_EQ(junctions[0].triangle, 1);
  EXPECT_EQ(mesh.triangles[1][junctions[0].corner], 3);
  EXPECT_THAT(junctions[0].on_edge, ElementsAre(8));
}

TEST(MeshRepairTest, SplittingClosesTheCubeAndKeepsItsVolume) {
  const TJunctionRepair repair = SplitTJunctions(CubeWithTJunction());
  EXPECT_EQ(repair.split_edges, 1u);
  EXPECT_EQ(repair.added_triangles, 1u);
  EXPECT_EQ(repair.mesh.triangles.size(), 14u);
  EXPECT_EQ(repair.mesh.vertices.size(), 9u);
  const MeshReport report = CheckMesh(repair.mesh);
  EXPECT_TRUE(report.usable_for_dynamics()) << FormatMeshReport(report, "cube");
  EXPECT_NEAR(report.volume_m3, 1e-3, 1e-17);
  EXPECT_EQ(report.t_junction_edges, 0u);
}

TEST(MeshRepairTest, SeveralVerticesOnOneEdgeAndJunctionsOnTwoEdgesOfATriangle) {
  // Box with its +x face subdivided 4 x 4; the other faces keep their long edges, so the
  // bottom and top triangles each carry junctions on one or two edges.
  TriangleMesh mesh;
  const int k = 4;
  auto id = [&](int i, int j) { return 8 + i * (k + 1) + j; };  // +x face grid (y=i, z=j)
  for (int c = 0; c < 8; ++c) {
    mesh.vertices.emplace_back(0.1 * (c & 1), 0.1 * ((c >> 1) & 1), 0.1 * ((c >> 2) & 1));
  }
  for (int i = 0; i <= k; ++i) {
    for (int j = 0; j <= k; ++j) mesh.vertices.emplace_back(0.1, 0.1 * i / k, 0.1 * j / k);
  }
  // The grid's corners duplicate cube corners 1, 3, 5, 7: use the cube corners there.
  auto vertex = [&](int i, int j) {
    if (i == 0 && j == 0) return 1;
    if (i == k && j == 0) return 3;
    if (i == 0 && j == k) return 5;
    if (i == k && j == k) return 7;
    return id(i, j);
  };
  mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5},
                    {0, 5, 4}, {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}};
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      // Outward +x: counter-clockwise in (y, z).
      mesh.triangles.emplace_back(vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1));
      mesh.triangles.emplace_back(vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1));
    }
  }
  EXPECT_FALSE(CheckMesh(mesh).closed);
  const TJunctionRepair repair = SplitTJunctions(mesh);
  const MeshReport report = CheckMesh(repair.mesh);
  EXPECT_TRUE(report.usable_for_dynamics()) << FormatMeshReport(report, "box");
  EXPECT_NEAR(report.volume_m3, 1e-3, 1e-17);
  EXPECT_EQ(repair.split_edges, 4u);          // the four edges around the +x face
  EXPECT_EQ(repair.added_triangles, 4u * 3);  // three vertices inside each
}

TEST(MeshRepairTest, ClosedMeshComesBackUnchanged) {
  const TriangleMesh tube = MakeTube(0.01, 0.02, 0.03, 24);
  EXPECT_TRUE(FindTJunctions(tube).empty());
  const TJunctionRepair repair = SplitTJunctions(tube);
  EXPECT_EQ(repair.split_edges, 0u);
  EXPECT_EQ(repair.mesh.triangles, tube.triangles);
}

TEST(MeshRepairTest, RealHoleIsNotAJunction) {
  // An open box (one face missing) has boundary edges but nothing lying on them.
  TriangleMesh box = MakeBox({0.1, 0.1, 0.1});
  box.triangles.resize(10);
  EXPECT_TRUE(FindTJunctions(box).empty());
  EXPECT_FALSE(CheckMesh(SplitTJunctions(box).mesh).closed);
}

}  // namespace
}  // namespace asmv::parts
