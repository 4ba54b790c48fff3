#include "parts/mate_inference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "parts/shapes.h"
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

}  // namespace
}  // namespace asmv::parts
