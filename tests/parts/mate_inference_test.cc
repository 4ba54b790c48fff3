#include "parts/mate_inference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "parts/mesh_import.h"
#include "parts/shapes.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::parts {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d At(double x, double y, double z) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(x, y, z);
  return X;
}

// Frame positions and axes are weighted means of exact samples: rounding only.
constexpr double kPositionTolerance_m = 1e-9;
constexpr double kAxisTolerance = 1e-9;

TEST(InferMatesTest, BoxOnABoxIsAPlanarMateAlongZWithTheFootprintArea) {
  // A 100 x 100 x 20 mm slab (z 0..20 mm) carries a 50 x 50 x 30 mm block standing on it
  // 10 mm right of its centre: contact is the block's whole bottom face, 50 x 50 mm =
  // 2.5e-3 m^2.
  const std::vector<TriangleMesh> meshes = {
      TransformMesh(At(0, 0, 0.01), MakeBox(Vector3d(0.1, 0.1, 0.02))),
      TransformMesh(At(0.01, 0, 0.035), MakeBox(Vector3d(0.05, 0.05, 0.03)))};
  MateInferenceOptions options;
  options.sample_spacing_m = 5e-4;
  const std::vector<InferredMate> mates = InferMates(meshes, options);
  ASSERT_EQ(mates.size(), 1u);
  const InferredMate& mate = mates[0];
  EXPECT_EQ(mate.kind, MateKind::kPlanar);
  EXPECT_EQ(mate.carrier, 0);
  EXPECT_EQ(mate.placed, 1);
  // The slab's sampled area stops at sub-triangles whose centroid is under the block: it
  // can fall short by at most the block's perimeter (0.2 m) times a sub-triangle's longest
  // edge (at most the spacing times sqrt(2): 0.71 mm), 1.4e-4 m^2; the block's own face is
  // wholly in contact, so the smaller of the two is never above 2.5e-3.
  constexpr double kAreaBound_m2 = 0.2 * 5e-4 * 1.4143;
  EXPECT_LE(mate.contact_area_m2, 2.5e-3 + 1e-12);
  EXPECT_GE(mate.contact_area_m2, 2.5e-3 - kAreaBound_m2);
  EXPECT_NEAR(mate.max_gap_m, 0, kPositionTolerance_m);
  EXPECT_TRUE(mate.X_AF.linear().col(2).isApprox(Vector3d::UnitZ(), kAxisTolerance));
  EXPECT_TRUE(mate.X_AF.linear().col(0).isApprox(Vector3d::UnitX(), kAxisTolerance));
  // Origin at the centre of the footprint, on the slab's top (the mean of samples spread
  // symmetrically over the footprint, to within the boundary's share of the slab side).
  EXPECT_NEAR(mate.X_AF.translation().z(), 0.02, kPositionTolerance_m);
  constexpr double kCentreTolerance_m = 1e-3;  // half the boundary strip, generously
  EXPECT_NEAR(mate.X_AF.translation().x(), 0.01, kCentreTolerance_m);
  EXPECT_NEAR(mate.X_AF.translation().y(), 0, kCentreTolerance_m);
}

TEST(InferMatesTest, BlockUnderTheOtherInTheListStillCarries) {
  // The same pair listed the other way round: the slab (index 1) carries.
  const std::vector<TriangleMesh> meshes = {
      TransformMesh(At(0.01, 0, 0.035), MakeBox(Vector3d(0.05, 0.05, 0.03))),
      TransformMesh(At(0, 0, 0.01), MakeBox(Vector3d(0.1, 0.1, 0.02)))};
  const std::vector<InferredMate> mates = InferMates(meshes);
  ASSERT_EQ(mates.size(), 1u);
  EXPECT_EQ(mates[0].carrier, 1);
  EXPECT_EQ(mates[0].placed, 0);
  EXPECT_TRUE(mates[0].X_AF.linear().col(2).isApprox(Vector3d::UnitZ(), kAxisTolerance));
}

TEST(InferMatesTest, PegInAHoleIsACoaxialMateOnTheHoleAxis) {
  // A 60 x 60 x 30 mm block (z 0..30 mm) with a through hole of radius 10 mm, 32-gon, whose
  // axis is the vertical line through (5, -3) mm; a 32-gon peg of radius 9.95 mm (0.05 mm
  // clearance), 60 mm long, in it from the block's bottom up. The peg's faces are parallel
  // to the hole's, 0.05 cos(pi/32) mm apart all round: contact over the hole's height,
  // 30 mm, and the peg's perimeter, 64 * 9.95 sin(pi/32) mm = 62.41 mm: 1.872e-3 m^2.
  const Eigen::Vector2d centre(0.005, -0.003);
  Polygon2d outline = {{-0.03, -0.03}, {0.03, -0.03}, {0.03, 0.03}, {-0.03, 0.03}};
  const TriangleMesh block = MakeExtrusion(outline, {MakeCirclePolygon(0.01, 32, centre)}, 0.03);
  const TriangleMesh peg =
      TransformMesh(At(centre.x(), centre.y(), 0.03), MakeCylinder(0.00995, 0.06, 32));
  MateInferenceOptions options;
  options.sample_spacing_m = 5e-4;
  const std::vector<InferredMate> mates = InferMates({block, peg}, options);
  ASSERT_EQ(mates.size(), 1u);
  const InferredMate& mate = mates[0];
  EXPECT_EQ(mate.kind, MateKind::kCoaxial);
  EXPECT_EQ(mate.carrier, 0);  // the block's centre of volume (z 15 mm) is below the peg's
  EXPECT_EQ(mate.placed, 1);
  const Vector3d z = mate.X_AF.linear().col(2);
  constexpr double kFitAxisTolerance = 1e-6;  // a least-squares fit over a 32-gon
  EXPECT_NEAR(z.z(), 1, kFitAxisTolerance);
  EXPECT_NEAR(mate.X_AF.translation().x(), centre.x(), 1e-6);
  EXPECT_NEAR(mate.X_AF.translation().y(), centre.y(), 1e-6);
  // Half-way up the contact, which spans the block's height.
  constexpr double kHeightTolerance_m = 5e-4;  // the sampled band ends within a spacing
  EXPECT_NEAR(mate.X_AF.translation().z(), 0.015, kHeightTolerance_m);
  const double perimeter = 64 * 0.00995 * std::sin(kPi / 32);
  // Sub-triangles of the peg's 60 mm faces straddle the block's top: the band may be off
  // by a sub-triangle's height (at most the spacing) times the perimeter.
  EXPECT_NEAR(mate.contact_area_m2, perimeter * 0.03, perimeter * 5e-4);
  // The clearance, measured between parallel faces.
  constexpr double kGapTolerance_m = 1e-9;
  EXPECT_NEAR(mate.max_gap_m, 0.00005 * std::cos(kPi / 32), kGapTolerance_m);
  // Between the peg's faces (apothem 9.95 cos(pi/32)) and the circle they are inscribed in.
  EXPECT_GT(mate.radius_m, 0.00995 * std::cos(kPi / 32) - 1e-9);
  EXPECT_LT(mate.radius_m, 0.01);
}

TEST(InferMatesTest, PartsFartherApartThanTheGapHaveNoMate) {
  // The block 1 mm above the slab: ten times the default 0.1 mm gap.
  const std::vector<TriangleMesh> meshes = {
      TransformMesh(At(0, 0, 0.01), MakeBox(Vector3d(0.1, 0.1, 0.02))),
      TransformMesh(At(0, 0, 0.036), MakeBox(Vector3d(0.05, 0.05, 0.03)))};
  EXPECT_TRUE(InferMates(meshes).empty());
}

// A 60 x 60 x 30 mm plate (z 0..30 mm) with a bore of radius 10 mm, and a shaft of radius
// 9.75 mm in it (0.25 mm radial clearance, more than the 0.1 mm contact gap) whose collar,
// radius 15 mm and 5 mm thick, rests on the plate's top. Both 64-gons with a vertex at +x,
// so their facets face each other in parallel, 0.25 cos(pi/64) mm apart.
std::vector<TriangleMesh> ShaftInBore(double shaft_radius_m) {
  const Polygon2d outline = {{-0.03, -0.03}, {0.03, -0.03}, {0.03, 0.03}, {-0.03, 0.03}};
  const TriangleMesh plate = MakeExtrusion(outline, {MakeCirclePolygon(0.01, 64)}, 0.03);
  const TriangleMesh shaft = MakeRevolvedProfile({{0, 0},
                                                  {shaft_radius_m, 0},
                                                  {shaft_radius_m, 0.03},
                                                  {0.015, 0.03},
                                                  {0.015, 0.035},
                                                  {0, 0.035}},
                                                 64);
  return {plate, shaft};
}

TEST(InferMatesTest, ShaftInABoreWithClearanceIsACoaxialFit) {
  MateInferenceOptions options;
  options.sample_spacing_m = 5e-4;
  const std::vector<InferredMate> mates = InferMates(ShaftInBore(0.00975), options);
  ASSERT_EQ(mates.size(), 1u);
  const InferredMate& mate = mates[0];
  EXPECT_EQ(mate.kind, MateKind::kCoaxial);
  EXPECT_TRUE(mate.clearance_fit);
  // The plate's centre of volume (z 15 mm) is below the shaft's: (pi 9.75^2 30 * 15 +
  // pi 15^2 5 * 32.5) / (pi 9.75^2 30 + pi 15^2 5) = 19.9 mm.
  EXPECT_EQ(mate.carrier, 0);
  EXPECT_EQ(mate.placed, 1);
  const Vector3d z = mate.X_AF.linear().col(2);
  constexpr double kFitAxisTolerance = 1e-6;  // least-squares fits over 64-gons
  EXPECT_NEAR(z.z(), 1, kFitAxisTolerance);
  constexpr double kFitCentreTolerance_m = 1e-6;  // the same fits, over a 10 mm radius
  EXPECT_NEAR(mate.X_AF.translation().x(), 0, kFitCentreTolerance_m);
  EXPECT_NEAR(mate.X_AF.translation().y(), 0, kFitCentreTolerance_m);
  // On the axis half-way up the bore (z 0..30 mm), to within a sampling spacing.
  constexpr double kSamplingSpacing_m = 5e-4;
  EXPECT_NEAR(mate.X_AF.translation().z(), 0.015, kSamplingSpacing_m);
  // Every sample of a 64-gon's facets lies between its apothem, R cos(pi/64), and R from the
  // axis: the radii within R (1 - cos(pi/64)) = 0.012 mm of 9.75 and 10 mm, the clearance
  // within the larger of the two, 0.012 mm, of 0.25 mm.
  const double polygon = 0.01 * (1 - std::cos(kPi / 64));
  EXPECT_NEAR(mate.radius_m, 0.00975, polygon);
  EXPECT_NEAR(mate.outer_radius_m, 0.01, polygon);
  EXPECT_NEAR(mate.clearance_m, 0.00025, polygon);
  constexpr double kOffsetTolerance_m = 1e-9;  // the same axis: rounding only
  EXPECT_NEAR(mate.axis_offset_m, 0, kOffsetTolerance_m);
  // Bands facing each other over the bore's height, 30 mm, around the shaft's 64-gon:
  // 128 * 9.75 sin(pi/64) mm * 30 mm = 1.838e-3 m^2, give or take a sub-triangle at the
  // band's ends (spacing times perimeter).
  const double perimeter = 128 * 0.00975 * std::sin(kPi / 64);
  EXPECT_NEAR(mate.fit_area_m2, perimeter * 0.03, 2 * perimeter * 5e-4);
  // The collar's underside on the plate's top is the contact within the gap: the annulus
  // between the bore (10 mm) and the collar (15 mm), at most pi (15^2 - 10^2) mm^2.
  EXPECT_GT(mate.contact_area_m2, 0);
  EXPECT_LE(mate.contact_area_m2, kPi * (0.015 * 0.015 - 0.01 * 0.01));
}

TEST(InferMatesTest, ShaftOneMillimetreInsideTheBoreIsNotAFit) {
  // The same plate and a shaft of radius 9 mm: 1 mm of clearance, above the 0.75 mm limit;
  // the collar still rests on the plate, so the pair is a planar mate along z.
  MateInferenceOptions options;
  options.sample_spacing_m = 5e-4;
  const std::vector<InferredMate> mates = InferMates(ShaftInBore(0.009), options);
  ASSERT_EQ(mates.size(), 1u);
  EXPECT_EQ(mates[0].kind, MateKind::kPlanar);
  EXPECT_FALSE(mates[0].clearance_fit);
}

TEST(InferMatesTest, FacesHalfAMillimetreApartAreNotAFit) {
  // The block 0.5 mm above the slab: within the fit clearance, but flat faces are not a
  // shaft in a bore and do not touch.
  const std::vector<TriangleMesh> meshes = {
      TransformMesh(At(0, 0, 0.01), MakeBox(Vector3d(0.1, 0.1, 0.02))),
      TransformMesh(At(0, 0, 0.0355), MakeBox(Vector3d(0.05, 0.05, 0.03)))};
  EXPECT_TRUE(InferMates(meshes).empty());
}

// reference/assembly_ground_truth.json: the IndustReal gears sit on shafts of the base at
// x ~ +0.051 (small), +0.020 (medium), -0.030 m (large), y = 0, all at the identity pose. The
// OBJs' vertices: bores of radius 5.0 mm, shafts of 4.5 mm (0.5 mm radial clearance).
TEST(InferMatesTest, EachIndustRealGearIsACoaxialFitOnItsShaft) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string dir =
      testing::SharedDataDir() + "/isaacgymenvs/assets/industreal/mesh/industreal_gears/";
  std::vector<TriangleMesh> meshes;
  for (const char* name : {"base", "small", "medium", "large"}) {
    meshes.push_back(ImportMesh(dir + "industreal_gear_" + name + ".obj").mesh);
  }
  const std::vector<InferredMate> mates = InferMates(meshes);
  ASSERT_EQ(mates.size(), 3u);  // the gears' teeth, 0.19 mm apart, are no mate
  const double shaft_x[] = {0.051, 0.020, -0.030};
  constexpr double kGroundTruthPlace_m = 1e-3;  // the ground truth's "x ~" digits
  constexpr double kAxisTolerance = 1e-3;       // fitted over a tessellated bore
  constexpr double kRadiusTolerance_m = 2e-5;   // the bores' and shafts' facets
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const InferredMate& mate = mates[k];
    EXPECT_EQ(mate.carrier, 0);
    EXPECT_EQ(mate.placed, k + 1);
    EXPECT_EQ(mate.kind, MateKind::kCoaxial);
    EXPECT_TRUE(mate.clearance_fit);
    EXPECT_NEAR(mate.X_AF.linear().col(2).z(), 1, kAxisTolerance);  // up the shaft
    EXPECT_NEAR(mate.X_AF.translation().x(), shaft_x[k], kGroundTruthPlace_m);
    EXPECT_NEAR(mate.X_AF.translation().y(), 0, kGroundTruthPlace_m);
    EXPECT_NEAR(mate.radius_m, 0.0045, kRadiusTolerance_m);
    EXPECT_NEAR(mate.outer_radius_m, 0.005, kRadiusTolerance_m);
    EXPECT_NEAR(mate.clearance_m, 0.0005, 2 * kRadiusTolerance_m);
    EXPECT_GT(mate.contact_area_m2, 0);  // the gear's face on the base's top
  }
}

}  // namespace
}  // namespace asmv::parts
