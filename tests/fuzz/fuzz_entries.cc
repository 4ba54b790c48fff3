#include "tests/fuzz/fuzz_entries.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "parts/mesh_check.h"
#include "parts/mesh_import.h"
#include "planner/precedence_file.h"
#include "robots/robot_model.h"
#include "sim/scene.h"
#include "sim/trace.h"
#include "sim/trace_synth.h"
#include "tools/report/sequence_file.h"

namespace asmv::fuzz {
namespace {
namespace fs = std::filesystem;

// Synthesized traces are kept small: a larger one only repeats the same arithmetic.
constexpr double kMaxSynthSamples = 2e4;

const fs::path kSourceDir = ASMV_SOURCE_DIR;

// The folder every input is written into: made once per process, with the files the
// parsed inputs may refer to (scene meshes, trace CSVs, the robots) linked in.
const fs::path& Workspace() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("asmv-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d / "scenes" / "s" / "meshes");
    fs::create_directories(d / "trace");
    fs::create_directories(d / "csv");
    fs::create_symlink(kSourceDir / "robots", d / "robots");
    for (const auto& scene : fs::directory_iterator(kSourceDir / "scenes")) {
      if (!scene.is_directory()) continue;
      for (const auto& mesh : fs::directory_iterator(scene.path() / "meshes")) {
        fs::create_symlink(mesh.path(), d / "scenes" / "s" / "meshes" / mesh.path().filename());
      }
      for (const auto& file : fs::directory_iterator(scene.path())) {
        if (file.path().extension() == ".csv") {
          fs::create_symlink(file.path(), d / "trace" / file.path().filename());
        }
      }
    }
    for (const char* name : {"keyframes.yaml", "trace.yaml"}) {
      fs::create_symlink(kSourceDir / "scenes" / "die-set" / name, d / "scenes" / "s" / name);
    }
    std::ofstream(d / "csv" / "trace.yaml") << "version: 1\n"
                                               "tasks:\n"
                                               "  - part: p\n"
                                               "    samples: samples.csv\n"
                                               "    grasp_sample: 0\n"
                                               "    release_sample: 0\n";
    // Removed when the process ends normally (libFuzzer's -runs, the regression test).
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(Workspace(), ignored);
    });
    return d;
  }();
  return dir;
}

std::string Put(const fs::path& relative, std::string_view bytes) {
  const fs::path path = Workspace() / relative;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

void Scene(std::string_view bytes) {
  sim::SceneLoadOptions options;
  options.load_meshes = false;  // the mesh reader has targets of its own
  sim::LoadScene(Put("scenes/s/scene.yaml", bytes), options);
}

void Keyframes(std::string_view bytes) {
  const sim::KeyframeFile keyframes = sim::LoadKeyframes(Put("keyframes.yaml", bytes));
  sim::SynthOptions options;
  options.max_samples = kMaxSynthSamples;
  const sim::Trace trace = sim::SynthesizeTrace(keyframes, options);
  for (const sim::TraceTask& task : trace.tasks) sim::FormatTraceCsv(task);
  sim::FormatTraceYaml(trace);
}

void TraceYaml(std::string_view bytes) { sim::LoadTrace(Put("trace/trace.yaml", bytes)); }

void TraceCsv(std::string_view bytes) {
  Put("csv/samples.csv", bytes);
  sim::LoadTrace((Workspace() / "csv" / "trace.yaml").string());
}

void Precedence(std::string_view bytes) {
  const planner::PrecedenceSpec spec = planner::ParsePrecedence(bytes, "fuzz.yaml");
  spec.Graph();
  spec.RequireTaughtOrderFeasible();
}

void Urdf(std::string_view bytes) {
  robots::RobotLoadOptions options;
  options.use_environment = false;
  const robots::RobotModel robot = robots::RobotModel::FromString(
      std::string(bytes), "fuzz.urdf", (kSourceDir / "robots" / "ur5e").string(), options);
  robot.LinkPoses(robot.DefaultPositions());
}

void Mesh(std::string_view bytes, const char* name) {
  const parts::ImportedMesh imported = parts::ImportMesh(Put(name, bytes));
  parts::CheckMesh(imported.mesh);
}

void Stl(std::string_view bytes) { Mesh(bytes, "mesh.stl"); }
void Obj(std::string_view bytes) { Mesh(bytes, "mesh.obj"); }

void Candidates(std::string_view bytes) {
  report::ParseCandidateSequences(bytes, "fuzz.txt",
                                  {"die_holder", "guidepost_a", "guidepost_b", "punch_holder",
                                   "punch", "metal_strip"});
}

}  // namespace

const std::vector<FuzzEntry>& FuzzEntries() {
  static const std::vector<FuzzEntry> entries = {
      {"scene", Scene},           {"keyframes", Keyframes},   {"trace_yaml", TraceYaml},
      {"trace_csv", TraceCsv},    {"precedence", Precedence}, {"urdf", Urdf},
      {"stl_binary", Stl},        {"stl_ascii", Stl},         {"obj", Obj},
      {"candidates", Candidates},
  };
  return entries;
}

const FuzzEntry* FindFuzzEntry(std::string_view name) {
  for (const FuzzEntry& entry : FuzzEntries()) {
    if (name == entry.name) return &entry;
  }
  return nullptr;
}

}  // namespace asmv::fuzz
