#include "parts/mesh_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "parts/shapes.h"

namespace asmv::parts {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

MATCHER_P(LineWith, text, "") { return std::string(arg).find(text) != std::string::npos; }

// 0.1 m cube: volume 1e-3 m^3 exactly representable up to the rounding of eight corners.
constexpr double kVolumeTolerance = 1e-15;

TEST(MeshCheckTest, ClosedBoxHasNoProblems) {
  const MeshReport report = CheckMesh(MakeBox({0.1, 0.1, 0.1}));
  EXPECT_TRUE(report.finite);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_TRUE(report.usable_for_dynamics());
  EXPECT_TRUE(report.warnings.empty());
  EXPECT_EQ(report.vertex_count, 8u);
  EXPECT_EQ(report.triangle_count, 12u);
  EXPECT_EQ(report.shell_count, 1u);
  EXPECT_NEAR(report.volume_m3, 1e-3, kVolumeTolerance);
  EXPECT_NEAR(report.largest_size_m, 0.1, 1e-15);
}

TEST(MeshCheckTest, MissingTriangleLeavesThreeBoundaryEdges) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  mesh.triangles.pop_back();
  const MeshReport report = CheckMesh(mesh);
  EXPECT_FALSE(report.closed);
  EXPECT_EQ(report.boundary_edges, 3u);
  EXPECT_FALSE(report.usable_for_dynamics());
  EXPECT_THAT(report.problems, Contains(LineWith("not closed: 3 edges belong to one triangle")));
  // The volume of an open surface means nothing and is not judged.
  EXPECT_THAT(report.problems, Not(Contains(LineWith("volume"))));
}

TEST(MeshCheckTest, FlippedTriangleIsInconsistentlyOriented) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  std::swap(mesh.triangles[0][1], mesh.triangles[0][2]);
  const MeshReport report = CheckMesh(mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_FALSE(report.consistently_oriented);
  EXPECT_EQ(report.misoriented_edges, 3u);
  EXPECT_THAT(report.problems, Contains(LineWith("not consistently oriented")));
}

TEST(MeshCheckTest, InsideOutBoxHasNegativeVolume) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
  const MeshReport report = CheckMesh(mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_NEAR(report.volume_m3, -1e-3, kVolumeTolerance);
  EXPECT_THAT(report.problems, Contains(LineWith("inside out")));
}

TEST(MeshCheckTest, DuplicateTriangleIsReportedAndMakesEdgesNonManifold) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  const Eigen::Vector3i t = mesh.triangles[3];
  mesh.triangles.push_back({t[1], t[2], t[0]});  // same triangle, rotated indices
  const MeshReport report = CheckMesh(mesh);
  EXPECT_EQ(report.duplicate_triangles, 1u);
  EXPECT_EQ(report.non_manifold_edges, 3u);
  EXPECT_FALSE(report.closed);
  EXPECT_THAT(report.problems, Contains(LineWith("1 duplicate triangles")));
}

TEST(MeshCheckTest, DegenerateTrianglesAreWarnings) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  mesh.triangles.push_back({0, 0, 1});  // repeated vertex
  // A zero-area sliver: a vertex exactly on the middle of an edge of the box.
  mesh.vertices.push_back(0.5 * (mesh.vertices[0] + mesh.vertices[1]));
  const int m = static_cast<int>(mesh.vertices.size()) - 1;
  mesh.triangles.push_back({0, 1, m});
  const MeshReport report = CheckMesh(mesh);
  EXPECT_EQ(report.degenerate_triangles, 2u);
  EXPECT_THAT(report.warnings, Contains(LineWith("2 degenerate triangles")));
}

TEST(MeshCheckTest, NonFiniteVertexIsAProblem) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  mesh.vertices[5].y() = std::numeric_limits<double>::quiet_NaN();
  const MeshReport report = CheckMesh(mesh);
  EXPECT_FALSE(report.finite);
  EXPECT_EQ(report.non_finite_vertices, 1u);
  EXPECT_THAT(report.problems, Contains(LineWith("NaN or infinite")));
  // The bounding box comes from the finite vertices.
  EXPECT_NEAR(report.largest_size_m, 0.1, 1e-15);
}

TEST(MeshCheckTest, IndexOutOfRangeIsAProblem) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  mesh.triangles[0][2] = 8;
  const MeshReport report = CheckMesh(mesh);
  EXPECT_EQ(report.bad_indices, 1u);
  EXPECT_FALSE(report.finite);
  EXPECT_FALSE(report.closed);
}

TEST(MeshCheckTest, FlatTwoSidedSheetHasZeroVolume) {
  // Two triangles over the same three points, facing both ways: every edge is shared by
  // two triangles running it in opposite directions, yet nothing is enclosed.
  TriangleMesh sheet;
  sheet.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 1}};
  const MeshReport report = CheckMesh(sheet);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_THAT(report.problems, Contains(LineWith("zero volume")));
}

TEST(MeshCheckTest, ImplausibleSizesWarnAboutTheUnit) {
  const MeshReport huge = CheckMesh(MakeBox({12.0, 0.5, 0.5}));  // 12 m: millimetres?
  EXPECT_THAT(huge.warnings, Contains(LineWith("over 5 m")));
  EXPECT_TRUE(huge.usable_for_dynamics());
  const MeshReport tiny = CheckMesh(MakeBox({0.0005, 0.0005, 0.0002}));
  EXPECT_THAT(tiny.warnings, Contains(LineWith("under 0.001 m")));
  const MeshReport fine = CheckMesh(MakeBox({4.0, 0.002, 0.002}));
  EXPECT_TRUE(fine.warnings.empty());
}

TEST(MeshCheckTest, SeparateShellsAreCounted) {
  TriangleMesh mesh = MakeBox({0.01, 0.01, 0.01});
  Eigen::Isometry3d X(Eigen::Translation3d(0.05, 0, 0));
  AppendMesh(TransformMesh(X, MakeBox({0.01, 0.01, 0.01})), mesh);
  AppendMesh(TransformMesh(X * X, MakeBox({0.01, 0.01, 0.01})), mesh);
  const MeshReport report = CheckMesh(mesh);
  EXPECT_EQ(report.shell_count, 3u);
  EXPECT_TRUE(report.usable_for_dynamics());
  EXPECT_THAT(report.warnings, Contains(LineWith("3 separate shells")));
}

TEST(MeshCheckTest, EmptyMeshIsAProblem) {
  const MeshReport report = CheckMesh(TriangleMesh{});
  EXPECT_FALSE(report.closed);
  EXPECT_THAT(report.problems, Contains(LineWith("no triangles")));
}

TEST(MeshCheckTest, FormattedReportNamesTheMeshOnEveryLine) {
  TriangleMesh mesh = MakeBox({0.1, 0.1, 0.1});
  mesh.triangles.pop_back();
  const std::string text = FormatMeshReport(CheckMesh(mesh), "plate.stl");
  EXPECT_THAT(text, HasSubstr("plate.stl: 11 triangles, 8 vertices"));
  EXPECT_THAT(text, HasSubstr("plate.stl: error: not closed"));
  EXPECT_THAT(text, HasSubstr("open, consistently oriented (no volume)"));
  EXPECT_THAT(FormatMeshReport(CheckMesh(MakeBox({0.1, 0.1, 0.1})), "box"),
              HasSubstr("box: 12 triangles, 8 vertices, size 0.1 x 0.1 x 0.1 m, closed, "
                        "consistently oriented, volume 0.001 m^3"));
}

}  // namespace
}  // namespace asmv::parts
