#include "parts/shapes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "parts/mesh_check.h"
#include "parts/mesh_import.h"
#include "tools/base/error.h"
#include "tests/test_support.h"

namespace asmv::parts {
namespace {

using ::testing::HasSubstr;

// Volumes are sums of a few hundred tetrahedra of size ~0.1 m: relative rounding ~1e-14.
constexpr double kVolumeRelTolerance = 1e-12;
// STL stores float32 coordinates: relative error 2^-24 of a coordinate of at most 0.1 m.
constexpr double kFloatCoordinateTolerance = 1e-8;

// Area of a regular N-gon inscribed in a circle of radius r: N triangles of area
// r^2 sin(2 pi / N) / 2.
double NGonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n); }

void ExpectClosedAndOutward(const TriangleMesh& mesh) {
  const MeshReport report = CheckMesh(mesh);
  EXPECT_TRUE(report.closed) << FormatMeshReport(report, "mesh");
  EXPECT_TRUE(report.consistently_oriented) << FormatMeshReport(report, "mesh");
  EXPECT_GT(report.volume_m3, 0.0);
  EXPECT_TRUE(report.problems.empty()) << FormatMeshReport(report, "mesh");
  EXPECT_EQ(report.degenerate_triangles, 0u);
  EXPECT_EQ(report.shell_count, 1u);
}

TEST(ShapesTest, BoxHasTwelveTrianglesAndItsVolume) {
  const TriangleMesh box = MakeBox({0.2, 0.1, 0.05});
  ExpectClosedAndOutward(box);
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  const MeshReport report = CheckMesh(box);
  EXPECT_NEAR(report.volume_m3, 0.2 * 0.1 * 0.05, kVolumeRelTolerance * 1e-3);
  EXPECT_TRUE(report.min_corner_m.isApprox(Eigen::Vector3d(-0.1, -0.05, -0.025)));
  EXPECT_TRUE(report.max_corner_m.isApprox(Eigen::Vector3d(0.1, 0.05, 0.025)));
}

TEST(ShapesTest, CylinderIsAnInscribedNGonPrism) {
  const int n = 48;
  const TriangleMesh cylinder = MakeCylinder(0.03, 0.1, n);
  ExpectClosedAndOutward(cylinder);
  const MeshReport report = CheckMesh(cylinder);
  const double expected = NGonArea(0.03, n) * 0.1;
  EXPECT_NEAR(report.volume_m3, expected, kVolumeRelTolerance * expected);
  EXPECT_NEAR(report.max_corner_m.x(), 0.03, 1e-15);  // first vertex at +x on the circle
  EXPECT_NEAR(report.min_corner_m.z(), -0.05, 1e-15);
  EXPECT_NEAR(report.max_corner_m.z(), 0.05, 1e-15);
}

TEST(ShapesTest, TubeVolumeIsTheDifferenceOfTwoPrisms) {
  const int n = 36;
  const TriangleMesh tube = MakeTube(0.01, 0.015, 0.04, n);
  ExpectClosedAndOutward(tube);
  const double expected = (NGonArea(0.015, n) - NGonArea(0.01, n)) * 0.04;
  EXPECT_NEAR(CheckMesh(tube).volume_m3, expected, kVolumeRelTolerance * expected);
}

TEST(ShapesTest, ExtrusionWithHolesAndNotchIsClosed) {
  // A die holder: 120 x 80 mm plate with two round guide holes and a U notch cut in from
  // the front edge (a half-open hole).
  const Polygon2d outline = {{-0.06, -0.04}, {-0.01, -0.04}, {-0.01, 0.0}, {0.01, 0.0},
                             {0.01, -0.04},  {0.06, -0.04},  {0.06, 0.04}, {-0.06, 0.04}};
  const int n = 32;
  const std::vector<Polygon2d> holes = {MakeCirclePolygon(0.008, n, {-0.04, 0.02}),
                                        MakeCirclePolygon(0.008, n, {0.04, 0.02})};
  const TriangleMesh plate = MakeExtrusion(outline, holes, 0.02);
  ExpectClosedAndOutward(plate);
  // Outline area: 0.12 x 0.08 minus the 0.02 x 0.04 notch.
  const double area = 0.12 * 0.08 - 0.02 * 0.04 - 2.0 * NGonArea(0.008, n);
  EXPECT_NEAR(CheckMesh(plate).volume_m3, area * 0.02, kVolumeRelTolerance * area * 0.02);
}

TEST(ShapesTest, ExtrusionAcceptsClockwiseInputAndCounterClockwiseHoles) {
  Polygon2d outline = {{0, 0}, {0, 0.05}, {0.05, 0.05}, {0.05, 0}};           // clockwise
  Polygon2d hole = {{0.02, 0.02}, {0.03, 0.02}, {0.03, 0.03}, {0.02, 0.03}};  // ccw
  const TriangleMesh mesh = MakeExtrusion(outline, {hole}, 0.01);
  ExpectClosedAndOutward(mesh);
  const double expected = (0.05 * 0.05 - 0.01 * 0.01) * 0.01;
  EXPECT_NEAR(CheckMesh(mesh).volume_m3, expected, kVolumeRelTolerance * expected);
}

TEST(ShapesTest, ExtrusionWithManyHolesInARow) {
  // Holes whose rightmost vertices share a y coordinate stress the bridge search: each
  // hole's ray meets the previous hole.
  Polygon2d outline = {{0, 0}, {0.2, 0}, {0.2, 0.04}, {0, 0.04}};
  std::vector<Polygon2d> holes;
  for (int k = 0; k < 8; ++k)
    holes.push_back(MakeCirclePolygon(0.008, 24, {0.02 + 0.02 * k, 0.02}));
  const TriangleMesh mesh = MakeExtrusion(outline, holes, 0.01);
  ExpectClosedAndOutward(mesh);
  const double expected = (0.2 * 0.04 - 8 * NGonArea(0.008, 24)) * 0.01;
  EXPECT_NEAR(CheckMesh(mesh).volume_m3, expected, kVolumeRelTolerance * expected);
}

TEST(ShapesTest, ExtrusionWithCentreHoleAndFourCornerHoles) {
  // A 150 x 100 mm plate with a 10 mm-radius centre hole and four 5 mm-radius holes at
  // (+-55, +-30) mm: the corner holes' rays meet each other's and the centre hole's
  // bridges, which once made the cap fail.
  const Polygon2d outline = {{-0.075, -0.05}, {0.075, -0.05}, {0.075, 0.05}, {-0.075, 0.05}};
  for (const int n : {16, 32, 48, 64}) {
    std::vector<Polygon2d> holes = {MakeCirclePolygon(0.010, n)};
    for (const double x : {-0.055, 0.055}) {
      for (const double y : {-0.03, 0.03}) holes.push_back(MakeCirclePolygon(0.005, n, {x, y}));
    }
    const TriangleMesh plate = MakeExtrusion(outline, holes, 0.01);
    ExpectClosedAndOutward(plate);
    const double area = 0.15 * 0.10 - NGonArea(0.010, n) - 4.0 * NGonArea(0.005, n);
    EXPECT_NEAR(CheckMesh(plate).volume_m3, area * 0.01, kVolumeRelTolerance * area * 0.01)
        << n << " segments";
  }
}

TEST(ShapesTest, ExtrusionRejectsCrossingLoops) {
  const Polygon2d square = {{0, 0}, {0.05, 0}, {0.05, 0.05}, {0, 0.05}};
  try {
    // Two holes that overlap.
    MakeExtrusion(
        square,
        {MakeCirclePolygon(0.01, 16, {0.02, 0.025}), MakeCirclePolygon(0.01, 16, {0.03, 0.025})},
        0.01);
    FAIL() << "expected asmv::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("intersects itself or another loop"));
    EXPECT_THAT(e.what(), HasSubstr("hole 0"));
  }
  // A bow tie outline (self-intersecting).
  EXPECT_THROW(MakeExtrusion({{0, 0}, {0.05, 0.05}, {0.05, 0}, {0, 0.06}}, {}, 0.01), Error);
  // A hole crossing the outline.
  EXPECT_THROW(MakeExtrusion(square, {MakeCirclePolygon(0.01, 16, {0.05, 0.025})}, 0.01), Error);
}

TEST(ShapesTest, RevolvedSteppedShaftVolumeIsTheSumOfItsSteps) {
  // Guidepost: 10 mm radius for 60 mm, a 14 mm flange for 8 mm, 10 mm again for 20 mm.
  const int n = 40;
  const TriangleMesh shaft = MakeRevolvedProfile({{0, 0},
                                                  {0.01, 0},
                                                  {0.01, 0.06},
                                                  {0.014, 0.06},
                                                  {0.014, 0.068},
                                                  {0.01, 0.068},
                                                  {0.01, 0.088},
                                                  {0, 0.088}},
                                                 n);
  ExpectClosedAndOutward(shaft);
  const double expected = NGonArea(0.01, n) * (0.06 + 0.02) + NGonArea(0.014, n) * 0.008;
  EXPECT_NEAR(CheckMesh(shaft).volume_m3, expected, kVolumeRelTolerance * expected);
}

TEST(ShapesTest, RevolvedRingProfileIsAFlange) {
  const int n = 30;
  // Clockwise profile: the builder reorients it.
  const TriangleMesh ring =
      MakeRevolvedProfile({{0.02, 0.0}, {0.02, 0.005}, {0.04, 0.005}, {0.04, 0.0}}, n);
  ExpectClosedAndOutward(ring);
  const double expected = (NGonArea(0.04, n) - NGonArea(0.02, n)) * 0.005;
  EXPECT_NEAR(CheckMesh(ring).volume_m3, expected, kVolumeRelTolerance * expected);
}

TEST(ShapesTest, TransformAndAppendMakeTwoShells) {
  TriangleMesh mesh = MakeBox({0.01, 0.01, 0.01});
  Eigen::Isometry3d X_AB = Eigen::Isometry3d::Identity();
  X_AB.translation() = Eigen::Vector3d(0.1, 0, 0);
  X_AB.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  AppendMesh(TransformMesh(X_AB, MakeCylinder(0.005, 0.02, 16)), mesh);
  const MeshReport report = CheckMesh(mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_EQ(report.shell_count, 2u);
  const double expected = 1e-6 + NGonArea(0.005, 16) * 0.02;
  EXPECT_NEAR(report.volume_m3, expected, kVolumeRelTolerance * expected);
}

TEST(ShapesTest, InvalidArgumentsAreRejected) {
  EXPECT_THROW(MakeBox({0.1, 0.0, 0.1}), Error);
  EXPECT_THROW(MakeCylinder(0.01, 0.1, 2), Error);
  EXPECT_THROW(MakeTube(0.02, 0.01, 0.1, 16), Error);
  EXPECT_THROW(MakeExtrusion({{0, 0}, {1, 0}, {2, 0}}, {}, 0.1), Error);  // zero area
  EXPECT_THROW(MakeRevolvedProfile({{-0.01, 0}, {0.01, 0}, {0.01, 0.1}}, 16), Error);
  try {
    // A hole outside the outline cannot be bridged.
    MakeExtrusion({{0, 0}, {0.01, 0}, {0.01, 0.01}, {0, 0.01}},
                  {MakeCirclePolygon(0.001, 8, {0.05, 0.05})}, 0.01);
    FAIL() << "expected asmv::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("hole"));
  }
}

TEST(ShapesTest, BinaryStlRoundTrip) {
  const std::string path = asmv::testing::MakeTempDir() + "/tube.stl";
  const TriangleMesh tube = MakeTube(0.01, 0.015, 0.04, 24);
  WriteBinaryStl(tube, path);
  EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * tube.triangles.size());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const ImportedMesh imported = ImportMesh(path);
  EXPECT_TRUE(imported.warnings.empty());
  ASSERT_EQ(imported.mesh.vertices.size(), tube.vertices.size());
  ASSERT_EQ(imported.mesh.triangles.size(), tube.triangles.size());
  // The soup's vertices are joined back in first-use order; compare triangle by triangle.
  for (size_t t = 0; t < tube.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT((imported.mesh.vertices[imported.mesh.triangles[t][k]] -
                 tube.vertices[tube.triangles[t][k]])
                    .norm(),
                kFloatCoordinateTolerance)
          << "triangle " << t << " corner " << k << ": "
          << imported.mesh.vertices[imported.mesh.triangles[t][k]].transpose() << " vs "
          << tube.vertices[tube.triangles[t][k]].transpose();
    }
  }
  EXPECT_TRUE(CheckMesh(imported.mesh).usable_for_dynamics());
}

TEST(ShapesTest, AsciiStlRoundTrip) {
  const std::string path = asmv::testing::MakeTempDir() + "/box.stl";
  WriteAsciiStl(MakeBox({0.03, 0.02, 0.01}), path, "box");
  const ImportedMesh imported = ImportMesh(path);
  EXPECT_EQ(imported.mesh.vertices.size(), 8u);
  EXPECT_EQ(imported.mesh.triangles.size(), 12u);
  EXPECT_NEAR(CheckMesh(imported.mesh).volume_m3, 0.03 * 0.02 * 0.01, 1e-12);
}

TEST(ShapesTest, WriteToAMissingDirectoryNamesThePath) {
  const std::string path = asmv::testing::MakeTempDir() + "/no/such/dir/box.stl";
  try {
    WriteBinaryStl(MakeBox({0.01, 0.01, 0.01}), path);
    FAIL() << "expected asmv::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace asmv::parts
