#include "parts/round_features.h"

#include <gtest/gtest.h>

#include <cmath>

#include "parts/shapes.h"
#include "tools/base/constants.h"

namespace asmv::parts {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Axis fits and radii are area-weighted means of exact centroids: rounding only.
constexpr double kTolerance_m = 1e-9;

TEST(RoundFeaturesTest, AStepShaftHasTwoCylindersOutermostFirstAndABoreNone) {
  // A flange (radius 20 mm, z 0..5 mm) on a shaft (radius 8 mm, z 5..30 mm) with a bore of
  // 3 mm through both, 48 facets round, moved to (10, -5, 0) mm. Facets have their centroids
  // (2 v_k + v_k+1) / 3 and the like: at r sqrt(5 + 4 cos(2 pi / 48)) / 3 of the axis.
  const std::vector<Eigen::Vector2d> profile = {{0.003, 0},     {0.02, 0},     {0.02, 0.005},
                                                {0.008, 0.005}, {0.008, 0.03}, {0.003, 0.03}};
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(0.01, -0.005, 0);
  const TriangleMesh mesh = TransformMesh(X, MakeRevolvedProfile(profile, 48));
  // About x nothing goes all round at one radius; -z is z again and is skipped.
  const std::vector<RoundFeature> features =
      FindRoundFeatures(mesh, {Vector3d::UnitZ(), Vector3d::UnitX(), -Vector3d::UnitZ()});
  ASSERT_EQ(features.size(), 2u);
  const double share = std::sqrt(5 + 4 * std::cos(2 * kPi / 48)) / 3;
  const double radii[] = {0.02, 0.008};
  const double lo[] = {0, 0.005}, hi[] = {0.005, 0.03};
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(features[k].radius_m, radii[k] * share, kTolerance_m) << k;
    EXPECT_NEAR(features[k].max_radius_m, radii[k], kTolerance_m) << k;
    EXPECT_NEAR(features[k].lo_m, lo[k], kTolerance_m) << k;
    EXPECT_NEAR(features[k].hi_m, hi[k], kTolerance_m) << k;
    EXPECT_NEAR(features[k].point.x(), 0.01, kTolerance_m);
    EXPECT_NEAR(features[k].point.y(), -0.005, kTolerance_m);
    EXPECT_NEAR(std::abs(features[k].axis.z()), 1, kTolerance_m);
  }
}

TEST(RoundFeaturesTest, ABoxHasNoCylinder) {
  // Its four side faces spread around z, but their triangles' centroids are 18 degrees and
  // more off radial and cover four sectors only.
  const TriangleMesh box = MakeBox(Vector3d(0.04, 0.04, 0.02));
  EXPECT_TRUE(
      FindRoundFeatures(box, {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()}).empty());
}

TEST(RoundFeaturesTest, ALineThroughABoxEntersAndLeavesAtItsFaces) {
  // A 40 x 20 x 10 mm box about the origin; the line along x through (0, 3, 1) mm crosses its
  // faces at x = -20 and 20 mm, normals -x and +x.
  const TriangleMesh box = MakeBox(Vector3d(0.04, 0.02, 0.01));
  const auto crossing = CrossMesh(box, Vector3d(0, 0.003, 0.001), Vector3d::UnitX());
  ASSERT_TRUE(crossing.has_value());
  EXPECT_NEAR(crossing->t_min, -0.02, kTolerance_m);
  EXPECT_NEAR(crossing->t_max, 0.02, kTolerance_m);
  EXPECT_NEAR(crossing->n_min.x(), -1, kTolerance_m);
  EXPECT_NEAR(crossing->n_max.x(), 1, kTolerance_m);
  EXPECT_FALSE(CrossMesh(box, Vector3d(0, 0.05, 0), Vector3d::UnitX()).has_value());
}

}  // namespace
}  // namespace asmv::parts
