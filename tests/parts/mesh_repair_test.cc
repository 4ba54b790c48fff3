#include "parts/mesh_repair.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "parts/mesh_check.h"
#include "parts/shapes.h"
#include "tests/test_support.h"

namespace asmv::parts {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::Pair;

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

TEST(MeshRepairTest, OpenEdgesAreTheUnmatchedDirectedEdgesInTriangleOrder) {
  // Triangle 1 (0, 3, 1) owns 3->1; the +x fan's triangles 10 and 11 own 1->8 and 8->3.
  EXPECT_THAT(OpenEdges(CubeWithTJunction()), ElementsAre(Pair(3, 1), Pair(1, 8), Pair(8, 3)));
  EXPECT_TRUE(OpenEdges(MakeTube(0.01, 0.02, 0.03, 24)).empty());
  // Two triangles using 0->1 the same way: each use is open (the reverse is never used).
  TriangleMesh twice;
  twice.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  twice.triangles = {{0, 1, 2}, {0, 1, 3}};
  const std::vector<std::pair<int, int>> open = OpenEdges(twice);
  EXPECT_EQ(std::count(open.begin(), open.end(), std::pair(0, 1)), 2);
}

TEST(MeshRepairTest, SplittingClosesTheCubeAndKeepsItsVolume) {
  const TriangleMesh input = CubeWithTJunction();
  const TJunctionRepair repair = SplitTJunctions(input);
  EXPECT_EQ(repair.split_triangles, 1u);
  // Triangle 1 (0, 3, 1), with m = 8 on its edge 3->1, becomes the polygon 0, 3, 8, 1 fanned
  // around its centroid, vertex 9 = (0 + 0.1 + 0.1, 0 + 0.1 + 0, 0) / 3, in its place.
  ASSERT_EQ(repair.mesh.vertices.size(), 10u);
  EXPECT_TRUE(repair.mesh.vertices[9].isApprox(Eigen::Vector3d(0.2, 0.1, 0.0) / 3.0));
  EXPECT_EQ(repair.mesh.vertices[9].z(), 0.0);  // in the face's plane exactly
  ASSERT_EQ(repair.mesh.triangles.size(), 13u - 1 + 4);
  const std::vector<Eigen::Vector3i> fan(repair.mesh.triangles.begin() + 1,
                                         repair.mesh.triangles.begin() + 5);
  EXPECT_THAT(fan, ElementsAre(Eigen::Vector3i(9, 0, 3), Eigen::Vector3i(9, 3, 8),
                               Eigen::Vector3i(9, 8, 1), Eigen::Vector3i(9, 1, 0)));
  const MeshReport report = CheckMesh(repair.mesh);
  EXPECT_TRUE(report.usable_for_dynamics()) << FormatMeshReport(report, "cube");
  EXPECT_NEAR(report.volume_m3, 1e-3, 1e-17);
  EXPECT_EQ(report.t_junction_edges, 0u);
}

TEST(MeshRepairTest, JunctionsOnTwoEdgesOfATriangleAreSplitInOnePass) {
  // The cube with a vertex in the middle of the top edge of its +x face (m = 8, on 5-7) and
  // of its -y face (n = 9, on 4-5), each of those faces fanned through it; the top
  // triangle (4, 5, 7) keeps both long edges.
  TriangleMesh mesh;
  for (int c = 0; c < 8; ++c) {
    mesh.vertices.emplace_back(0.1 * (c & 1), 0.1 * ((c >> 1) & 1), 0.1 * ((c >> 2) & 1));
  }
  mesh.vertices.emplace_back(0.1, 0.05, 0.1);          // m = 8
  mesh.vertices.emplace_back(0.05, 0.0, 0.1);          // n = 9
  mesh.triangles = {{0, 2, 3}, {0, 3, 1},              // -z
                    {4, 5, 7}, {4, 7, 6},              // +z: 4->5 passes n, 5->7 passes m
                    {0, 1, 5}, {0, 5, 9}, {0, 9, 4},   // -y, fan through n
                    {2, 6, 7}, {2, 7, 3},              // +y
                    {0, 4, 6}, {0, 6, 2},              // -x
                    {1, 3, 7}, {1, 7, 8}, {1, 8, 5}};  // +x, fan through m
  EXPECT_EQ(OpenEdges(mesh).size(), 6u);               // 4->5, 5->7 on top; 5->9, 9->4, 7->8, 8->5
  const TJunctionRepair repair = SplitTJunctions(mesh);
  // One triangle split into the polygon 4, n, 5, m, 7: five triangles around one centroid.
  EXPECT_EQ(repair.split_triangles, 1u);
  EXPECT_EQ(repair.mesh.vertices.size(), 11u);
  EXPECT_EQ(repair.mesh.triangles.size(), 14u - 1 + 5);
  const MeshReport report = CheckMesh(repair.mesh);
  EXPECT_TRUE(report.usable_for_dynamics()) << FormatMeshReport(report, "cube");
  EXPECT_NEAR(report.volume_m3, 1e-3, 1e-17);
}

TEST(MeshRepairTest, SeveralVerticesOnOneEdge) {
  // Box with its +x face subdivided 4 x 4; the other faces keep their long edges, so each
  // of the four triangles bordering the +x face has three vertices on that edge.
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
  // The four triangles on the edges around the +x face, each a fan of 3 + 3 triangles.
  EXPECT_EQ(repair.split_triangles, 4u);
  EXPECT_EQ(repair.mesh.vertices.size(), mesh.vertices.size() + 4);
  EXPECT_EQ(repair.mesh.triangles.size(), mesh.triangles.size() - 4 + 4 * 6);
}

TEST(MeshRepairTest, ClosedMeshComesBackUnchanged) {
  const TriangleMesh tube = MakeTube(0.01, 0.02, 0.03, 24);
  EXPECT_TRUE(FindTJunctions(tube).empty());
  const TJunctionRepair repair = SplitTJunctions(tube);
  EXPECT_EQ(repair.split_triangles, 0u);
  EXPECT_EQ(repair.mesh.triangles, tube.triangles);
  EXPECT_EQ(repair.mesh.vertices, tube.vertices);
}

TEST(MeshRepairTest, RealHoleIsNotAJunction) {
  // An open box (one face missing) has boundary edges but nothing lying on them.
  TriangleMesh box = MakeBox({0.1, 0.1, 0.1});
  box.triangles.resize(10);
  EXPECT_TRUE(FindTJunctions(box).empty());
  const TJunctionRepair repair = SplitTJunctions(box);
  EXPECT_EQ(repair.split_triangles, 0u);
  EXPECT_FALSE(CheckMesh(repair.mesh).closed);
}

TEST(MeshRepairTest, SplittingRefusesAnIndexOutOfRange) {
  TriangleMesh box = MakeBox({0.1, 0.1, 0.1});
  box.triangles[5][1] = 8;
  testing::ExpectError([&] { SplitTJunctions(box); },
                       {"triangle 5", "vertex 8", "there are 8 vertices"});
}

}  // namespace
}  // namespace asmv::parts
