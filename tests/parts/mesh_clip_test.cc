#include "parts/mesh_clip.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "parts/mesh_check.h"
#include "parts/mesh_import.h"
#include "parts/shapes.h"
#include "tests/test_support.h"

namespace asmv::parts::internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kVolumeRelTolerance = 1e-9;  // rounding of a few hundred tetrahedra
constexpr double kPlaneTolerance = 1e-12;     // coplanarity of exactly built faces (m)
constexpr double kMovedVolumeRelTolerance = 1e-7;  // moved coordinates rounded to 1e-16 m

// Area of a regular n-gon of circumradius r: (n/2) r^2 sin(2 pi / n).
double NGonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * M_PI / n); }

void ExpectClosedAndOutward(const TriangleMesh& mesh) {
  const MeshReport report = CheckMesh(mesh);
  EXPECT_TRUE(report.closed) << FormatMeshReport(report, "mesh");
  EXPECT_TRUE(report.consistently_oriented) << FormatMeshReport(report, "mesh");
  EXPECT_GT(report.volume_m3, 0.0);
}

TEST(MeshClipTest, TubeCutAcrossItsAxisGivesTwoClosedTubes) {
  const int n = 32;
  const TriangleMesh tube = MakeTube(0.005, 0.01, 0.04, n);  // z from -0.02 to 0.02
  const ClipResult clip = ClipMesh(tube, Plane{Vector3d::UnitZ(), 0.005}, 1e-12, 100 * 1e-12);
  ExpectClosedAndOutward(clip.below);
  ExpectClosedAndOutward(clip.above);
  const double ring = NGonArea(0.01, n) - NGonArea(0.005, n);
  EXPECT_NEAR(MeshVolume(clip.below), ring * 0.025, kVolumeRelTolerance * ring * 0.025);
  EXPECT_NEAR(MeshVolume(clip.above), ring * 0.015, kVolumeRelTolerance * ring * 0.015);
}

TEST(MeshClipTest, MergeCoplanarFacesTurnsASubdividedBoxIntoTwelveTriangles) {
  // A 30 x 20 x 10 mm box extruded from a rectangle with 9 extra points on each side:
  // every extra vertex lies on a straight edge between two flat faces (top or bottom and
  // a wall), so a box is left: 8 vertices, 12 triangles, the same volume.
  Polygon2d outline;
  const std::vector<Vector2d> corners = {{0, 0}, {0.03, 0}, {0.03, 0.02}, {0, 0.02}};
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k < 10; ++k)
      outline.push_back(corners[c] + 0.1 * k * (corners[(c + 1) % 4] - corners[c]));
  }
  TriangleMesh mesh = MakeExtrusion(outline, {}, 0.01);
  ASSERT_EQ(mesh.vertices.size(), 80u);
  EXPECT_EQ(MergeCoplanarFaces(mesh, kPlaneTolerance), 6);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  ExpectClosedAndOutward(mesh);
  EXPECT_NEAR(MeshVolume(mesh), 0.03 * 0.02 * 0.01, kVolumeRelTolerance * 6e-6);
}

TEST(MeshClipTest, MergeCoplanarFacesKeepsVerticesThatShapeTheMesh) {
  // A tube's vertices are corners of its curved wall: none can go.
  TriangleMesh tube = MakeTube(0.005, 0.01, 0.04, 24);
  const TriangleMesh before = tube;
  EXPECT_EQ(MergeCoplanarFaces(tube, kPlaneTolerance), 0);
  EXPECT_EQ(tube.vertices, before.vertices);
  EXPECT_EQ(tube.triangles, before.triangles);
}

TEST(MeshClipTest, RepeatedCutsStayClosedAndSmallAfterMerging) {
  // Cuts through a cylinder at several heights and angles, merging after each: each
  // piece stays closed with its volume, and the merged caps keep the triangle count
  // near that of a fresh prism (2 caps of n - 2 triangles, 2 n wall triangles) instead
  // of growing with the number of cuts.
  const int n = 48;
  TriangleMesh piece = MakeCylinder(0.01, 0.04, n);
  const double volume = MeshVolume(piece);
  double kept = volume;
  for (int cut = 0; cut < 6; ++cut) {
    const double angle = 0.3 * cut;
    const Vector3d normal = Vector3d(std::cos(angle), std::sin(angle), 0.2).normalized();
    const ClipResult clip = ClipMesh(piece, Plane{normal, 0.0005 * cut}, 1e-12, 100 * 1e-12);
    piece = clip.below;
    kept = MeshVolume(piece);
    MergeCoplanarFaces(piece, 1e-12);
    ExpectClosedAndOutward(piece);
    EXPECT_NEAR(MeshVolume(piece), kept, kVolumeRelTolerance * volume) << "cut " << cut;
  }
  EXPECT_LT(piece.triangles.size(), static_cast<std::size_t>(4 * n));
}

// The die-set punch (scenes/die-set/meshes/punch.stl, mm): a 48-gon shaft of circumradius
// 12.5 mm from z = 0 to 60 mm under a 48-gon head of 22.5 mm to z = 80 mm. The plane of the
// shoulder contains the head's underside (an annulus of in-plane triangles), which must
// close the head while the shaft gets a cap, whichever way up the punch is.
TEST(MeshClipTest, PlaneThroughAShoulderFaceGivesTwoClosedSteps) {
  // STL coordinates are single precision (relative 6e-8), so volumes agree to about 1e-7.
  constexpr double kStlVolumeRelTolerance = 1e-6;
  MeshImportOptions import;
  import.scale = 1e-3;
  const TriangleMesh punch =
      ImportMesh(testing::SourceDir() + "/scenes/die-set/meshes/punch.stl", import).mesh;
  const double shaft = NGonArea(0.0125, 48) * 0.06, head = NGonArea(0.0225, 48) * 0.02;
  for (const double up : {1.0, -1.0}) {
    // up = -1: turned half a turn about x (y and z negated), the shoulder at z = -60 mm.
    Eigen::Isometry3d X_QP = Eigen::Isometry3d::Identity();
    X_QP.linear() = Vector3d(1.0, up, up).asDiagonal();
    const ClipResult clip = ClipMesh(TransformMesh(X_QP, punch),
                                     Plane{Vector3d::UnitZ(), up * 0.06}, 1e-10, 100 * 1e-10);
    ExpectClosedAndOutward(clip.below);
    ExpectClosedAndOutward(clip.above);
    const TriangleMesh& shaft_side = up > 0.0 ? clip.below : clip.above;
    const TriangleMesh& head_side = up > 0.0 ? clip.above : clip.below;
    EXPECT_NEAR(MeshVolume(shaft_side), shaft, kStlVolumeRelTolerance * shaft) << "up " << up;
    EXPECT_NEAR(MeshVolume(head_side), head, kStlVolumeRelTolerance * head) << "up " << up;
  }
}

// A 10 mm cube whose wall y = 0 passes through the midpoint M of its vertical edge A-B,
// with the sliver triangle (A, M, B) (zero area) closing it against the wall x = 0, which
// uses A-B itself. Cut at M's height, the cut point of A-B falls on M: kept apart, the two
// are one place held by two vertices, and the caps' loops touch themselves there.
TEST(MeshClipTest, SliverAcrossThePlaneLeavesNoTwoVerticesAtOnePlace) {
  const double s = 0.01;
  TriangleMesh cube;
  // 0 A, 1-3 bottom corners, 4 B (above A), 5-7 top corners, 8 M (midpoint of A-B).
  cube.vertices = {{0, 0, 0}, {s, 0, 0}, {s, s, 0}, {0, s, 0}, {0, 0, s},
                   {s, 0, s}, {s, s, s}, {0, s, s}, {0, 0, s / 2}};
  cube.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {1, 2, 6},
                    {1, 6, 5}, {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3},
                    {0, 1, 8}, {8, 1, 5}, {8, 5, 4}, {0, 8, 4}};
  ExpectClosedAndOutward(cube);
  const ClipResult clip =
      ClipMesh(cube, Plane{Vector3d::UnitZ(), s / 2}, kPlaneTolerance, 100 * kPlaneTolerance);
  const double half = 0.5 * s * s * s;
  for (const TriangleMesh* side : {&clip.below, &clip.above}) {
    ExpectClosedAndOutward(*side);
    EXPECT_NEAR(MeshVolume(*side), half, kVolumeRelTolerance * half);
    for (std::size_t i = 0; i < side->vertices.size(); ++i) {
      for (std::size_t j = i + 1; j < side->vertices.size(); ++j) {
        EXPECT_NE(side->vertices[i], side->vertices[j]) << "vertices " << i << " and " << j;
      }
    }
  }
}

// Cuts lying along faces of CAD-like prisms: the faces in the cut plane must end up on
// the side they bound (each side's cap covers them), both sides closed, and the volumes
// those of the prisms' two halves (areas of the profile's parts times the 10 mm depth).
// Each case is checked as built and moved (turned about a skew axis and translated), where
// the plane's vertices lie within the tolerance of it instead of exactly on it.
struct FaceCut {
  const char* name;
  Polygon2d outline;
  Plane plane;  // in the profile's frame (the prism along z from 0 to 10 mm)
  double below_area_mm2, above_area_mm2;
};

void ExpectFaceCutClosed(const FaceCut& c) {
  constexpr double kMovedPlaneTolerance = 1e-9;  // rounding of moved coordinates (m)
  const TriangleMesh prism = MakeExtrusion(c.outline, {}, 0.01);
  Eigen::Isometry3d X_QP = Eigen::Isometry3d::Identity();
  for (const bool moved : {false, true}) {
    if (moved) {
      X_QP.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
      X_QP.translation() = Vector3d(0.3, -1.2, 2.5);
    }
    const Plane plane{X_QP.linear() * c.plane.normal,
                      c.plane.offset + (X_QP.linear() * c.plane.normal).dot(X_QP.translation())};
    const double tolerance = moved ? kMovedPlaneTolerance : kPlaneTolerance;
    const ClipResult clip = ClipMesh(TransformMesh(X_QP, prism), plane, tolerance, 100 * tolerance);
    SCOPED_TRACE(std::string(c.name) + (moved ? ", moved" : ", as built"));
    ExpectClosedAndOutward(clip.below);
    ExpectClosedAndOutward(clip.above);
    const double below = c.below_area_mm2 * 1e-6 * 0.01, above = c.above_area_mm2 * 1e-6 * 0.01;
    EXPECT_NEAR(MeshVolume(clip.below), below, kMovedVolumeRelTolerance * below);
    EXPECT_NEAR(MeshVolume(clip.above), above, kMovedVolumeRelTolerance * above);
  }
}

// An L-shaped step (20 x 10 mm foot, 10 x 10 mm riser on its left half): cut along the
// step's tread (y = 10 mm, which the tread lies in), and along the riser's face (x = 10 mm).
TEST(MeshClipTest, CutAlongTheFaceOfAStepClosesBothSides) {
  const Polygon2d step = {{0, 0}, {0.02, 0}, {0.02, 0.01}, {0.01, 0.01}, {0.01, 0.02}, {0, 0.02}};
  ExpectFaceCutClosed({"tread", step, Plane{Vector3d::UnitY(), 0.01}, 200, 100});
  ExpectFaceCutClosed({"riser", step, Plane{Vector3d::UnitX(), 0.01}, 200, 100});
}

// A 30 x 20 mm block with a 10 mm wide, 10 mm deep slot from its top: cut along the slot's
// floor (y = 10 mm), the floor in the plane between the two prongs; and along a slot wall.
TEST(MeshClipTest, CutAlongTheFloorOfASlotClosesBothSides) {
  const Polygon2d slot = {{0, 0},       {0.03, 0},    {0.03, 0.02}, {0.02, 0.02},
                          {0.02, 0.01}, {0.01, 0.01}, {0.01, 0.02}, {0, 0.02}};
  ExpectFaceCutClosed({"floor", slot, Plane{Vector3d::UnitY(), 0.01}, 300, 200});
  ExpectFaceCutClosed({"wall", slot, Plane{Vector3d::UnitX(), 0.01}, 200, 300});
}

// Two slots whose floors lie in one plane, with a tread of the outline in it too (a comb):
// the cross-section is three strips and the faces in the plane are four.
TEST(MeshClipTest, CutAlongSeveralCoplanarFacesClosesBothSides) {
  const Polygon2d comb = {{0, 0},       {0.05, 0},    {0.05, 0.01}, {0.04, 0.01},
                          {0.04, 0.02}, {0.03, 0.02}, {0.03, 0.01}, {0.02, 0.01},
                          {0.02, 0.02}, {0.01, 0.02}, {0.01, 0.01}, {0, 0.01}};
  // Below y = 10 mm: 50 x 10 mm; above: two 10 x 10 mm teeth.
  ExpectFaceCutClosed({"comb", comb, Plane{Vector3d::UnitY(), 0.01}, 500, 200});
}

// A CAD face is flat only to its export's rounding: the slot's floor here lies 50 nm above
// the plane of the cut (y = 10 mm). Within the flat tolerance (1 um) its vertices are on
// the plane and moved onto it, so the prongs come out as the two 10 x 10 mm teeth they are
// and the block as its 30 x 10 mm foot (taken as off the plane, they would keep a 50 nm
// slab under the floor, one piece with the prongs). The sides add up to the moved mesh.
TEST(MeshClipTest, FaceJustOffThePlaneIsTakenAsInIt) {
  constexpr double kFlatTolerance = 1e-6;  // m: CAD flatness, as the decomposition uses
  constexpr double kOff = 50e-9;           // m: the floor above the plane
  const Polygon2d slot = {
      {0, 0},       {0.03, 0}, {0.03, 0.02}, {0.02, 0.02}, {0.02, 0.01 + kOff}, {0.01, 0.01 + kOff},
      {0.01, 0.02}, {0, 0.02}};
  const ClipResult clip = ClipMesh(MakeExtrusion(slot, {}, 0.01), Plane{Vector3d::UnitY(), 0.01},
                                   kFlatTolerance, kPlaneTolerance);
  ExpectClosedAndOutward(clip.below);
  ExpectClosedAndOutward(clip.above);
  const double below = 300e-6 * 0.01, above = 200e-6 * 0.01;
  EXPECT_NEAR(MeshVolume(clip.below), below, kMovedVolumeRelTolerance * below);
  EXPECT_NEAR(MeshVolume(clip.above), above, kMovedVolumeRelTolerance * above);
  EXPECT_NEAR(MeshVolume(clip.below) + MeshVolume(clip.above), clip.volume_m3,
              kVolumeRelTolerance * clip.volume_m3);
}

}  // namespace
}  // namespace asmv::parts::internal
