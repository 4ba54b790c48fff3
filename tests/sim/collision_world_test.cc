#include "sim/bullet/collision_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "parts/shapes.h"
#include "tools/base/error.h"

namespace asmv::sim {
namespace {

using ::testing::HasSubstr;

// Contact points of a convex cast lie on the surfaces met; a micrometre is far below any
// feature of these test shapes and far above double rounding at millimetre scale.
constexpr double kPointToleranceM = 1e-6;
// Penetration depths from Bullet's EPA on flat faces are exact to rounding in millimetres.
constexpr double kDepthToleranceM = 1e-6;
// A hit is reported where the body has gone the touch tolerance into the obstacle.
constexpr double kTouchM = SweepOptions{}.touch_tolerance_m;

Eigen::Isometry3d At(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

parts::BoxShape Box(double hx, double hy, double hz) {
  parts::BoxShape box;
  box.half_extents_m = Eigen::Vector3d(hx, hy, hz);
  return box;
}

// A straight path of `samples` poses from `from` to `to`, one second apart.
SweepRequest Path(BodyId body, const Eigen::Vector3d& from, const Eigen::Vector3d& to, int samples) {
  SweepRequest request;
  request.body = body;
  for (int k = 0; k < samples; ++k) {
    const double s = samples == 1 ? 0.0 : static_cast<double>(k) / (samples - 1);
    const Eigen::Vector3d p = from + s * (to - from);
    request.X_WB.push_back(At(p.x(), p.y(), p.z()));
    request.time_s.push_back(k);
  }
  return request;
}

// A 100 x 100 x 10 mm plate in z = [0, 10] mm with a 22 x 22 mm square hole in its middle.
parts::TriangleMesh PlateWithHole() {
  const parts::Polygon2d outline = {{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}};
  const parts::Polygon2d hole = {{-0.011, -0.011}, {0.011, -0.011}, {0.011, 0.011}, {-0.011, 0.011}};
  return parts::MakeExtrusion(outline, {hole}, 0.01);
}

TEST(CollisionWorldTest, BoxPassesThroughHoleWithClearance) {
  CollisionWorld world;
  world.AddObstacle("plate", PlateWithHole(), Eigen::Isometry3d::Identity());
  // A 20 x 20 mm peg in the 22 mm hole: 1 mm clearance on each side.
  const BodyId peg = world.AddMovingBody("peg", {Box(0.010, 0.010, 0.02)});
  const SweepResult result = world.Sweep(Path(peg, {0, 0, 0.05}, {0, 0, -0.05}, 11));
  EXPECT_TRUE(result.hits.empty());
  EXPECT_GT(result.casts, 0);
}

TEST(CollisionWorldTest, BoxTooWideForHoleHitsPlateTopFirst) {
  CollisionWorld world;
  world.AddObstacle("plate", PlateWithHole(), Eigen::Isometry3d::Identity());
  // 24 x 24 mm in the 22 mm hole: its bottom face (at z - 20 mm) meets the top face of the
  // plate (z = 10 mm) when the centre is at z = 30 mm. The path runs from z = 100 mm to
  // -100 mm in 10 segments of 20 mm, so the contact lies in segment 3 (z from 40 to 20),
  // at fraction (40 - 30 + touch) / 20 = 0.5 + touch / 20 mm, time 3 s + that fraction.
  const BodyId peg = world.AddMovingBody("peg", {Box(0.012, 0.012, 0.02)});
  const SweepResult result = world.Sweep(Path(peg, {0, 0, 0.1}, {0, 0, -0.1}, 11));
  ASSERT_EQ(result.hits.size(), 1u);
  const ObstacleHit& hit = result.hits[0];
  EXPECT_EQ(hit.obstacle_name, "plate");
  EXPECT_EQ(hit.sample, 3);
  EXPECT_NEAR(hit.fraction, 0.5 + kTouchM / 0.02, 1e-6);
  EXPECT_NEAR(hit.time_s, 3.5 + kTouchM / 0.02, 1e-6);
  EXPECT_NEAR(hit.point_W.z(), 0.01, kPointToleranceM);
  // The segment ends with the peg centre at z = 20 mm: its bottom 10 mm below the plate
  // top; the rim of the hole (1 mm wide per side) is inside the peg. Depth is at least the
  // 1 mm overlap of the rim seen from the side.
  EXPECT_GE(hit.depth_m, 1e-3 - kDepthToleranceM);
}

TEST(CollisionWorldTest, ThinPlateAcrossFastPathIsFound) {
  CollisionWorld world;
  // A 0.5 mm sheet; the body moves 100 mm per sample, 200 times its thickness, and neither
  // sample pose overlaps it.
  world.AddObstacle("sheet", parts::MakeBox({0.2, 0.2, 0.0005}), At(0, 0, 0.05));
  const BodyId cube = world.AddMovingBody("cube", {Box(0.005, 0.005, 0.005)});
  const SweepResult result = world.Sweep(Path(cube, {0, 0, 0}, {0, 0, 0.2}, 3));
  ASSERT_EQ(result.hits.size(), 1u);
  EXPECT_EQ(result.hits[0].sample, 0);
  // First contact: cube top (z + 5 mm) at the sheet's bottom (49.75 mm): z = 44.75 mm of
  // the 100 mm segment, plus the touch tolerance.
  EXPECT_NEAR(result.hits[0].fraction, 0.4475 + kTouchM / 0.1, 1e-6);
  EXPECT_GT(result.hits[0].depth_m, 0.0);
  // A discrete check at the samples alone sees nothing: that is what the casts are for.
  for (const Eigen::Isometry3d& X : Path(cube, {0, 0, 0}, {0, 0, 0.2}, 3).X_WB) {
    EXPECT_TRUE(world.Penetrations(cube, X).empty());
  }
}

TEST(CollisionWorldTest, DepthAtEndPoseIsThePenetration) {
  CollisionWorld world;
  // A wall occupying x >= 0 (x in [0, 100] mm); the 10 mm cube ends 2.5 mm inside it.
  world.AddObstacle("wall", parts::MakeBox({0.1, 0.2, 0.2}), At(0.05, 0, 0));
  const BodyId cube = world.AddMovingBody("cube", {Box(0.005, 0.005, 0.005)});
  const SweepResult result = world.Sweep(Path(cube, {-0.05, 0, 0}, {-0.0025, 0, 0}, 5));
  ASSERT_EQ(result.hits.size(), 1u);
  EXPECT_EQ(result.hits[0].sample, 3);
  EXPECT_NEAR(result.hits[0].depth_m, 0.0025, kDepthToleranceM);
  EXPECT_NEAR(result.hits[0].point_W.x(), 0.0, kPointToleranceM);
  const std::vector<Penetration> end = world.Penetrations(cube, At(-0.0025, 0, 0));
  ASSERT_EQ(end.size(), 1u);
  EXPECT_NEAR(end[0].depth_m, 0.0025, kDepthToleranceM);
}

TEST(CollisionWorldTest, TouchWithinToleranceIsNotAHit) {
  CollisionWorld world;
  world.AddObstacle("wall", parts::MakeBox({0.1, 0.2, 0.2}), At(0.05, 0, 0));
  const BodyId cube = world.AddMovingBody("cube", {Box(0.005, 0.005, 0.005)});
  SweepOptions options;  // default tolerance 20 um
  // Ends exactly touching, then 10 um in: both within the touch tolerance.
  EXPECT_TRUE(world.Sweep(Path(cube, {-0.05, 0, 0}, {-0.005, 0, 0}, 4), options).hits.empty());
  EXPECT_TRUE(world.Sweep(Path(cube, {-0.05, 0, 0}, {-0.00499, 0, 0}, 4), options).hits.empty());
  // 0.5 mm in is a hit.
  EXPECT_EQ(world.Sweep(Path(cube, {-0.05, 0, 0}, {-0.0045, 0, 0}, 4), options).hits.size(), 1u);
}

TEST(CollisionWorldTest, StartInsideIsReportedAtSampleZero) {
  CollisionWorld world;
  world.AddObstacle("wall", parts::MakeBox({0.1, 0.2, 0.2}), At(0.05, 0, 0));
  const BodyId cube = world.AddMovingBody("cube", {Box(0.005, 0.005, 0.005)});
  const SweepResult result = world.Sweep(Path(cube, {-0.002, 0, 0}, {-0.1, 0, 0}, 3));
  ASSERT_EQ(result.hits.size(), 1u);
  EXPECT_EQ(result.hits[0].sample, 0);
  EXPECT_EQ(result.hits[0].fraction, 0.0);
  EXPECT_NEAR(result.hits[0].depth_m, 0.003, kDepthToleranceM);
}

TEST(CollisionWorldTest, EveryObstacleAlongThePathIsReportedOnceAtItsEarliestHit) {
  CollisionWorld world;
  // Three sheets across the path at z = 30, 60 and 90 mm, and one beside it.
  for (int k = 1; k <= 3; ++k) {
    world.AddObstacle("sheet" + std::to_string(k), parts::MakeBox({0.1, 0.1, 0.002}), At(0, 0, 0.03 * k));
  }
  world.AddObstacle("beside", parts::MakeBox({0.01, 0.01, 0.3}), At(0.2, 0, 0));
  const BodyId cube = world.AddMovingBody("cube", {Box(0.005, 0.005, 0.005)});
  const SweepResult result = world.Sweep(Path(cube, {0, 0, 0}, {0, 0, 0.12}, 5));
  ASSERT_EQ(result.hits.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(result.hits[k].obstacle, k);
    // Cube top at the sheet bottom: z = 30k - 1 - 5 mm, segments of 30 mm.
    const double z = 0.03 * (k + 1) - 0.006 + kTouchM;
    EXPECT_EQ(result.hits[k].sample, static_cast<int>(z / 0.03));
    EXPECT_NEAR(result.hits[k].time_s, z / 0.03, 1e-6);
  }
  SweepRequest ignoring = Path(cube, {0, 0, 0}, {0, 0, 0.12}, 5);
  ignoring.ignore = {1};
  const SweepResult without = world.Sweep(ignoring);
  ASSERT_EQ(without.hits.size(), 2u);
  EXPECT_EQ(without.hits[0].obstacle, 0);
  EXPECT_EQ(without.hits[1].obstacle, 2);
}

TEST(CollisionWorldTest, RotatingBarSweepsItsArc) {
  CollisionWorld world;
  // A post 60 mm from the axis; a 100 mm bar turning a quarter turn about z in one segment
  // from along x to along y passes through it at 45 degrees, while neither end pose touches.
  world.AddObstacle("post", parts::MakeBox({0.004, 0.004, 0.05}), At(0.0425, 0.0425, 0));
  const BodyId bar = world.AddMovingBody("bar", {[] {
    parts::BoxShape b = Box(0.05, 0.002, 0.002);
    b.X_PS = At(0.05, 0, 0);
    return b;
  }()});
  SweepRequest request;
  request.body = bar;
  request.X_WB = {Eigen::Isometry3d::Identity(),
                  Eigen::Isometry3d(Eigen::AngleAxisd(EIGEN_PI / 2, Eigen::Vector3d::UnitZ()))};
  const SweepResult result = world.Sweep(request);
  ASSERT_EQ(result.hits.size(), 1u);
  EXPECT_GT(result.hits[0].fraction, 0.2);
  EXPECT_LT(result.hits[0].fraction, 0.5);
}

TEST(CollisionWorldTest, PrimitivesAreUsedExactly) {
  CollisionWorld world;
  world.AddObstacle("wall", parts::MakeBox({0.1, 0.2, 0.2}), At(0.05, 0, 0));
  parts::SphereShape sphere;
  sphere.radius_m = 0.01;
  parts::CylinderShape cylinder;
  cylinder.radius_m = 0.01;
  cylinder.length_m = 0.05;
  const BodyId ball = world.AddMovingBody("ball", {sphere});
  const BodyId rod = world.AddMovingBody("rod", {cylinder});
  // Each 1 mm into the wall x >= 0.
  for (BodyId body : {ball, rod}) {
    const std::vector<Penetration> p = world.Penetrations(body, At(-0.009, 0, 0));
    ASSERT_EQ(p.size(), 1u) << world.BodyName(body);
    EXPECT_NEAR(p[0].depth_m, 0.001, 1e-5) << world.BodyName(body);
    EXPECT_TRUE(world.Penetrations(body, At(-0.01001, 0, 0)).empty()) << world.BodyName(body);
  }
}

TEST(CollisionWorldTest, ResultsDoNotDependOnThreads) {
  // The same sweep in worlds of their own on four threads gives bit-identical results.
  const auto run = [] {
    CollisionWorld world;
    world.AddObstacle("plate", PlateWithHole(), Eigen::Isometry3d::Identity());
    world.AddObstacle("sheet", parts::MakeBox({0.2, 0.2, 0.0005}), At(0, 0, 0.05));
    const BodyId peg = world.AddMovingBody("peg", {Box(0.012, 0.012, 0.02)});
    return world.Sweep(Path(peg, {0.001, 0.002, 0.1}, {0, 0, -0.1}, 17));
  };
  const SweepResult reference = run();
  std::vector<SweepResult> results(4);
  std::vector<std::thread> threads;
  for (SweepResult& r : results) threads.emplace_back([&r, &run] { r = run(); });
  for (std::thread& t : threads) t.join();
  for (const SweepResult& r : results) {
    ASSERT_EQ(r.hits.size(), reference.hits.size());
    for (size_t k = 0; k < r.hits.size(); ++k) {
      EXPECT_EQ(r.hits[k].sample, reference.hits[k].sample);
      EXPECT_EQ(r.hits[k].fraction, reference.hits[k].fraction);
      EXPECT_EQ(r.hits[k].depth_m, reference.hits[k].depth_m);
      EXPECT_EQ(r.hits[k].point_W, reference.hits[k].point_W);
    }
  }
}

TEST(CollisionWorldTest, BadShapesAreRejected) {
  CollisionWorld world;
  parts::ConvexPiece flat;
  flat.points_P = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_THAT([&] { world.AddMovingBody("slab", {flat}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("slab")));
  parts::ConvexPiece few;
  few.points_P = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THAT([&] { world.AddMovingBody("few", {few}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("at least 4 points")));
  EXPECT_THAT([&] { world.AddObstacle("empty", parts::TriangleMesh{}, Eigen::Isometry3d::Identity()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("'empty'")));
}

}  // namespace
}  // namespace asmv::sim
