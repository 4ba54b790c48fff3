#include "parts/surface_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "parts/shapes.h"

namespace asmv::parts::internal {
namespace {

using Eigen::Vector3d;

// Distances are differences of exact coordinates: rounding only.
constexpr double kDistanceTolerance_m = 1e-12;

// The distance to the nearest triangle by trying every one (a second algorithm).
double BruteForceDistance(const TriangleMesh& mesh, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d q =
        ClosestPointOnTriangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    best = std::min(best, (q - p).norm());
  }
  return best;
}

TEST(TriangleTreeTest, NearestWithinADistanceFindsWhatTheFullSearchFindsOrNothing) {
  // A 32-gon tube, 40 mm long, radii 10 and 15 mm, and points on a grid around it.
  const TriangleMesh mesh = MakeTube(0.01, 0.015, 0.04, 32);
  const TriangleTree tree(mesh);
  int found = 0, missed = 0;
  for (double x = -0.03; x <= 0.03; x += 0.0075) {
    for (double z = -0.03; z <= 0.03; z += 0.0075) {
      const Vector3d p(x, 0.002, z);
      const TriangleTree::Hit full = tree.Nearest(p);
      EXPECT_NEAR(full.distance, BruteForceDistance(mesh, p), kDistanceTolerance_m);
      for (const double reach : {0.001, 0.005, 0.02}) {
        const TriangleTree::Hit near = tree.Nearest(p, reach);
        if (full.distance <= reach) {
          ++found;
          EXPECT_EQ(near.triangle, full.triangle);  // the same one, ties included
          EXPECT_EQ(near.distance, full.distance);
        } else {
          ++missed;
          EXPECT_EQ(near.triangle, -1);
          EXPECT_EQ(near.distance, std::numeric_limits<double>::infinity());
        }
      }
    }
  }
  EXPECT_GT(found, 0);  // both cases were met
  EXPECT_GT(missed, 0);
}

TEST(TriangleTreeTest, NearestAtExactlyTheDistanceCounts) {
  // The top face of a unit cube is 1.5 above (0, 0, 2).
  const TriangleMesh mesh = MakeBox(Vector3d(1, 1, 1));
  const TriangleTree tree(mesh);
  EXPECT_EQ(tree.Nearest(Vector3d(0, 0, 2), 1.5).distance, 1.5);
  EXPECT_EQ(tree.Nearest(Vector3d(0, 0, 2), 1.4).triangle, -1);
}

TEST(TriangleTreeTest, AnyBoxWithinAMargin) {
  // The cube's top face is at z = 0.5; a box from z = 0.625 to 0.75 over it is 0.125 away
  // (numbers exact in binary).
  const TriangleMesh mesh = MakeBox(Vector3d(1, 1, 1));
  const TriangleTree tree(mesh);
  const Vector3d lo(-0.125, -0.125, 0.625), hi(0.125, 0.125, 0.75);
  EXPECT_FALSE(tree.AnyBoxWithin(lo, hi, 0.0625));
  EXPECT_TRUE(tree.AnyBoxWithin(lo, hi, 0.125));
  // Beside the cube, 0.25 off its side at x = 0.5.
  EXPECT_FALSE(tree.AnyBoxWithin(Vector3d(0.75, 0, 0), Vector3d(0.875, 0.125, 0.125), 0.125));
  EXPECT_TRUE(tree.AnyBoxWithin(Vector3d(0.75, 0, 0), Vector3d(0.875, 0.125, 0.125), 0.25));
  const TriangleMesh empty;
  EXPECT_FALSE(TriangleTree(empty).AnyBoxWithin(lo, hi, 1.0));
}

}  // namespace
}  // namespace asmv::parts::internal
