// Convex decomposition time and piece counts: a plate with holes built here, and (when
// ../shared/data is present) the Factory round 8 mm hole and the IndustReal gear base.
// Counters: pieces, volume error (%), certified concavity and sampled hull excess (mm).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "parts/convex_decomposition.h"
#include "parts/mesh_import.h"
#include "parts/shapes.h"

namespace {

using asmv::parts::Decomposition;
using asmv::parts::DecompositionOptions;
using asmv::parts::TriangleMesh;

void Run(benchmark::State& state, const TriangleMesh& mesh, double max_concavity_m) {
  DecompositionOptions options;  // no cache_dir: measure the decomposition, not the cache
  options.max_concavity_m = max_concavity_m;
  Decomposition d;
  for (auto _ : state) {
    d = asmv::parts::Decompose(mesh, options);
    benchmark::DoNotOptimize(d.pieces.data());
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["pieces"] = d.fidelity.piece_count;
  state.counters["volume_error_pct"] = 100.0 * d.fidelity.volume_error;
  state.counters["concavity_mm"] = 1e3 * d.fidelity.max_concavity_m;
  state.counters["excess_mm"] = 1e3 * d.fidelity.max_excess_m;
  state.counters["threshold_met"] = d.fidelity.threshold_met ? 1 : 0;
}

// 150 x 100 x 12 mm plate with a 20 mm hole and four 8-10 mm holes (64 segments each),
// like the scenes' die-set plates.
TriangleMesh Plate() {
  using asmv::parts::MakeCirclePolygon;
  const std::vector<asmv::parts::Polygon2d> holes = {
      MakeCirclePolygon(0.01, 64, {0.0, 0.003}), MakeCirclePolygon(0.005, 64, {-0.05, 0.025}),
      MakeCirclePolygon(0.005, 64, {0.05, -0.025}), MakeCirclePolygon(0.004, 64, {-0.045, -0.03}),
      MakeCirclePolygon(0.004, 64, {0.047, 0.028})};
  return asmv::parts::MakeExtrusion(
      {{-0.075, -0.05}, {0.075, -0.05}, {0.075, 0.05}, {-0.075, 0.05}}, holes, 0.012);
}

std::string SharedData(const std::string& relative) {
  const std::string path = std::string(ASMV_SOURCE_DIR) + "/../shared/data/" + relative;
  return std::filesystem::exists(path) ? path : std::string();
}

}  // namespace

int main(int argc, char** argv) {
  const TriangleMesh plate = Plate();
  for (double mm : {0.05, 0.1}) {
    benchmark::RegisterBenchmark(
        ("Decompose/plate_with_5_holes/concavity_mm:" + std::to_string(mm)).c_str(),
        [&plate, mm](benchmark::State& s) { Run(s, plate, mm * 1e-3); })
        ->Unit(benchmark::kMillisecond);
  }
  struct DataCase {
    const char* name;
    const char* path;
    double concavity_m;
  };
  static const DataCase cases[] = {
      {"factory_round_hole_8mm",
       "isaacgymenvs/assets/factory/mesh/factory_insertion/factory_round_hole_8mm_subdiv_3x.obj",
       0.0285e-3},
      {"industreal_gear_base",
       "isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_base.obj", 0.25e-3},
      {"industreal_gear_base",
       "isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_base.obj", 0.1e-3},
      {"industreal_gear_large",
       "isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_large.obj", 0.25e-3},
  };
  static std::vector<TriangleMesh> meshes;
  meshes.reserve(std::size(cases));
  for (const DataCase& c : cases) {
    const std::string path = SharedData(c.path);
    if (path.empty()) {
      std::fprintf(stderr, "skipping %s: ../shared/data not found\n", c.name);
      continue;
    }
    meshes.push_back(asmv::parts::ImportMesh(path).mesh);
    const TriangleMesh* mesh = &meshes.back();
    const double concavity = c.concavity_m;
    benchmark::RegisterBenchmark(
        (std::string("Decompose/") + c.name + "/concavity_mm:" + std::to_string(1e3 * concavity))
            .c_str(),
        [mesh, concavity](benchmark::State& s) { Run(s, *mesh, concavity); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
