// Import and check of a 100k-triangle part mesh: a binary STL written here with the shape
// builders (a 25,000-segment cylinder: 4 triangles per segment).

#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

#include "parts/mass_properties.h"
#include "parts/mesh_check.h"
#include "parts/mesh_import.h"
#include "parts/shapes.h"

namespace {

using namespace asmv::parts;

constexpr int kSegments = 25000;  // 4 * 25,000 = 100,000 triangles

// The STL file, written once into a fresh temporary directory removed at exit.
class BenchmarkStl {
 public:
  BenchmarkStl() {
    std::string pattern = (std::filesystem::temp_directory_path() / "asmv-bench-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    dir_ = pattern;
    path_ = dir_ + "/cylinder_100k.stl";
    WriteBinaryStl(MakeCylinder(0.05, 0.2, kSegments), path_);
  }
  ~BenchmarkStl() { std::filesystem::remove_all(dir_); }
  const std::string& path() const { return path_; }

 private:
  std::string dir_, path_;
};

const std::string& StlPath() {
  static BenchmarkStl stl;
  return stl.path();
}

void BM_ImportBinaryStl100k(benchmark::State& state) {
  const std::string& path = StlPath();
  for (auto _ : state) {
    ImportedMesh imported = ImportMesh(path);
    benchmark::DoNotOptimize(imported.mesh.vertices.data());
  }
  state.counters["triangles"] = static_cast<double>(ImportMesh(path).mesh.triangles.size());
}
BENCHMARK(BM_ImportBinaryStl100k)->Unit(benchmark::kMillisecond);

void BM_CheckMesh100k(benchmark::State& state) {
  const TriangleMesh mesh = ImportMesh(StlPath()).mesh;
  for (auto _ : state) {
    MeshReport report = CheckMesh(mesh);
    benchmark::DoNotOptimize(report.volume_m3);
  }
}
BENCHMARK(BM_CheckMesh100k)->Unit(benchmark::kMillisecond);

void BM_ImportAndCheck100k(benchmark::State& state) {
  const std::string& path = StlPath();
  for (auto _ : state) {
    MeshReport report = CheckMesh(ImportMesh(path).mesh);
    if (!report.usable_for_dynamics()) state.SkipWithError("the benchmark mesh is not closed");
    benchmark::DoNotOptimize(report.volume_m3);
  }
}
BENCHMARK(BM_ImportAndCheck100k)->Unit(benchmark::kMillisecond);

void BM_MassProperties100k(benchmark::State& state) {
  const TriangleMesh mesh = ImportMesh(StlPath()).mesh;
  for (auto _ : state) {
    MassProperties props = ComputeMassProperties(mesh, 7850.0);
    benchmark::DoNotOptimize(props.I_Cm_P.data());
  }
}
BENCHMARK(BM_MassProperties100k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
