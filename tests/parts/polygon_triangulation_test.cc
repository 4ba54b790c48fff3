#include "parts/polygon_triangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace asmv::parts::internal {
namespace {

using Eigen::Vector2d;

constexpr double kAreaRelTolerance = 1e-12;  // rounding of a few dozen cross products

double TriangleArea(const std::vector<Vector2d>& p, const Eigen::Vector3i& t) {
  const Vector2d ab = p[t[1]] - p[t[0]], ac = p[t[2]] - p[t[0]];
  return 0.5 * (ab.x() * ac.y() - ab.y() * ac.x());
}

// Each loop edge is used once by the triangles, each interior edge once each way, and
// every triangle is counter-clockwise.
void ExpectExactCover(const std::vector<Vector2d>& p, const std::vector<std::vector<int>>& loops,
                      const std::vector<Eigen::Vector3i>& triangles) {
  std::map<std::pair<int, int>, int> edges;
  for (const Eigen::Vector3i& t : triangles) {
    EXPECT_GT(TriangleArea(p, t), 0.0);
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  }
  std::map<std::pair<int, int>, int> boundary;
  for (const std::vector<int>& loop : loops) {
    for (std::size_t i = 0; i < loop.size(); ++i)
      ++boundary[{loop[i], loop[(i + 1) % loop.size()]}];
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1);
    const bool on_boundary = boundary.count(edge) > 0;
    EXPECT_EQ(edges.count({edge.second, edge.first}), on_boundary ? 0u : 1u);
  }
  for (const auto& [edge, count] : boundary) EXPECT_EQ(edges.count(edge), 1u);
}

std::vector<int> AddCircle(std::vector<Vector2d>& p, Vector2d centre, double r, int n, bool ccw) {
  std::vector<int> loop;
  for (int i = 0; i < n; ++i) {
    const double a = (ccw ? 1.0 : -1.0) * 2.0 * M_PI * i / n;
    loop.push_back(static_cast<int>(p.size()));
    p.push_back(centre + r * Vector2d(std::cos(a), std::sin(a)));
  }
  return loop;
}

TEST(PolygonTriangulationTest, PlateWithFiveHolesIsCoveredExactly) {
  // 150 x 100 plate, a centre hole and four corner holes; a polygon of V vertices with
  // H holes triangulates into V + 2 H - 2 triangles (Euler).
  std::vector<Vector2d> p = {{-75, -50}, {75, -50}, {75, 50}, {-75, 50}};
  std::vector<std::vector<int>> loops = {{0, 1, 2, 3}};
  const int n = 24;
  loops.push_back(AddCircle(p, {0, 0}, 10, n, false));
  for (const double x : {-55.0, 55.0}) {
    for (const double y : {-30.0, 30.0}) loops.push_back(AddCircle(p, {x, y}, 5, n, false));
  }
  const std::vector<Eigen::Vector3i> triangles = TriangulateLoops(p, loops);
  EXPECT_EQ(triangles.size(), p.size() + 2 * 5 - 2);
  double area = 0.0, expected = 0.0;
  for (const Eigen::Vector3i& t : triangles) area += TriangleArea(p, t);
  for (const std::vector<int>& loop : loops) expected += LoopArea(p, loop);
  EXPECT_NEAR(area, expected, kAreaRelTolerance * 15000.0);
  EXPECT_NEAR(expected, 15000.0 - 0.5 * n * std::sin(2.0 * M_PI / n) * (100.0 + 4.0 * 25.0),
              kAreaRelTolerance * 15000.0);
  ExpectExactCover(p, loops, triangles);
}

TEST(PolygonTriangulationTest, TwoOuterLoopsEachWithItsOwnHole) {
  std::vector<Vector2d> p;
  std::vector<std::vector<int>> loops;
  for (const double x : {0.0, 10.0}) {
    loops.push_back(AddCircle(p, {x, 0}, 4, 12, true));
    loops.push_back(AddCircle(p, {x + 1.0, 0}, 1, 8, false));
  }
  const std::vector<Eigen::Vector3i> triangles = TriangulateLoops(p, loops);
  EXPECT_EQ(triangles.size(), 2u * (12 + 8 + 2 - 2));
  ExpectExactCover(p, loops, triangles);
}

// A unit square as two triangles, then with a third facing backwards over one of them: the
// covered area counts it (1.5), the signed sum takes it off (0.5).
TEST(PolygonTriangulationTest, AreasOfCountBackwardsTrianglesEachWay) {
  const std::vector<Vector2d> p = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Eigen::Vector3i> triangles = {{0, 1, 2}, {0, 2, 3}};
  TriangleAreas areas = AreasOf(p, triangles);
  EXPECT_EQ(areas.covered, 1.0);
  EXPECT_EQ(areas.signed_sum, 1.0);
  triangles.emplace_back(0, 2, 1);
  areas = AreasOf(p, triangles);
  EXPECT_EQ(areas.covered, 1.5);
  EXPECT_EQ(areas.signed_sum, 0.5);
}

// A bow tie, corners (3, -2), (3, 2), (-1, -1), (-1, 1): its edges cross, its lobes of 8 and
// -4 give it a signed area of 4. The ear clipper's two triangles keep that sum, whichever
// diagonal it takes, and cover 12: the small lobe backwards.
TEST(PolygonTriangulationTest, LoopThatCrossesItselfFoldsAndOnlyTheCoveredAreaShowsIt) {
  const std::vector<Vector2d> p = {{3, -2}, {3, 2}, {-1, -1}, {-1, 1}};
  const std::vector<std::vector<int>> loops = {{0, 1, 2, 3}};
  ASSERT_EQ(LoopArea(p, loops[0]), 4.0);
  const std::vector<Eigen::Vector3i> triangles = TriangulateLoops(p, loops);
  ASSERT_EQ(triangles.size(), 2u);
  const TriangleAreas areas = AreasOf(p, triangles);
  EXPECT_NEAR(areas.signed_sum, 4.0, kAreaRelTolerance * 12.0);
  EXPECT_NEAR(areas.covered, 12.0, kAreaRelTolerance * 12.0);
}

}  // namespace
}  // namespace asmv::parts::internal
