#include "sim/render/scene_snapshot.h"

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <variant>

#include "parts/shapes.h"
#include "sim/plan_pipeline.h"
#include "tools/base/error.h"

namespace asmv::render {
namespace {

// Facets around a cylinder or sphere of a robot link: smooth enough at image sizes where a
// link spans a few hundred pixels.
constexpr int kRoundSegments = 32;
// Bands from pole to pole of a sphere.
constexpr int kSphereBands = 16;

// Tableau 10 without its orange, which highlights.
constexpr std::array<Rgb, 9> kPalette = {{{31, 119, 180},
                                          {44, 160, 44},
                                          {214, 39, 40},
                                          {148, 103, 189},
                                          {140, 86, 75},
                                          {227, 119, 194},
                                          {127, 127, 127},
                                          {188, 189, 34},
                                          {23, 190, 207}}};

parts::TriangleMesh SphereMesh(double radius_m) {
  std::vector<Eigen::Vector2d> profile_rz = {{0.0, -radius_m}};
  for (int k = 1; k < kSphereBands; ++k) {
    const double angle = kPi * k / kSphereBands;
    profile_rz.emplace_back(radius_m * std::sin(angle), -radius_m * std::cos(angle));
  }
  profile_rz.emplace_back(0.0, radius_m);
  return parts::MakeRevolvedProfile(profile_rz, kRoundSegments);
}

// The shape's mesh in its frame S, or nullopt for a visual mesh whose file was not found.
std::optional<parts::TriangleMesh> ShapeMesh(const robots::Geometry& geometry) {
  return std::visit(
      [](const auto& g) -> std::optional<parts::TriangleMesh> {
        using T = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<T, robots::BoxGeometry>) {
          return parts::MakeBox(g.size_m);
        } else if constexpr (std::is_same_v<T, robots::CylinderGeometry>) {
          return parts::MakeCylinder(g.radius_m, g.length_m, kRoundSegments);
        } else if constexpr (std::is_same_v<T, robots::SphereGeometry>) {
          return SphereMesh(g.radius_m);
        } else {
          if (g.path.empty()) return std::nullopt;
          return robots::LoadMesh(g);
        }
      },
      geometry);
}

// The shapes as one mesh in the link frame L, or nullopt when one of them has no mesh.
std::optional<parts::TriangleMesh> ShapesMesh(const std::vector<robots::Shape>& shapes) {
  parts::TriangleMesh mesh_L;
  for (const robots::Shape& shape : shapes) {
    const std::optional<parts::TriangleMesh> mesh_S = ShapeMesh(shape.geometry);
    if (!mesh_S) return std::nullopt;
    parts::AppendMesh(parts::TransformMesh(shape.X_LS, *mesh_S), mesh_L);
  }
  return mesh_L;
}

}  // namespace

Rgb PartColour(int scene_part) { return kPalette[scene_part % kPalette.size()]; }

RobotGeometry MakeRobotGeometry(const sim::SceneRobot& robot) {
  const std::shared_ptr<const robots::RobotModel> model =
      robot.model ? robot.model
                  : std::make_shared<const robots::RobotModel>(
                        robots::RobotModel::LoadFile(robot.urdf_path));
  RobotGeometry geometry;
  geometry.chain = std::make_shared<const robots::KinematicChain>(*model, model->links()[0].name,
                                                                  robot.tcp_link);
  geometry.X_WR = robot.X_WR;
  for (int l = 0; l < static_cast<int>(model->links().size()); ++l) {
    const robots::Link& link = model->links()[l];
    std::optional<parts::TriangleMesh> mesh_L;
    if (!link.visual.empty()) mesh_L = ShapesMesh(link.visual);
    if (!mesh_L) mesh_L = ShapesMesh(link.collision);
    if (!mesh_L || mesh_L->triangles.empty()) continue;
    geometry.links.push_back({l, link.name, std::move(*mesh_L)});
  }
  return geometry;
}

std::vector<RenderObject> RobotObjects(const RobotGeometry& robot, const Eigen::VectorXd& q) {
  const std::vector<Eigen::Isometry3d> X_RL = robot.chain->LinkPoses(q);
  std::vector<RenderObject> objects;
  for (const RobotGeometry::LinkMesh& link : robot.links) {
    objects.push_back({kRobotLinkId + link.link, link.name, kRobotColour,
                       parts::TransformMesh(robot.X_WR * X_RL[link.link], link.mesh_L)});
  }
  return objects;
}

RenderScene SceneSnapshot(const sim::Scene& scene, const SceneView& view) {
  const int n = static_cast<int>(scene.parts.size());
  if (!view.X_WP.empty() && static_cast<int>(view.X_WP.size()) != n) {
    throw Error(scene.path + ": a snapshot needs a pose for each of the " + std::to_string(n) +
                " parts, got " + std::to_string(view.X_WP.size()));
  }
  if (view.highlight != -1 &&
      (view.highlight < 0 || view.highlight >= static_cast<int>(view.X_WP.size()) ||
       !view.X_WP[view.highlight])) {
    throw Error(scene.path + ": the highlighted part " + std::to_string(view.highlight) +
                " is not a part placed in the snapshot");
  }
  ASMV_CHECK(n <= kWorkstationId);
  RenderScene snapshot;
  if (view.workstation && !scene.workstation.mesh_T.triangles.empty()) {
    snapshot.objects.push_back(
        {kWorkstationId, "workstation", kWorkstationColour,
         parts::TransformMesh(scene.workstation.X_WT, scene.workstation.mesh_T)});
  }
  for (int k = 0; k < static_cast<int>(view.X_WP.size()); ++k) {
    if (!view.X_WP[k]) continue;
    const sim::ScenePart& part = scene.parts[k];
    if (part.mesh_P.triangles.empty()) {
      throw Error(scene.path + ": part '" + part.id + "' has no mesh loaded (" + part.mesh_path +
                  ")");
    }
    snapshot.objects.push_back({k, part.id, k == view.highlight ? kHighlightColour : PartColour(k),
                                parts::TransformMesh(*view.X_WP[k], part.mesh_P)});
  }
  if (view.robot) {
    for (RenderObject& link : RobotObjects(*view.robot, view.q)) {
      snapshot.objects.push_back(std::move(link));
    }
  }
  return snapshot;
}

AssembledPoses FindAssembledPoses(const std::shared_ptr<const sim::Scene>& scene,
                                  const parts::DecompositionOptions& decomposition) {
  AssembledPoses poses;
  bool complete = true;
  for (const sim::ScenePart& part : scene->parts) {
    if (!part.X_WP_assembled) complete = false;
    poses.X_WP.push_back(part.X_WP_assembled.value_or(Eigen::Isometry3d::Identity()));
  }
  if (complete) return poses;
  sim::PlanRequest request;
  request.scene = scene;
  request.options.decomposition = decomposition;
  request.options.sequence_limit = 1;
  const sim::PlanResult plan = sim::RunPlanPipeline(request);
  for (const sim::TaskReplay& task : plan.replay.tasks)
    poses.X_WP[task.scene_part] = task.X_WP_final;
  poses.from_replay = true;
  return poses;
}

Camera SceneCameraFraming(const std::optional<sim::SceneCamera>& given,
                          const Eigen::AlignedBox3d& box_W, const ImageSize& size,
                          double vertical_fov_rad) {
  if (!given) return FrameBox(box_W, kDefaultViewDirection_W, size, vertical_fov_rad);
  const double fov = given->vertical_fov_rad.value_or(vertical_fov_rad);
  if (given->direction_W) return FrameBox(box_W, *given->direction_W, size, fov);
  Camera camera;
  camera.eye_W = given->eye_W;
  camera.target_W = given->target_W;
  camera.vertical_fov_rad = fov;
  return camera;
}

}  // namespace asmv::render
