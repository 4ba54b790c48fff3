// Snapshots of scenes: which objects, with which ids, colours and world vertices; the robot
// from its visual shapes, else its collision shapes; the assembled poses from the scene or
// from the replay; what a snapshot rejects. And the id buffer of the shipped bridge.

#include "sim/render/scene_snapshot.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "parts/shapes.h"
#include "robots/robot_model.h"
#include "tests/test_support.h"

namespace asmv::render {
namespace {

using ::asmv::testing::ExpectError;
using Eigen::Vector3d;

// Vertices are copied through one Isometry3d product each: equal to within rounding of
// coordinates below a metre.
constexpr double kRounding_m = 1e-12;
// Replay poses snap onto reference frames; the bridge's assembled poses are those frames to
// the replay's own same-pose threshold (sim/replay.cc, 1 um and 1 urad).
constexpr double kSnap_m = 1e-6;
constexpr double kSnap_rad = 1e-6;

sim::Scene Bridge() {
  return sim::LoadScene(::asmv::testing::SourceDir() + "/scenes/bridge/scene.yaml");
}

// The bounding box of a non-empty vertex list.
Eigen::AlignedBox3d BoxOf(const std::vector<Vector3d>& vertices) {
  Eigen::AlignedBox3d box(vertices.at(0), vertices.at(0));
  for (const Vector3d& p : vertices) box.extend(p);
  return box;
}

std::vector<std::optional<Eigen::Isometry3d>> Assembled(const sim::Scene& scene) {
  std::vector<std::optional<Eigen::Isometry3d>> poses;
  for (const sim::ScenePart& part : scene.parts) poses.push_back(part.X_WP_assembled);
  return poses;
}

TEST(SceneSnapshotTest, WorkstationThenPlacedPartsWithIdsAndColours) {
  const sim::Scene scene = Bridge();
  ASSERT_EQ(scene.parts.size(), 4u);  // post_a, post_b, beam, tower
  SceneView view;
  view.X_WP = Assembled(scene);
  view.X_WP[1].reset();  // post_b not placed yet
  view.highlight = 2;
  const RenderScene snapshot = SceneSnapshot(scene, view);
  ASSERT_EQ(snapshot.objects.size(), 4u);
  EXPECT_EQ(snapshot.objects[0].id, kWorkstationId);
  EXPECT_EQ(snapshot.objects[0].colour, kWorkstationColour);
  const std::vector<int> ids = {0, 2, 3};
  for (int i = 0; i < 3; ++i) {
    const RenderObject& object = snapshot.objects[i + 1];
    const sim::ScenePart& part = scene.parts[ids[i]];
    EXPECT_EQ(object.id, ids[i]);
    EXPECT_EQ(object.name, part.id);
    EXPECT_EQ(object.colour, ids[i] == 2 ? kHighlightColour : PartColour(ids[i]));
    ASSERT_EQ(object.mesh_W.vertices.size(), part.mesh_P.vertices.size());
    EXPECT_EQ(object.mesh_W.triangles, part.mesh_P.triangles);
    for (size_t v = 0; v < part.mesh_P.vertices.size(); ++v) {
      EXPECT_LT((object.mesh_W.vertices[v] - *part.X_WP_assembled * part.mesh_P.vertices[v]).norm(),
                kRounding_m);
    }
  }
  // The table box of the file: 1200 x 900 x 50 mm, its top at z = 0, centred at y = 300 mm.
  const Eigen::AlignedBox3d table = BoxOf(snapshot.objects[0].mesh_W.vertices);
  EXPECT_LT((table.min() - Vector3d(-0.6, -0.15, -0.05)).norm(), kRounding_m);
  EXPECT_LT((table.max() - Vector3d(0.6, 0.75, 0.0)).norm(), kRounding_m);

  view.workstation = false;
  EXPECT_EQ(SceneSnapshot(scene, view).objects.size(), 3u);
  SceneView nothing;
  nothing.workstation = false;
  EXPECT_TRUE(SceneSnapshot(scene, nothing).objects.empty());
}

TEST(SceneSnapshotTest, PaletteColoursDifferAndAvoidTheHighlight) {
  for (int i = 0; i < 9; ++i) {
    EXPECT_NE(PartColour(i), kHighlightColour);
    for (int j = 0; j < i; ++j) EXPECT_NE(PartColour(i), PartColour(j)) << i << " " << j;
  }
  EXPECT_EQ(PartColour(9), PartColour(0));
}

TEST(SceneSnapshotTest, BadViewsThrow) {
  const sim::Scene scene = Bridge();
  SceneView view;
  view.X_WP.resize(3);
  ExpectError([&] { SceneSnapshot(scene, view); }, {"bridge/scene.yaml", "4 parts, got 3"});
  view.X_WP = Assembled(scene);
  view.X_WP[3].reset();
  view.highlight = 3;
  ExpectError([&] { SceneSnapshot(scene, view); }, {"highlighted part 3"});
  view.highlight = 4;
  ExpectError([&] { SceneSnapshot(scene, view); }, {"highlighted part 4"});
}

TEST(SceneSnapshotTest, SceneCameraOrFramingAutomatically) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.1, -0.1, 0), Eigen::Vector3d(0.1, 0.1, 0.2));
  const ImageSize size{640, 480};
  const double fov = kDefaultVerticalFovRad;
  // No scene camera: the default framing.
  const Camera framed = SceneCameraFraming(std::nullopt, box, size, fov);
  const Camera expected = FrameBox(box, kDefaultViewDirection_W, size, fov);
  EXPECT_EQ(framed.eye_W, expected.eye_W);
  EXPECT_EQ(framed.target_W, expected.target_W);
  // An eye and a target are taken as they are, with the scene's field of view.
  sim::SceneCamera given;
  given.eye_W = Eigen::Vector3d(1, -2, 3);
  given.target_W = Eigen::Vector3d(0, 0, 0.1);
  given.vertical_fov_rad = 0.5;
  const Camera fixed = SceneCameraFraming(given, box, size, fov);
  EXPECT_EQ(fixed.eye_W, given.eye_W);
  EXPECT_EQ(fixed.target_W, given.target_W);
  EXPECT_EQ(fixed.vertical_fov_rad, 0.5);
  // A direction frames the box along it: the eye lies behind the box's centre.
  sim::SceneCamera along;
  along.direction_W = Eigen::Vector3d(0, 0, -1);
  const Camera down = SceneCameraFraming(along, box, size, fov);
  constexpr double kTolerance = 1e-12;  // rounding only
  EXPECT_TRUE(down.target_W.isApprox(box.center(), kTolerance));
  EXPECT_NEAR(down.eye_W.x(), box.center().x(), kTolerance);
  EXPECT_NEAR(down.eye_W.y(), box.center().y(), kTolerance);
  EXPECT_GT(down.eye_W.z(), box.max().z());
  EXPECT_EQ(down.vertical_fov_rad, fov);
}

TEST(SceneSnapshotTest, RobotLinksAtJointValues) {
  const sim::Scene scene = Bridge();
  const RobotGeometry robot = MakeRobotGeometry(*scene.robot);
  // Links of robots/ur5e/ur5e_gripper.urdf with geometry: base_link, shoulder, upper arm,
  // forearm, three wrist links, the gripper base and its two fingers.
  ASSERT_EQ(robot.links.size(), 10u);
  ASSERT_EQ(robot.chain->num_joints(), 6);
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.1, -1.2, 1.5, -0.3, 0.7, 0.2).finished();
  const std::vector<RenderObject> objects = RobotObjects(robot, q);
  ASSERT_EQ(objects.size(), 10u);
  const std::vector<Eigen::Isometry3d> X_RL = robot.chain->LinkPoses(q);
  for (size_t i = 0; i < objects.size(); ++i) {
    EXPECT_EQ(objects[i].id, kRobotLinkId + robot.links[i].link);
    EXPECT_EQ(objects[i].colour, kRobotColour);
    const Vector3d expected =
        scene.robot->X_WR * X_RL[robot.links[i].link] * robot.links[i].mesh_L.vertices[0];
    EXPECT_LT((objects[i].mesh_W.vertices[0] - expected).norm(), kRounding_m);
  }
  // The base link: a cylinder of radius 75 mm and length 90 mm standing on the base frame
  // (the URDF's origin z = 45 mm), the base at the world origin turned 90 degrees about z;
  // the 32-gon of the tessellation has vertices on both axes.
  EXPECT_EQ(objects[0].name, "base_link");
  const Eigen::AlignedBox3d base = BoxOf(objects[0].mesh_W.vertices);
  EXPECT_NEAR(base.min().z(), 0.0, kRounding_m);
  EXPECT_NEAR(base.max().z(), 0.09, kRounding_m);
  EXPECT_LT((base.max().head<2>() - Eigen::Vector2d(0.075, 0.075)).norm(), kRounding_m);
  EXPECT_LT((base.min().head<2>() + Eigen::Vector2d(0.075, 0.075)).norm(), kRounding_m);

  ExpectError([&] { RobotObjects(robot, Eigen::VectorXd::Zero(5)); },
              {"ur5e_gripper.urdf", "6 joints, got 5"});
  SceneView view;
  view.robot = std::make_shared<const RobotGeometry>(robot);
  view.q = Eigen::VectorXd::Zero(4);
  ExpectError([&] { SceneSnapshot(scene, view); }, {"ur5e_gripper.urdf"});
}

TEST(SceneSnapshotTest, RobotPrefersVisualShapesElseCollision) {
  // Link a: a visual box of 0.1 m and a collision box of 0.2 m: drawn 0.1 m. Link b: only a
  // collision sphere of radius 0.05 m. Link c: a visual mesh that is not found and a
  // collision box of 0.3 m: drawn 0.3 m.
  const std::string urdf = R"(<robot name="r">
    <link name="a">
      <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
      <collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
    </link>
    <link name="b"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
    <link name="c">
      <visual><geometry><mesh filename="missing.stl"/></geometry></visual>
      <collision><geometry><box size="0.3 0.3 0.3"/></geometry></collision>
    </link>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <origin xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="j2" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 1 0"/></joint>
  </robot>)";
  sim::SceneRobot scene_robot;
  scene_robot.model = std::make_shared<const robots::RobotModel>(
      robots::RobotModel::FromString(urdf, "r.urdf", ::asmv::testing::MakeTempDir()));
  scene_robot.tcp_link = "c";
  const RobotGeometry robot = MakeRobotGeometry(scene_robot);
  ASSERT_EQ(robot.links.size(), 3u);
  const auto size = [](const parts::TriangleMesh& mesh) -> Vector3d {
    return BoxOf(mesh.vertices).sizes();
  };
  EXPECT_LT((size(robot.links[0].mesh_L) - Vector3d::Constant(0.1)).norm(), kRounding_m);
  // The sphere's poles and equator are exact vertices of its tessellation.
  EXPECT_NEAR(size(robot.links[1].mesh_L).z(), 0.1, kRounding_m);
  EXPECT_NEAR(size(robot.links[1].mesh_L).x(), 0.1, kRounding_m);
  EXPECT_LT((size(robot.links[2].mesh_L) - Vector3d::Constant(0.3)).norm(), kRounding_m);
  // At j1 = pi/2 link c's centre is at (1, 0, 0) + Rz(pi/2) (0, 1, 0) = (0, 0, 0).
  const std::vector<RenderObject> objects =
      RobotObjects(robot, Eigen::VectorXd::Constant(1, kPi / 2));
  EXPECT_LT(BoxOf(objects[2].mesh_W.vertices).center().norm(), kRounding_m);
}

TEST(SceneSnapshotTest, AssembledPosesFromTheSceneOrFromTheReplay) {
  const auto scene = std::make_shared<const sim::Scene>(Bridge());
  const AssembledPoses given = FindAssembledPoses(scene);
  EXPECT_FALSE(given.from_replay);
  ASSERT_EQ(given.X_WP.size(), 4u);
  for (size_t k = 0; k < 4; ++k)
    EXPECT_TRUE(given.X_WP[k].isApprox(*scene->parts[k].X_WP_assembled, 0));

  sim::Scene partial = *scene;
  partial.parts[2].X_WP_assembled.reset();
  const AssembledPoses replayed = FindAssembledPoses(std::make_shared<const sim::Scene>(partial));
  EXPECT_TRUE(replayed.from_replay);
  ASSERT_EQ(replayed.X_WP.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Isometry3d X_diff = scene->parts[k].X_WP_assembled->inverse() * replayed.X_WP[k];
    EXPECT_LT(X_diff.translation().norm(), kSnap_m) << scene->parts[k].id;
    EXPECT_LT(Eigen::AngleAxisd(X_diff.linear()).angle(), kSnap_rad) << scene->parts[k].id;
  }
}

TEST(SceneSnapshotTest, BridgeIdBufferShowsEveryPartFromTheDefaultView) {
  const sim::Scene scene = Bridge();
  SceneView view;
  view.X_WP = Assembled(scene);
  const RenderScene snapshot = SceneSnapshot(scene, view);
  SceneView parts_only = view;
  parts_only.workstation = false;
  const ImageSize size{320, 240};
  const Camera camera =
      FrameBox(BoundingBox(SceneSnapshot(scene, parts_only)), kDefaultViewDirection_W, size);
  Renderer renderer;
  const IdImage ids = renderer.RenderIds(snapshot, camera, size);
  std::map<int, int> counts;
  for (int id : ids.ids) ++counts[id];
  for (int k = 0; k < 4; ++k) EXPECT_GT(counts[k], 0) << scene.parts[k].id;
  EXPECT_GT(counts[kWorkstationId], 0);
}

}  // namespace
}  // namespace asmv::render
