// Sweeps per second of the Bullet adapter: a round peg (one convex piece, or the same
// volume cut into 16 pieces) inserted along a 90-sample path into a plate with a round
// hole, among more plates standing aside.

#include <benchmark/benchmark.h>

#include <cmath>

#include "parts/shapes.h"
#include "sim/bullet/collision_world.h"

namespace {

using asmv::sim::CollisionWorld;

// A convex prism over a `segments`-gon, between z0 and z1, for angles [a0, a1].
asmv::parts::ConvexPiece Wedge(double radius, double z0, double z1, double a0, double a1, int segments) {
  asmv::parts::ConvexPiece piece;
  if (a1 - a0 < 2 * M_PI - 1e-9) {
    piece.points_P.push_back({0, 0, z0});
    piece.points_P.push_back({0, 0, z1});
  }
  for (int k = 0; k <= segments; ++k) {
    const double a = a0 + (a1 - a0) * k / segments;
    if (k == segments && a1 - a0 >= 2 * M_PI - 1e-9) break;
    piece.points_P.push_back({radius * std::cos(a), radius * std::sin(a), z0});
    piece.points_P.push_back({radius * std::cos(a), radius * std::sin(a), z1});
  }
  return piece;
}

void AddScene(CollisionWorld& world) {
  const asmv::parts::Polygon2d outline = {{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}};
  const auto plate = asmv::parts::MakeExtrusion(outline, {asmv::parts::MakeCirclePolygon(0.0045, 64)}, 0.02);
  world.AddObstacle("plate", plate, Eigen::Isometry3d::Identity());
  for (int k = 0; k < 8; ++k) {
    world.AddObstacle("aside" + std::to_string(k), plate,
                      Eigen::Isometry3d(Eigen::Translation3d(0.15 * (k % 4 - 1.5), 0.15 + 0.15 * (k / 4), 0)));
  }
}

// 90 samples (one second at 90 Hz) from 80 mm above the plate to 10 mm into the hole,
// with a 0.2 mm, 9 Hz sideways tremor.
asmv::sim::SweepRequest Insertion(asmv::sim::BodyId body) {
  asmv::sim::SweepRequest request;
  request.body = body;
  for (int k = 0; k < 90; ++k) {
    const double s = k / 89.0;
    const double fade = 1 - s;
    const double tremor = 0.0002 * fade * std::sin(2 * M_PI * 9 * s);
    request.X_WB.push_back(Eigen::Isometry3d(Eigen::Translation3d(tremor, 0, 0.1 - 0.09 * s)));
    request.time_s.push_back(k / 90.0);
  }
  return request;
}

// Sweeps `body` down its insertion path repeatedly; reports sweeps and casts per second.
void MeasureInsertion(CollisionWorld& world, asmv::sim::BodyId body, benchmark::State& state) {
  const auto request = Insertion(body);
  int casts = 0;
  for (auto _ : state) {
    const auto result = world.Sweep(request);
    benchmark::DoNotOptimize(result.hits.size());
    casts += result.casts;
  }
  state.counters["sweeps/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
  state.counters["casts/s"] = benchmark::Counter(casts, benchmark::Counter::kIsRate);
}

void BM_SweepOnePiece(benchmark::State& state) {
  CollisionWorld world;
  AddScene(world);
  // 8 mm peg, 40 mm long, in the 9 mm hole.
  const auto body = world.AddMovingBody("peg", {Wedge(0.004, 0.0, 0.04, 0, 2 * M_PI, 32)});
  MeasureInsertion(world, body, state);
}
BENCHMARK(BM_SweepOnePiece)->Unit(benchmark::kMillisecond);

void BM_SweepSixteenPieces(benchmark::State& state) {
  CollisionWorld world;
  AddScene(world);
  std::vector<asmv::parts::CollisionShape> pieces;
  for (int layer = 0; layer < 4; ++layer) {
    for (int sector = 0; sector < 4; ++sector) {
      pieces.push_back(Wedge(0.004, 0.01 * layer, 0.01 * (layer + 1), sector * M_PI / 2,
                             (sector + 1) * M_PI / 2, 8));
    }
  }
  const auto body = world.AddMovingBody("peg", pieces);
  MeasureInsertion(world, body, state);
}
BENCHMARK(BM_SweepSixteenPieces)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
