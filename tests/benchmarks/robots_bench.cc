// Kinematics speed on the shipped 6-axis arm (UR5e with gripper, chain base_link -> tcp):
// forward kinematics, cold inverse kinematics of random reachable poses, and warm-started
// path following of a smooth taught path sampled at 90 Hz.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "robots/kinematics.h"

namespace {

using asmv::robots::KinematicChain;
using asmv::robots::RobotModel;

const KinematicChain& Arm() {
  static const RobotModel model =
      RobotModel::LoadFile(std::string(ASMV_SOURCE_DIR) + "/robots/ur5e/ur5e_gripper.urdf");
  static const KinematicChain chain(model, "base_link", "tcp");
  return chain;
}

std::vector<Eigen::VectorXd> RandomConfigurations(const KinematicChain& chain, int count) {
  std::mt19937_64 rng(42);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(chain.num_joints());
    for (int i = 0; i < chain.num_joints(); ++i) {
      q[i] = std::uniform_real_distribution<double>(chain.lower()[i], chain.upper()[i])(rng);
    }
    out.push_back(q);
  }
  return out;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const KinematicChain& chain = Arm();
  const auto configurations = RandomConfigurations(chain, 1000);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(chain.Pose(configurations[k++ % configurations.size()]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematics);

// Random reachable poses (FK of random joint values within limits), each solved from the
// same home configuration. state.range(0): 0 the closed form (all 8 branches, the default),
// 1 the numerical solver taking the first converging seed, 2 the numerical solver exploring
// every seed for the nearest solution.
void BM_IkCold(benchmark::State& state) {
  const KinematicChain& chain = Arm();
  std::vector<Eigen::Isometry3d> targets;
  for (const auto& q : RandomConfigurations(chain, 1000)) targets.push_back(chain.Pose(q));
  Eigen::VectorXd home(6);
  home << 0, -1.5707963267948966, 1.5707963267948966, -1.5707963267948966, -1.5707963267948966, 0;
  asmv::robots::IkOptions options;
  options.use_closed_form = state.range(0) == 0;
  options.explore_all_seeds = state.range(0) == 2;
  size_t k = 0;
  int failed = 0;
  for (auto _ : state) {
    const auto result = asmv::robots::SolveIk(chain, targets[k++ % targets.size()], home, options);
    failed += result.solved() ? 0 : 1;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["unsolved"] = failed;
}
BENCHMARK(BM_IkCold)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// A taught path: 10 s at 90 Hz of smooth joint motion, replayed as tool poses.
void BM_FollowPathWarm(benchmark::State& state) {
  const KinematicChain& chain = Arm();
  Eigen::VectorXd q0(6), amplitude(6);
  q0 << 0.2, -1.2, 1.6, -1.9, -1.5, 0.3;
  amplitude << 0.5, 0.3, -0.5, 0.4, 0.3, 0.8;
  std::vector<asmv::robots::TimedPose> path;
  for (int i = 0; i < 900; ++i) {
    const double t = i / 90.0;
    path.push_back({t, chain.Pose(q0 + amplitude * std::sin(2 * M_PI * 0.2 * t))});
  }
  for (auto _ : state) {
    const auto result = asmv::robots::FollowPath(chain, path, q0);
    benchmark::DoNotOptimize(result.samples.data());
    if (!result.all_reachable() || !result.jumps.empty()) state.SkipWithError("path not followed");
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(path.size()));
}
BENCHMARK(BM_FollowPathWarm)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
