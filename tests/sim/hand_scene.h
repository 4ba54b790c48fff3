#pragma once
// A small scene built by hand for the replay and oracle tests: a block with a square hole
// on the table (P1), a pin inserted into the hole from above (P2), and a lid laid on the
// block over the hole (P3). Expected constraints, by construction:
//   block on the workstation seat (mate), pin in the block's hole (mate), lid on the
//   block's top (mate), and PC(pin, lid) by part-sweep: the pin comes down through the
//   place where the lid ends up, so it could not be inserted with the lid in place.

#include <string>
#include <vector>

#include "parts/shapes.h"
#include "sim/scene.h"
#include "sim/trace.h"

namespace asmv::sim::testing {

inline Eigen::Isometry3d At(double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); }

inline parts::BoxShape Box(const Eigen::Vector3d& size, const Eigen::Vector3d& center) {
  parts::BoxShape box;
  box.half_extents_m = size / 2;
  box.X_PS = At(center.x(), center.y(), center.z());
  return box;
}

inline parts::MateFrame Frame(const std::string& name, parts::FrameRole role, const Eigen::Isometry3d& X_PF) {
  return parts::MateFrame{name, role, X_PF};
}

// Block: 100 x 100 x 40 mm, origin at its bottom centre, 22 mm square hole through it.
// Pin: 20 x 20 x 40 mm, origin at its bottom centre. Lid: 60 x 60 x 5 mm, bottom centre.
inline Scene MakeScene() {
  Scene scene;
  scene.path = "hand-built scene";
  scene.workstation.table_size_m = {1.0, 1.0, 0.05};
  scene.workstation.X_WT = At(0, 0, -0.025);
  scene.workstation.mesh_T = parts::MakeBox(scene.workstation.table_size_m);
  scene.workstation.frames = {Frame("seat", parts::FrameRole::kReference, At(0, 0, 0))};
  scene.physics.touch_tolerance_m = 2e-5;

  ScenePart block;
  block.id = "block";
  const parts::Polygon2d outline = {{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}};
  const parts::Polygon2d hole = {{-0.011, -0.011}, {0.011, -0.011}, {0.011, 0.011}, {-0.011, 0.011}};
  block.mesh_P = parts::MakeExtrusion(outline, {hole}, 0.04);
  block.collision_source = CollisionSource::kPrimitives;
  // Four boxes around the hole: two full-width strips and two between them.
  block.collision_shapes = {Box({0.1, 0.039, 0.04}, {0, 0.0305, 0.02}), Box({0.1, 0.039, 0.04}, {0, -0.0305, 0.02}),
                            Box({0.039, 0.022, 0.04}, {0.0305, 0, 0.02}), Box({0.039, 0.022, 0.04}, {-0.0305, 0, 0.02})};
  block.X_WP_start = At(-0.3, 0, 0);
  block.frames = {Frame("bottom", parts::FrameRole::kAlignment, At(0, 0, 0)),
                  Frame("hole", parts::FrameRole::kReference, At(0, 0, 0)),
                  Frame("top", parts::FrameRole::kReference, At(0, 0, 0.04))};

  ScenePart pin;
  pin.id = "pin";
  pin.mesh_P = parts::TransformMesh(At(0, 0, 0.02), parts::MakeBox({0.02, 0.02, 0.04}));
  pin.collision_source = CollisionSource::kPrimitives;
  pin.collision_shapes = {Box({0.02, 0.02, 0.04}, {0, 0, 0.02})};
  pin.X_WP_start = At(0.3, 0, 0);
  pin.frames = {Frame("bottom", parts::FrameRole::kAlignment, At(0, 0, 0))};

  ScenePart lid;
  lid.id = "lid";
  lid.mesh_P = parts::TransformMesh(At(0, 0, 0.0025), parts::MakeBox({0.06, 0.06, 0.005}));
  lid.collision_source = CollisionSource::kPrimitives;
  lid.collision_shapes = {Box({0.06, 0.06, 0.005}, {0, 0, 0.0025})};
  lid.X_WP_start = At(0.3, 0.3, 0);
  lid.frames = {Frame("bottom", parts::FrameRole::kAlignment, At(0, 0, 0))};

  scene.parts = {block, pin, lid};
  return scene;
}

// A straight-line task: the part from `from` to `to` at 10 samples per second over
// `seconds`, grasp and TCP at the part's origin.
inline TraceTask Task(const std::string& part, std::vector<Eigen::Vector3d> waypoints, int samples_per_leg = 20) {
  TraceTask task;
  task.part = part;
  double t = 0;
  for (size_t leg = 0; leg + 1 < waypoints.size(); ++leg) {
    for (int s = leg == 0 ? 0 : 1; s <= samples_per_leg; ++s) {
      const Eigen::Vector3d p = waypoints[leg] + (waypoints[leg + 1] - waypoints[leg]) * s / samples_per_leg;
      task.samples.push_back({t, At(p.x(), p.y(), p.z())});
      t += 0.1;
    }
  }
  task.release_sample = static_cast<int>(task.samples.size()) - 1;
  return task;
}

inline Trace MakeTrace(const Eigen::Vector3d& pin_release = {0, 0, 0.002}) {
  Trace trace;
  trace.path = "hand-built trace";
  trace.tasks = {Task("block", {{-0.3, 0, 0}, {-0.3, 0, 0.1}, {0, 0, 0.1}, {0, 0, 0.001}}),
                 // Down the hole from 0.2 m; released 2 mm above its seat.
                 Task("pin", {{0.3, 0, 0}, {0.3, 0, 0.2}, {0, 0, 0.2}, pin_release}),
                 Task("lid", {{0.3, 0.3, 0}, {0.3, 0.3, 0.1}, {0, 0, 0.1}, {0, 0, 0.042}})};
  return trace;
}

}  // namespace asmv::sim::testing
