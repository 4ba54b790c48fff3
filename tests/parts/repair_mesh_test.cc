// RepairMesh on meshes broken on purpose: each expected count follows from how the mesh was
// broken (triangles removed, duplicated, flipped, an edge shared by two bodies).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "parts/mass_properties.h"
#include "parts/mesh_check.h"
#include "parts/mesh_repair.h"
#include "parts/shapes.h"
#include "tests/test_support.h"

namespace asmv::parts {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

MATCHER_P(LineWith, text, "") { return std::string(arg).find(text) != std::string::npos; }

// Volumes are sums of products of coordinates of about 0.1 m: rounding only.
constexpr double kVolumeTolerance_m3 = 1e-15;
const Eigen::Vector3d kBoxSize(0.1, 0.2, 0.3);
const double kBoxVolume = 0.1 * 0.2 * 0.3;

// Indices of the triangles whose three corners all have z == `z`.
std::vector<int> TrianglesAtHeight(const TriangleMesh& mesh, double z) {
  std::vector<int> found;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    bool all = true;
    for (int k = 0; k < 3; ++k) all = all && mesh.vertices[mesh.triangles[t][k]].z() == z;
    if (all) found.push_back(t);
  }
  return found;
}

void Remove(TriangleMesh& mesh, std::vector<int> triangles) {
  std::sort(triangles.rbegin(), triangles.rend());
  for (int t : triangles) mesh.triangles.erase(mesh.triangles.begin() + t);
}

void ExpectClosedSolid(const TriangleMesh& mesh, double volume_m3) {
  const MeshReport report = CheckMesh(mesh);
  EXPECT_TRUE(report.usable_for_dynamics()) << FormatMeshReport(report, "repaired");
  EXPECT_NEAR(report.volume_m3, volume_m3, kVolumeTolerance_m3);
}

TEST(RepairMeshTest, ClosedOutwardMeshComesBackUnchanged) {
  const TriangleMesh box = MakeBox(kBoxSize);
  const MeshRepair repair = RepairMesh(box);
  EXPECT_FALSE(repair.report.changed());
  EXPECT_TRUE(repair.report.refused_holes.empty());
  EXPECT_EQ(repair.mesh.triangles.size(), box.triangles.size());
  ExpectClosedSolid(repair.mesh, kBoxVolume);
  EXPECT_TRUE(DescribeRepair(repair.report, {}, "box").empty());
}

TEST(RepairMeshTest, OneTriangleRemovedIsFilledWithOne) {
  TriangleMesh box = MakeBox(kBoxSize);
  Remove(box, {TrianglesAtHeight(box, 0.15).front()});
  ASSERT_EQ(CheckMesh(box).boundary_edges, 3u);  // the removed triangle's three edges
  const MeshRepair repair = RepairMesh(box);
  EXPECT_EQ(repair.report.holes_filled, 1u);
  EXPECT_EQ(repair.report.fill_triangles_added, 1u);
  EXPECT_EQ(repair.report.triangles_flipped, 0u);
  ExpectClosedSolid(repair.mesh, kBoxVolume);
}

TEST(RepairMeshTest, FaceRemovedIsFilledWithTwoTriangles) {
  TriangleMesh box = MakeBox(kBoxSize);
  const std::vector<int> top = TrianglesAtHeight(box, 0.15);
  ASSERT_EQ(top.size(), 2u);
  Remove(box, top);
  // A square hole: 4 edges, triangulated with 4 - 2 triangles.
  const MeshRepair repair = RepairMesh(box);
  EXPECT_EQ(repair.report.holes_filled, 1u);
  EXPECT_EQ(repair.report.fill_triangles_added, 2u);
  ExpectClosedSolid(repair.mesh, kBoxVolume);
  EXPECT_THAT(DescribeRepair(repair.report, {}, "box.stl"),
              Contains(LineWith("box.stl: filled 1 holes with 2 triangles")));
}

// A 64-gon cylinder without its top cap: a 64-edge hole, over the default 32.
TEST(RepairMeshTest, HoleLargerThanTheLimitIsRefusedWithItsSizeAndPlace) {
  constexpr int kSegments = 64;
  constexpr double kRadius = 0.05, kLength = 0.1;
  TriangleMesh cylinder = MakeCylinder(kRadius, kLength, kSegments);
  Remove(cylinder, TrianglesAtHeight(cylinder, kLength / 2));
  const MeshRepair repair = RepairMesh(cylinder);
  EXPECT_EQ(repair.report.holes_filled, 0u);
  ASSERT_EQ(repair.report.refused_holes.size(), 1u);
  const RefusedHole& hole = repair.report.refused_holes[0];
  EXPECT_EQ(hole.edges, kSegments);
  // Perimeter of the inscribed 64-gon: 64 chords of 2 r sin(pi / 64).
  constexpr double kLengthTolerance_m = 1e-12;  // rounding of 64 chord lengths
  EXPECT_NEAR(hole.perimeter_m, kSegments * 2 * kRadius * std::sin(M_PI / kSegments), kLengthTolerance_m);
  EXPECT_NEAR((hole.centre_m - Eigen::Vector3d(0, 0, kLength / 2)).norm(), 0, kLengthTolerance_m);
  EXPECT_FALSE(CheckMesh(repair.mesh).closed);
  EXPECT_THAT(DescribeRepair(repair.report, {}, "cyl.stl"),
              Contains(LineWith("did not fill a hole of 64 edges (perimeter 314 mm) around (0, 0, 50) mm: "
                                "more than 32 edges")));

  MeshRepairOptions options;
  options.max_hole_edges = kSegments;
  const MeshRepair filled = RepairMesh(cylinder, options);
  EXPECT_EQ(filled.report.holes_filled, 1u);
  EXPECT_EQ(filled.report.fill_triangles_added, kSegments - 2u);  // a convex 64-gon
  ExpectClosedSolid(filled.mesh, CheckMesh(MakeCylinder(kRadius, kLength, kSegments)).volume_m3);
}

// A hole whose edge, seen along its mean normal, crosses itself: the open base of a cone over
// a bow tie, corners (-1, 1), (-1, -1), (3, 2), (3, -2) cm, its two crossing edges at different
// heights. Either diagonal splits it into two triangles of about 8 and -4 cm^2: their sum is
// the loop's signed area, and the small lobe is covered backwards, a fill folded over itself.
// The hole is fanned around its centre instead (a triangle per edge, one vertex more).
TEST(RepairMeshTest, HoleWhoseEdgeCrossesItselfIsFannedNotFolded) {
  TriangleMesh cone;
  cone.vertices = {{-0.01, 0.01, 0.0},
                   {-0.01, -0.01, 0.0},
                   {0.03, 0.02, 0.004},
                   {0.03, -0.02, -0.004},
                   {0.01, 0.0, 0.1}};
  const int apex = 4;
  for (int i = 0; i < 4; ++i) cone.triangles.emplace_back(i, (i + 1) % 4, apex);
  const MeshRepair repair = RepairMesh(cone);
  EXPECT_EQ(repair.report.holes_filled, 1u);
  EXPECT_EQ(repair.report.fill_triangles_added, 4u);
  EXPECT_EQ(repair.mesh.vertices.size(), cone.vertices.size() + 1);
}

TEST(RepairMeshTest, DuplicatedTrianglesAreDropped) {
  TriangleMesh box = MakeBox(kBoxSize);
  // Three copies: two as they are, one with its corners rotated (same triangle).
  box.triangles.push_back(box.triangles[0]);
  box.triangles.push_back(box.triangles[5]);
  const Eigen::Vector3i t = box.triangles[7];
  box.triangles.emplace_back(t[1], t[2], t[0]);
  const MeshRepair repair = RepairMesh(box);
  EXPECT_EQ(repair.report.duplicate_triangles_dropped, 3u);
  EXPECT_EQ(repair.report.degenerate_triangles_dropped, 0u);
  ExpectClosedSolid(repair.mesh, kBoxVolume);
}

TEST(RepairMeshTest, DegenerateTrianglesAreDropped) {
  TriangleMesh box = MakeBox(kBoxSize);
  box.triangles.emplace_back(0, 0, 1);
  box.triangles.emplace_back(2, 3, 3);
  const MeshRepair repair = RepairMesh(box);
  EXPECT_EQ(repair.report.degenerate_triangles_dropped, 2u);
  ExpectClosedSolid(repair.mesh, kBoxVolume);
}

TEST(RepairMeshTest, FlippedTrianglesAreTurnedBack) {
  TriangleMesh box = MakeBox(kBoxSize);
  for (int t : {0, 4, 9}) std::swap(box.triangles[t][1], box.triangles[t][2]);
  ASSERT_FALSE(CheckMesh(box).consistently_oriented);
  const MeshRepair repair = RepairMesh(box);
  EXPECT_EQ(repair.report.triangles_flipped, 3u);
  ExpectClosedSolid(repair.mesh, kBoxVolume);
}

TEST(RepairMeshTest, InsideOutMeshIsTurnedOutward) {
  TriangleMesh box = MakeBox(kBoxSize);
  for (Eigen::Vector3i& t : box.triangles) std::swap(t[1], t[2]);
  const MeshRepair repair = RepairMesh(box);
  EXPECT_EQ(repair.report.triangles_flipped, box.triangles.size());
  ExpectClosedSolid(repair.mesh, kBoxVolume);
}

// Two boxes touching along one edge (a vertical edge of each, at x = 0.05, y = 0.1): once
// the two pairs of coincident vertices are welded, that edge has four triangles.
TEST(RepairMeshTest, EdgeSharedByTwoBodiesIsSplit) {
  TriangleMesh mesh = MakeBox(kBoxSize);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0);
  AppendMesh(TransformMesh(X, MakeBox(kBoxSize)), mesh);
  const MeshRepair repair = RepairMesh(mesh);
  EXPECT_EQ(repair.report.vertices_welded, 2u);
  EXPECT_EQ(repair.report.non_manifold_edges_split, 1u);
  EXPECT_EQ(repair.report.vertices_added_by_split, 2u);
  EXPECT_EQ(repair.report.triangles_flipped, 0u);
  EXPECT_EQ(repair.report.holes_filled, 0u);
  const MeshReport report = CheckMesh(repair.mesh);
  EXPECT_EQ(report.non_manifold_edges, 0u);
  EXPECT_EQ(report.shell_count, 2u);
  ExpectClosedSolid(repair.mesh, 2 * kBoxVolume);

  MeshRepairOptions no_split;
  no_split.split_non_manifold = false;
  EXPECT_EQ(CheckMesh(RepairMesh(mesh, no_split).mesh).non_manifold_edges, 1u);
}

// A triangle soup (three vertices of its own per triangle), each copy moved by up to
// 0.1 um: welding within 1 um joins 36 corners into the box's 8 vertices.
TEST(RepairMeshTest, SoupIsWeldedWithinTheTolerance) {
  const TriangleMesh box = MakeBox(kBoxSize);
  TriangleMesh soup;
  int moved = 0;
  for (const Eigen::Vector3i& t : box.triangles) {
    Eigen::Vector3i corners;
    for (int k = 0; k < 3; ++k) {
      corners[k] = static_cast<int>(soup.vertices.size());
      soup.vertices.push_back(box.vertices[t[k]] + Eigen::Vector3d(1e-7 * (moved++ % 2), 0, 0));
    }
    soup.triangles.push_back(corners);
  }
  const MeshRepair repair = RepairMesh(soup);
  EXPECT_EQ(repair.report.vertices_welded, 36u - 8u);
  EXPECT_EQ(repair.mesh.vertices.size(), 8u);
  // Each kept vertex is at most 0.1 um off: the volume changes by at most the surface area
  // (0.22 m^2) times that.
  EXPECT_NEAR(CheckMesh(repair.mesh).volume_m3, kBoxVolume, 0.22 * 1e-7);

  MeshRepairOptions no_weld;
  no_weld.weld = false;
  EXPECT_EQ(RepairMesh(soup, no_weld).report.vertices_welded, 0u);
  EXPECT_FALSE(CheckMesh(RepairMesh(soup, no_weld).mesh).closed);
}

TEST(RepairMeshTest, StepsTurnedOffLeaveTheirDefect) {
  TriangleMesh box = MakeBox(kBoxSize);
  box.triangles.push_back(box.triangles[0]);
  std::swap(box.triangles[3][1], box.triangles[3][2]);
  Remove(box, {TrianglesAtHeight(box, 0.15).front()});
  MeshRepairOptions off;
  off.drop_degenerate = off.split_non_manifold = off.orient = off.split_t_junctions =
      off.fill_holes = false;
  const MeshRepair repair = RepairMesh(box, off);
  EXPECT_FALSE(repair.report.changed());
  EXPECT_EQ(repair.mesh.triangles.size(), box.triangles.size());
}

TEST(RepairMeshTest, BadInputIsAnError) {
  TriangleMesh mesh = MakeBox(kBoxSize);
  mesh.triangles.emplace_back(0, 1, 99);
  asmv::testing::ExpectError([&] { RepairMesh(mesh); }, {"refers to vertex 99"});
  MeshRepairOptions options;
  options.max_hole_edges = 2;
  asmv::testing::ExpectError([&] { RepairMesh(MakeBox(kBoxSize), options); }, {"3 edges or more"});
}

}  // namespace
}  // namespace asmv::parts
