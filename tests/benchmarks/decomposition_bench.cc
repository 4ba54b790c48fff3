// Convex decomposition time and piece counts: a plate with holes built here, and (when
// ../shared/data is present) the Factory round 8 mm hole and the IndustReal gear base.
// Counters: pieces, volume error (%), certified concavity and sampled hull excess (mm).
// RealParts/...: every IndustReal gear and ASAP beam part at the default threshold, in the
// part frame as given (canonical:0) and in the canonical frame (canonical:1, the default);
// AllParts/jobs:N: all of them through DecomposeEach. ShippedParts/...: every mesh of the
// die-set and pendulum scenes (millimetres) the same two ways, and turned 15 degrees about
// z (placed:1), which the canonical frame must not change.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "parts/convex_decomposition.h"
#include "parts/mesh_import.h"
#include "parts/shapes.h"
#include "tools/base/constants.h"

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
  struct RealPart {
    std::string name;
    const char* path;
    double scale;
  };
  const std::vector<RealPart> real = {
      {"industreal_gear_base", "isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_base.obj", 1},
      {"industreal_gear_small", "isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_small.obj", 1},
      {"industreal_gear_medium", "isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_medium.obj", 1},
      {"industreal_gear_large", "isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_large.obj", 1},
      {"asap_beam_0", "asap/assets/beam_assembly/original/0.obj", 0.01},
      {"asap_beam_1", "asap/assets/beam_assembly/original/1.obj", 0.01},
      {"asap_beam_2", "asap/assets/beam_assembly/original/2.obj", 0.01},
      {"asap_beam_3", "asap/assets/beam_assembly/original/3.obj", 0.01},
      {"asap_beam_6", "asap/assets/beam_assembly/original/6.obj", 0.01},
  };
  static std::vector<TriangleMesh> real_meshes;
  real_meshes.reserve(real.size());
  for (const RealPart& part : real) {
    const std::string path = SharedData(part.path);
    if (path.empty()) continue;
    asmv::parts::MeshImportOptions import;
    import.scale = part.scale;
    real_meshes.push_back(asmv::parts::ImportMesh(path, import).mesh);
    const TriangleMesh* mesh = &real_meshes.back();
    for (const bool canonical : {false, true}) {
      benchmark::RegisterBenchmark(
          ("RealParts/" + part.name + "/canonical:" + (canonical ? "1" : "0")).c_str(),
          [mesh, canonical](benchmark::State& s) {
            DecompositionOptions options;
            options.canonical_frame = canonical;
            Decomposition d;
            for (auto _ : s) d = asmv::parts::Decompose(*mesh, options);
            s.counters["pieces"] = d.fidelity.piece_count;
            s.counters["volume_error_pct"] = 100.0 * d.fidelity.volume_error;
            s.counters["threshold_met"] = d.fidelity.threshold_met ? 1 : 0;
            s.counters["work"] = static_cast<double>(d.fidelity.work);
          })
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  }
  static std::vector<TriangleMesh> shipped_meshes;
  std::vector<std::string> shipped_names;
  for (const char* scene : {"die-set", "pendulum"}) {
    const std::string dir = std::string(ASMV_SOURCE_DIR) + "/scenes/" + scene + "/meshes";
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".stl") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const std::filesystem::path& file : files) {
      asmv::parts::MeshImportOptions import;
      import.scale = 1e-3;  // the scenes' meshes are in millimetres
      shipped_meshes.push_back(asmv::parts::ImportMesh(file.string(), import).mesh);
      shipped_names.push_back(std::string(scene) + "_" + file.stem().string());
    }
  }
  for (std::size_t i = 0; i < shipped_meshes.size(); ++i) {
    for (const bool canonical : {false, true}) {
      for (const bool placed : {false, true}) {
        benchmark::RegisterBenchmark(
            ("ShippedParts/" + shipped_names[i] + "/canonical:" + (canonical ? "1" : "0") +
             "/placed:" + (placed ? "1" : "0"))
                .c_str(),
            [i, canonical, placed](benchmark::State& s) {
              DecompositionOptions options;
              options.canonical_frame = canonical;
              Eigen::Isometry3d X_QP = Eigen::Isometry3d::Identity();
              if (placed) {
                X_QP.linear() =
                    Eigen::AngleAxisd(15.0 * asmv::kRadPerDeg, Eigen::Vector3d::UnitZ())
                        .toRotationMatrix();
              }
              const TriangleMesh mesh = asmv::parts::TransformMesh(X_QP, shipped_meshes[i]);
              Decomposition d;
              for (auto _ : s) d = asmv::parts::Decompose(mesh, options);
              s.counters["pieces"] = d.fidelity.piece_count;
              s.counters["volume_error_pct"] = 100.0 * d.fidelity.volume_error;
              s.counters["concavity_mm"] = 1e3 * d.fidelity.max_concavity_m;
              s.counters["threshold_met"] = d.fidelity.threshold_met ? 1 : 0;
            })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
      }
    }
  }
  for (const int jobs : {1, 2}) {
    benchmark::RegisterBenchmark(("AllParts/jobs:" + std::to_string(jobs)).c_str(), [jobs](benchmark::State& s) {
      std::vector<const TriangleMesh*> all;
      for (const TriangleMesh& mesh : real_meshes) all.push_back(&mesh);
      int pieces = 0;
      for (auto _ : s) {
        pieces = 0;
        for (const Decomposition& d : asmv::parts::DecomposeEach(all, {DecompositionOptions{}}, jobs)) {
          pieces += d.fidelity.piece_count;
        }
      }
      s.counters["pieces"] = pieces;
    })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
