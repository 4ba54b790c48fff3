#include "parts/convex_hull.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace asmv::parts {
namespace {

using Eigen::Vector3d;

// Rounding of plane distances of unit-scale coordinates, far below the hull tolerance.
constexpr double kPlaneTolerance = 1e-9;
constexpr double kVolumeTolerance = 1e-12;  // relative, double rounding of a few sums

// Every point lies on or below every hull face (the hull contains the set, and each face
// is a supporting plane); every edge is shared by exactly two faces in opposite
// directions (a closed surface); Euler's V - E + F = 2.
void ExpectValidHull(const ConvexHull& hull, const std::vector<Vector3d>& points) {
  ASSERT_FALSE(hull.triangles.empty());
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Vector3d a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    const Vector3d n = (b - a).cross(c - a).normalized();
    for (const Vector3d& p : points) EXPECT_LE(n.dot(p - a), kPlaneTolerance);
  }
  std::map<std::pair<int, int>, int> edges;
  for (const Eigen::Vector3i& t : hull.triangles) {
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
  }
  const int v = static_cast<int>(hull.vertices.size());
  const int e = static_cast<int>(edges.size()) / 2;
  const int f = static_cast<int>(hull.triangles.size());
  EXPECT_EQ(v - e + f, 2);
}

TEST(ConvexHullTest, CubeWithCoplanarInteriorAndDuplicatePointsHasEightVertices) {
  std::vector<Vector3d> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // Points on faces, on edges, inside, and duplicates of corners.
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      points.emplace_back(i / 4.0, j / 4.0, 0.0);
      points.emplace_back(i / 4.0, 1.0, j / 4.0);
      points.emplace_back(0.5, i / 4.0, j / 4.0);
    }
  }
  points.push_back(points[3]);
  points.push_back(points[5]);
  const ConvexHull hull = ComputeConvexHull(points);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_NEAR(ConvexHullVolume(hull), 1.0, kVolumeTolerance);
  ExpectValidHull(hull, points);
}

TEST(ConvexHullTest, RandomPointsGiveAValidHullAndTheSameBitsTwice) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> points;
  for (int i = 0; i < 2000; ++i) points.emplace_back(u(random), u(random), u(random));
  const ConvexHull hull = ComputeConvexHull(points);
  ExpectValidHull(hull, points);
  const ConvexHull again = ComputeConvexHull(points);
  ASSERT_EQ(again.vertices.size(), hull.vertices.size());
  ASSERT_EQ(again.triangles, hull.triangles);
  for (std::size_t i = 0; i < hull.vertices.size(); ++i) EXPECT_EQ(again.vertices[i], hull.vertices[i]);
}

TEST(ConvexHullTest, PrismVolumeMatchesTheFormula) {
  // Regular 40-gon prism of circumradius 0.02 m, height 0.01 m, with its axis points:
  // volume = (n/2) r^2 sin(2 pi / n) h.
  const int n = 40;
  const double r = 0.02, h = 0.01;
  std::vector<Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    points.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    points.emplace_back(r * std::cos(a), r * std::sin(a), h);
    points.emplace_back(0.0, 0.0, h * i / n);
  }
  const ConvexHull hull = ComputeConvexHull(points);
  EXPECT_EQ(hull.vertices.size(), 2u * n);
  const double expected = 0.5 * n * r * r * std::sin(2.0 * M_PI / n) * h;
  EXPECT_NEAR(ConvexHullVolume(hull), expected, expected * kVolumeTolerance);
  ExpectValidHull(hull, points);
}

TEST(ConvexHullTest, FlatOrTooFewPointsGiveAnEmptyHull) {
  EXPECT_TRUE(ComputeConvexHull({}).triangles.empty());
  EXPECT_TRUE(ComputeConvexHull({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0)})
                  .triangles.empty());
  std::vector<Vector3d> flat;
  for (int i = 0; i < 50; ++i) flat.emplace_back(std::cos(i), std::sin(i), 0.25);
  const ConvexHull hull = ComputeConvexHull(flat);
  EXPECT_TRUE(hull.triangles.empty());
  EXPECT_EQ(ConvexHullVolume(hull), 0.0);
}

// SpansVolume against the hull it stands for, on sets from plainly solid to flat: random
// points in a box whose height shrinks from 1 to 1e-12 of its width (the hull's tolerance is
// 1e-8 of the diagonal, so the last ones are flat to it), also 5 to 20 tolerances high, where
// the hull is rebuilt at larger tolerances, with a few points and with hundreds, rotated so
// that no axis helps; then the degenerate cases above.
TEST(ConvexHullTest, SpansVolumeAgreesWithTheHull) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<double> heights;
  for (int e = 0; e <= 12; ++e) heights.push_back(std::pow(10.0, -e));
  const double tolerance = 1e-8 * std::sqrt(8.0);  // of the 2 x 2 x (about 0) box
  for (const double k : {5.0, 10.0, 20.0}) heights.push_back(k * tolerance);
  int solid = 0, flat = 0;
  for (const double height : heights) {
    for (const int count : {4, 5, 8, 13, 23, 200, 400}) {
      std::vector<Vector3d> points;
      for (int i = 0; i < count; ++i) {
        points.push_back(R * Vector3d(unit(random), unit(random), 0.5 * height * unit(random)));
      }
      const bool spans = !ComputeConvexHull(points).vertices.empty();
      EXPECT_EQ(SpansVolume(points), spans) << "height " << height << ", " << count << " points";
      (spans ? solid : flat) += 1;
    }
  }
  EXPECT_GT(solid, 0);  // both kinds were met
  EXPECT_GT(flat, 0);
  EXPECT_FALSE(SpansVolume({}));
  EXPECT_FALSE(SpansVolume({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0)}));
  EXPECT_TRUE(
      SpansVolume({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)}));
}

}  // namespace
}  // namespace asmv::parts
