// One frame of the shipped pendulum (sim/render/README.md, "Cost"):
// the whole assembly on its table with the robot, framed automatically, 640 x 480.
//
// BM_PendulumFrame/shaded: Renderer::Render with the default ShadeOptions (2 x 2
//   supersampling, edges); .../shaded_no_supersample the same at supersample 1;
//   .../ids: Renderer::RenderIds. One Renderer for all iterations, as `asmv render` keeps
//   one for its frames. triangles: of the snapshot.
// BM_FirstFrame: a new Renderer (context creation) and one shaded frame.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "sim/render/render.h"
#include "sim/render/scene_snapshot.h"
#include "sim/scene.h"

namespace {

using namespace asmv;

struct Pendulum {
  sim::Scene scene = sim::LoadScene(std::string(ASMV_SOURCE_DIR) + "/scenes/pendulum/scene.yaml");
  render::RenderScene snapshot;
  render::Camera camera;
  render::ImageSize size{640, 480};
  Pendulum() {
    render::SceneView view;
    for (const sim::ScenePart& part : scene.parts) view.X_WP.push_back(*part.X_WP_assembled);
    view.robot =
        std::make_shared<const render::RobotGeometry>(render::MakeRobotGeometry(*scene.robot));
    view.q = Eigen::VectorXd::Zero(view.robot->chain->num_joints());
    view.q << 0, -1.57, 1.57, -1.57, -1.57, 0;
    snapshot = render::SceneSnapshot(scene, view);
    camera = render::FrameBox(render::BoundingBox(snapshot), render::kDefaultViewDirection_W, size);
  }
  double Triangles() const {
    double n = 0;
    for (const auto& object : snapshot.objects) n += object.mesh_W.triangles.size();
    return n;
  }
};

void BM_PendulumFrame(benchmark::State& state, int mode) {
  const Pendulum p;
  render::Renderer renderer;
  render::ShadeOptions shade;
  if (mode == 1) shade.supersample = 1;
  for (auto _ : state) {
    if (mode == 2) {
      benchmark::DoNotOptimize(renderer.RenderIds(p.snapshot, p.camera, p.size));
    } else {
      benchmark::DoNotOptimize(renderer.Render(p.snapshot, p.camera, p.size, shade));
    }
  }
  state.counters["triangles"] = p.Triangles();
}
BENCHMARK_CAPTURE(BM_PendulumFrame, shaded, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PendulumFrame, shaded_no_supersample, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PendulumFrame, ids, 2)->Unit(benchmark::kMillisecond);

void BM_FirstFrame(benchmark::State& state) {
  const Pendulum p;
  for (auto _ : state) {
    render::Renderer renderer;
    benchmark::DoNotOptimize(renderer.Render(p.snapshot, p.camera, p.size));
  }
}
BENCHMARK(BM_FirstFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
