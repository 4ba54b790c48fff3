// The robot as replays move it (MakeReplayRobot) and its links' sweep requests
// (RobotLinkSweeps), on a one-joint turntable arm written here.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robots/robot_model.h"
#include "sim/replay.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::sim {
namespace {

// Poses are products of a few exact translations and one quarter turn.
constexpr double kPoseTolerance = 1e-15;

// A base box, an arm turning about z 0.1 m above the base frame with a 0.5 m bar along its
// x, a link without geometry fixed to the arm, and the TCP at the bar's end.
constexpr const char* kTurntable = R"(<robot name="turntable">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.05 0.05"/></geometry></collision></link>
  <link name="bare"/>
  <link name="tcp"/>
  <joint name="turn" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="bare_fixed" type="fixed"><parent link="arm"/><child link="bare"/></joint>
  <joint name="tip" type="fixed"><parent link="arm"/><child link="tcp"/><origin xyz="0.5 0 0"/></joint>
</robot>)";

Eigen::Isometry3d At(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

SceneRobot Turntable() {
  SceneRobot robot;
  robot.urdf_path = "turntable.urdf";  // never read: the model is given
  robot.model = std::make_shared<const robots::RobotModel>(
      robots::RobotModel::FromString(kTurntable, "turntable.urdf", "."));
  robot.X_WR = At(1, 0, 0);
  robot.tcp_link = "tcp";
  return robot;
}

TEST(MakeReplayRobotTest, KeepsTheLinksThatMoveAndHaveGeometry) {
  const SceneRobot scene_robot = Turntable();
  const ReplayRobot robot = MakeReplayRobot(scene_robot);
  // The base has geometry but does not move; 'bare' and 'tcp' move but have none.
  ASSERT_EQ(robot.links.size(), 1u);
  EXPECT_EQ(robot.links[0].name, "arm");
  EXPECT_EQ(robot.links[0].link, scene_robot.model->LinkIndex("arm"));
  ASSERT_EQ(robot.links[0].shapes_L.size(), 1u);
  const auto* bar = std::get_if<parts::BoxShape>(&robot.links[0].shapes_L[0]);
  ASSERT_NE(bar, nullptr);
  EXPECT_TRUE(bar->half_extents_m.isApprox(Eigen::Vector3d(0.25, 0.025, 0.025)));
  EXPECT_TRUE(bar->X_PS.isApprox(At(0.25, 0, 0)));
  EXPECT_EQ(robot.chain->num_joints(), 1);
  EXPECT_EQ(robot.chain->base_link(), "base");
  EXPECT_EQ(robot.chain->tip_link(), "tcp");
  EXPECT_TRUE(robot.X_WR.isApprox(At(1, 0, 0)));
}

TEST(MakeReplayRobotTest, ReadsTheUrdfWhenTheSceneHoldsNoModel) {
  SceneRobot scene_robot = Turntable();
  scene_robot.model = nullptr;
  scene_robot.urdf_path =
      ::asmv::testing::WriteFile(::asmv::testing::MakeTempDir() + "/turntable.urdf", kTurntable);
  const ReplayRobot robot = MakeReplayRobot(scene_robot);
  ASSERT_EQ(robot.links.size(), 1u);
  EXPECT_EQ(robot.links[0].name, "arm");
  scene_robot.urdf_path += ".missing";
  EXPECT_THROW(MakeReplayRobot(scene_robot), Error);
}

TEST(RobotLinkSweepsTest, OnePathPerLinkWithoutTheSnap) {
  const ReplayRobot robot = MakeReplayRobot(Turntable());
  // A task of two samples, the arm turning a quarter turn; the third pose is the snap.
  TaskReplay task;
  task.q = {Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, kPi / 2),
            Eigen::VectorXd::Constant(1, kPi / 2)};
  task.time_s = {0.0, 0.5, 0.5};
  const std::vector<SweepRequest> paths = RobotLinkSweeps(robot, task, {7}, {3});
  ASSERT_EQ(paths.size(), 1u);
  const SweepRequest& arm = paths[0];
  EXPECT_EQ(arm.body, 7);
  EXPECT_EQ(arm.ignore, std::set<ObstacleId>{3});
  ASSERT_EQ(arm.X_WB.size(), 2u);
  EXPECT_EQ(arm.time_s, (std::vector<double>{0.0, 0.5}));
  // X_WL = X_WR * X_RL(q) with X_RL(q) = Translation(0, 0, 0.1) * Rz(q): at q = 0 the arm
  // frame is at (1, 0, 0.1) unturned; at a quarter turn its x axis points along world y.
  EXPECT_TRUE(arm.X_WB[0].isApprox(At(1, 0, 0.1), kPoseTolerance));
  Eigen::Isometry3d turned = At(1, 0, 0.1);
  turned.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_LT((arm.X_WB[1].matrix() - turned.matrix()).cwiseAbs().maxCoeff(), kPoseTolerance);
  // The bar's far end (0.5 m along the arm's x) is then at (1, 0.5, 0.1).
  EXPECT_TRUE((arm.X_WB[1] * Eigen::Vector3d(0.5, 0, 0)).isApprox(Eigen::Vector3d(1, 0.5, 0.1)));
}

TEST(RobotLinkSweepsTest, ATaskWithoutJointSamplesGivesEmptyPaths) {
  const ReplayRobot robot = MakeReplayRobot(Turntable());
  const std::vector<SweepRequest> paths = RobotLinkSweeps(robot, TaskReplay{}, {0}, {});
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_TRUE(paths[0].X_WB.empty());
}

// The shipped gripper (robots/ur5e/ur5e_gripper.urdf): each finger's prismatic joint sits
// 0.07 m out of the flange, the TCP 0.115 m out, so a finger link frame is 0.045 m behind the
// TCP along its z; the joints move the fingers along +y and -y of the TCP by half the opening
// each, the pads (the inner faces of the 15 mm boxes, centred 7.5 mm outside the link frame)
// then `opening` apart.
TEST(RobotLinkPosesTest, TheFingersStandHalfTheOpeningEachSideOfTheTcp) {
  SceneRobot scene_robot;
  scene_robot.urdf_path = ::asmv::testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf";
  scene_robot.X_WR = At(0.1, 0.2, 0);
  const ReplayRobot robot = MakeReplayRobot(scene_robot);
  EXPECT_EQ(robot.finger_positions,
            std::vector<int>{robot.chain->model().PositionIndex("finger_left_joint")});
  std::map<std::string, int> link;  // index into robot.links by name
  for (size_t l = 0; l < robot.links.size(); ++l) link[robot.links[l].name] = static_cast<int>(l);
  ASSERT_TRUE(link.count("finger_left") && link.count("finger_right"));
  std::vector<int> fingers = {link["finger_left"], link["finger_right"]};
  std::sort(fingers.begin(), fingers.end());
  EXPECT_EQ(robot.finger_links, fingers);

  // Any arm configuration: the fingers are fixed in the TCP frame G.
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.4, -1.7, -1.57, 0.4;
  const Eigen::Isometry3d X_WG = scene_robot.X_WR * robot.chain->Pose(q);
  TaskReplay task;
  task.q = {q, q};
  task.time_s = {0.0, 0.0};
  std::vector<BodyId> bodies(robot.links.size());
  for (size_t l = 0; l < bodies.size(); ++l) bodies[l] = static_cast<BodyId>(l);
  const auto finger_in_G = [&](const std::optional<double>& opening, const char* name) {
    task.finger_opening_m = opening;
    const std::vector<SweepRequest> paths = RobotLinkSweeps(robot, task, bodies, {});
    return Eigen::Vector3d((X_WG.inverse() * paths[link[name]].X_WB[0]).translation());
  };
  constexpr double kFk = 1e-12;  // forward kinematics through six joints, metre scale
  EXPECT_TRUE(finger_in_G(0.04, "finger_left").isApprox(Eigen::Vector3d(0, 0.02, -0.045), kFk));
  EXPECT_TRUE(finger_in_G(0.04, "finger_right").isApprox(Eigen::Vector3d(0, -0.02, -0.045), kFk));
  // Absent: closed, both link frames on the TCP's axis.
  EXPECT_LT((finger_in_G(std::nullopt, "finger_left") - Eigen::Vector3d(0, 0, -0.045)).norm(), kFk);
  EXPECT_LT((finger_in_G(std::nullopt, "finger_right") - Eigen::Vector3d(0, 0, -0.045)).norm(),
            kFk);

  // The same fingers as shapes in G: the boxes' centres 7.5 mm outside the link frames,
  // 0.03 m along z (0.015 m short of the TCP, fingertips 0.015 m past it).
  const std::vector<parts::CollisionShape> shapes = FingerShapesInTcpFrame(robot, 0.04);
  ASSERT_EQ(shapes.size(), 2u);
  std::vector<double> y;
  for (const parts::CollisionShape& shape : shapes) {
    const auto* box = std::get_if<parts::BoxShape>(&shape);
    ASSERT_NE(box, nullptr);
    EXPECT_TRUE(box->half_extents_m.isApprox(Eigen::Vector3d(0.01, 0.0075, 0.03)));
    EXPECT_NEAR(box->X_PS.translation().x(), 0, kFk);
    EXPECT_NEAR(box->X_PS.translation().z(), -0.015, kFk);
    y.push_back(box->X_PS.translation().y());
  }
  std::sort(y.begin(), y.end());
  EXPECT_NEAR(y[0], -0.0275, kFk);
  EXPECT_NEAR(y[1], 0.0275, kFk);
}

// Each finger joint moves half the opening; the shipped gripper's finger joints go 0.08 m
// (its URDF), so an opening past 0.16 m is one its fingers cannot make.
TEST(MakeReplayRobotTest, RefusesAnOpeningWiderThanTheFingerJointsAllow) {
  SceneRobot scene_robot;
  scene_robot.urdf_path = ::asmv::testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf";
  scene_robot.gripper_opening_m = 0.16;
  EXPECT_NO_THROW(MakeReplayRobot(scene_robot));
  scene_robot.gripper_opening_m = 0.17;
  EXPECT_THAT([&] { MakeReplayRobot(scene_robot); },
              ::testing::ThrowsMessage<Error>(::testing::AllOf(
                  ::testing::HasSubstr("ur5e_gripper.urdf: finger joint 'finger_left_joint' "
                                       "moves at most 0.08 m"),
                  ::testing::HasSubstr("gripper_opening (0.17 m)"))));
}

TEST(RobotLinkPosesTest, ARobotWithoutFingerJointsIgnoresTheOpening) {
  const ReplayRobot robot = MakeReplayRobot(Turntable());
  EXPECT_TRUE(robot.finger_positions.empty());
  EXPECT_TRUE(robot.finger_links.empty());
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.5);
  EXPECT_TRUE(
      RobotLinkPoses(robot, q, 0.05)[0].isApprox(RobotLinkPoses(robot, q, std::nullopt)[0]));
  EXPECT_TRUE(FingerShapesInTcpFrame(robot, 0.05).empty());
}

}  // namespace
}  // namespace asmv::sim
