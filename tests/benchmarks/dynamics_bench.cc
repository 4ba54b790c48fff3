// Resting drift and settling speed of the dynamics world (docs/physics.md), at the default
// 1 kHz step: a 40 mm steel cube on the table, a stack of three and (when ../shared/data
// is present) the Factory 8 mm round peg in its hole.
//
// BM_Resting/*: 2 s simulated with sleeping off, so that every step is computed (and
//   BM_Resting/*/240Hz the same at a 240 Hz step, for comparison).
//   sink_um: the largest centre-of-mass displacement of any body after the first second
//     (settling into the contacts); drift_um_per_s, tilt_mdeg_per_s: the largest
//     displacement and rotation of any body from 1 s to 2 s, per simulated second;
//   sim_s_per_cpu_s: simulated seconds per second of CPU time.
// BM_Settle/*: what validation runs, Settle() with its defaults (1 s at most, stopping when
//   everything sleeps). sim_s: the simulated time it took; sim_s_per_cpu_s; stable.
// BM_SceneSettle/SCENE/N: a shipped scene's first N parts in taught order at their assembled
//   poses, settled as `asmv validate` settles them (the scene's physics settings), and
//   BM_SceneSteps/SCENE/N the same bodies stepped for 0.5 s with sleeping off: the cost of
//   a step whatever the geometry does. cpu_ms_per_sim_s: CPU time per simulated second.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "parts/convex_decomposition.h"
#include "planner/part_set.h"
#include "sim/plan_pipeline.h"
#include "sim/stability.h"
#include "sim/validation.h"
#include "tests/sim/rigid_bodies.h"
#include "tools/base/constants.h"

namespace {

using asmv::sim::DynamicBodySpec;
using asmv::sim::RigidBodyState;

void Resting(benchmark::State& state, const std::vector<DynamicBodySpec>& bodies,
             double time_step_s) {
  double sink_m = 0, drift_m = 0, tilt_rad = 0, simulated_s = 0;
  for (auto _ : state) {
    asmv::sim::DynamicsSettings settings;
    settings.allow_sleeping = false;
    settings.time_step_s = time_step_s;
    asmv::sim::DynamicsWorld world(settings);
    world.AddStaticBody(asmv::sim::testing::Table());
    std::vector<asmv::sim::RigidBodyId> ids;
    for (const DynamicBodySpec& b : bodies) ids.push_back(world.AddDynamicBody(b));
    std::vector<RigidBodyState> start, middle;
    for (auto id : ids) start.push_back(world.State(id));
    const int steps = static_cast<int>(std::lround(1.0 / settings.time_step_s));
    for (int k = 0; k < steps; ++k) world.Step();
    for (auto id : ids) middle.push_back(world.State(id));
    for (int k = 0; k < steps; ++k) world.Step();
    simulated_s += 2.0;
    sink_m = drift_m = tilt_rad = 0;
    for (size_t i = 0; i < ids.size(); ++i) {
      const RigidBodyState end = world.State(ids[i]);
      sink_m = std::max(sink_m, (middle[i].p_WCm - start[i].p_WCm).norm());
      drift_m = std::max(drift_m, (end.p_WCm - middle[i].p_WCm).norm());
      tilt_rad = std::max(
          tilt_rad,
          Eigen::AngleAxisd(middle[i].X_WP.linear().transpose() * end.X_WP.linear()).angle());
    }
  }
  state.counters["sink_um"] = 1e6 * sink_m;
  state.counters["drift_um_per_s"] = 1e6 * drift_m;
  state.counters["tilt_mdeg_per_s"] = 1e3 * tilt_rad * asmv::kDegPerRad;
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}

void Settle(benchmark::State& state, const std::vector<DynamicBodySpec>& bodies) {
  asmv::sim::StabilityResult result;
  double simulated_s = 0;
  for (auto _ : state) {
    result = asmv::sim::Settle({asmv::sim::testing::Table()}, bodies);
    simulated_s += result.simulated_time_s;
  }
  state.counters["sim_s"] = result.simulated_time_s;
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["stable"] = result.verdict == asmv::sim::StabilityVerdict::kStable ? 1 : 0;
}

// The first `count` parts of a shipped scene in taught order, as validation settles them.
struct SceneBodies {
  std::vector<asmv::sim::StaticBodySpec> statics;
  std::vector<DynamicBodySpec> bodies;
  asmv::sim::StabilityOptions options;
};

SceneBodies ShippedSubassembly(const asmv::sim::PlanResult& plan, int count) {
  SceneBodies s;
  asmv::planner::PartSet parts(static_cast<int>(plan.parts.size()));
  for (int k = 0; k < count; ++k) parts.insert(asmv::planner::Vertex(k));
  asmv::sim::SubassemblyBodies(*plan.scene, plan.replay, parts, s.statics, s.bodies);
  s.options = asmv::sim::StabilityOptionsFor(*plan.scene);
  return s;
}

// CPU milliseconds per simulated second, from the simulated seconds of all iterations (the
// rate divides by their CPU time, the inversion turns it into time per simulated second).
benchmark::Counter CpuMsPerSimulatedSecond(double simulated_s) {
  return benchmark::Counter(simulated_s / 1e3,
                            benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void SceneSettle(benchmark::State& state, const SceneBodies& scene) {
  asmv::sim::StabilityResult result;
  double simulated_s = 0;
  for (auto _ : state) {
    result = asmv::sim::Settle(scene.statics, scene.bodies, scene.options);
    simulated_s += result.simulated_time_s;
  }
  state.counters["sim_s"] = result.simulated_time_s;
  state.counters["steps"] = static_cast<double>(result.steps);
  state.counters["cpu_ms_per_sim_s"] = CpuMsPerSimulatedSecond(simulated_s);
  state.counters["verdict"] = static_cast<double>(result.verdict);
}

void SceneSteps(benchmark::State& state, const SceneBodies& scene) {
  double simulated_s = 0;
  for (auto _ : state) {
    asmv::sim::DynamicsSettings settings = scene.options.dynamics;
    settings.allow_sleeping = false;
    asmv::sim::DynamicsWorld world(settings);
    for (const auto& s : scene.statics) world.AddStaticBody(s);
    for (const DynamicBodySpec& b : scene.bodies) world.AddDynamicBody(b);
    const int steps = static_cast<int>(std::lround(0.5 / settings.time_step_s));
    for (int k = 0; k < steps; ++k) world.Step();
    simulated_s += world.time_s();
  }
  state.counters["cpu_ms_per_sim_s"] = CpuMsPerSimulatedSecond(simulated_s);
}

void RegisterScene(const std::string& scene, std::initializer_list<int> counts) {
  asmv::sim::PlanRequest request;
  request.scene_path = std::string(ASMV_SOURCE_DIR) + "/scenes/" + scene;
  request.options.sequence_limit = 1;
  const asmv::sim::PlanResult plan = asmv::sim::RunPlanPipeline(request);
  for (int count : counts) {
    const SceneBodies bodies = ShippedSubassembly(plan, count);
    const std::string name = scene + "/" + std::to_string(count);
    benchmark::RegisterBenchmark(("BM_SceneSettle/" + name).c_str(), SceneSettle, bodies)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_SceneSteps/" + name).c_str(), SceneSteps, bodies)
        ->Unit(benchmark::kMillisecond);
  }
}

void Register(const std::string& name, const std::vector<DynamicBodySpec>& bodies) {
  benchmark::RegisterBenchmark(("BM_Resting/" + name).c_str(), Resting, bodies, 1e-3)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("BM_Resting/" + name + "/240Hz").c_str(), Resting, bodies,
                               1.0 / 240)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("BM_Settle/" + name).c_str(), Settle, bodies)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  using asmv::sim::testing::BoxBody;
  using asmv::sim::testing::Translation;
  Register("box", {BoxBody("box", {0.04, 0.04, 0.04}, Translation(0, 0, 0.02))});
  Register("stack3", asmv::sim::testing::StackOfThree());
  const std::string data = std::string(ASMV_SOURCE_DIR) + "/../shared/data";
  if (std::filesystem::is_directory(data)) {
    // No cache (empty directory): the benchmark decomposes the pair itself, once.
    Register("factory_peg", asmv::sim::testing::FactoryRoundPegInHole(data, ""));
  }
  // No decomposition cache: each scene is planned (and its parts decomposed) once here.
  RegisterScene("pendulum", {1, 7, 9});
  RegisterScene("die-set", {3, 4, 6});
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
