#include "robots/robot_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "tools/base/error.h"
#include "tests/test_support.h"

namespace asmv::robots {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Poses composed from exact inputs differ from hand values by rounding only.
constexpr double kExact = 1e-12;

std::string ShippedArm() { return testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf"; }

using testing::ExpectError;

// A prismatic joint, a revolute joint and a mimic joint, with one of each geometry.
constexpr const char* kSmallRobot = R"(<?xml version="1.0"?>
<robot name="small">
  <link name="root">
    <collision><origin xyz="0 0 0.5"/><geometry><box size="1 2 3"/></geometry></collision>
  </link>
  <link name="slider">
    <collision><geometry><sphere radius="0.25"/></geometry></collision>
  </link>
  <link name="arm">
    <collision><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.1" length="1"/></geometry></collision>
  </link>
  <link name="follower"/>
  <joint name="slide" type="prismatic">
    <parent link="root"/><child link="slider"/>
    <origin xyz="0 0 1"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="turn" type="revolute">
    <parent link="slider"/><child link="arm"/>
    <origin xyz="0 0 2" rpy="0 0 0"/><axis xyz="0 0 2"/>
    <limit lower="-3" upper="3" effort="1" velocity="2"/>
  </joint>
  <joint name="follow" type="continuous">
    <parent link="arm"/><child link="follower"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <mimic joint="turn" multiplier="2" offset="0.1"/>
  </joint>
</robot>
)";

TEST(RobotModelTest, ReadsJointsLimitsMimicAndGeometry) {
  const RobotModel model = RobotModel::FromString(kSmallRobot, "small.urdf", "/tmp");
  EXPECT_EQ(model.name(), "small");
  ASSERT_EQ(model.links().size(), 4u);
  EXPECT_EQ(model.links()[0].name, "root");  // parents first
  ASSERT_EQ(model.joints().size(), 3u);
  for (size_t i = 0; i < model.joints().size(); ++i) {
    EXPECT_EQ(model.joints()[i].child_link, static_cast<int>(i) + 1);
    EXPECT_EQ(model.links()[i + 1].parent_joint, static_cast<int>(i));
  }
  EXPECT_EQ(model.num_positions(), 2);  // slide and turn; follow mimics turn

  const Joint& turn = model.joints()[model.JointIndex("turn")];
  EXPECT_EQ(turn.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(turn.lower, -3);
  EXPECT_DOUBLE_EQ(turn.upper, 3);
  EXPECT_DOUBLE_EQ(turn.max_velocity, 2);
  EXPECT_NEAR((turn.axis_J - Eigen::Vector3d::UnitZ()).norm(), 0, kExact);  // normalised
  const Joint& follow = model.joints()[model.JointIndex("follow")];
  ASSERT_TRUE(follow.mimic.has_value());
  EXPECT_EQ(follow.mimic->master_joint, model.JointIndex("turn"));
  EXPECT_EQ(follow.position_index, -1);
  EXPECT_TRUE(std::isinf(follow.lower));

  const Link& root = model.links()[model.LinkIndex("root")];
  ASSERT_EQ(root.collision.size(), 1u);
  const auto& box = std::get<BoxGeometry>(root.collision[0].geometry);
  EXPECT_EQ(box.size_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(root.collision[0].X_LS.translation().z(), 0.5, kExact);
  EXPECT_DOUBLE_EQ(
      std::get<SphereGeometry>(model.links()[model.LinkIndex("slider")].collision[0].geometry)
          .radius_m,
      0.25);
  const auto& cylinder =
      std::get<CylinderGeometry>(model.links()[model.LinkIndex("arm")].collision[0].geometry);
  EXPECT_DOUBLE_EQ(cylinder.radius_m, 0.1);
  EXPECT_DOUBLE_EQ(cylinder.length_m, 1);
}

TEST(RobotModelTest, LinkPosesMatchHandCalculation) {
  const RobotModel model = RobotModel::FromString(kSmallRobot, "small.urdf", "/tmp");
  const int slide = model.joints()[model.JointIndex("slide")].position_index;
  const int turn = model.joints()[model.JointIndex("turn")].position_index;
  Eigen::VectorXd positions(2);
  positions[slide] = 0.3;
  positions[turn] = M_PI / 2;
  const auto X_RL = model.LinkPoses(positions);
  // slider: origin (0,0,1) then 0.3 along x -> (0.3, 0, 1).
  EXPECT_NEAR((X_RL[model.LinkIndex("slider")].translation() - Eigen::Vector3d(0.3, 0, 1)).norm(),
              0, kExact);
  // arm: 2 up from the slider, turned by pi/2 about z.
  const Eigen::Isometry3d& X_arm = X_RL[model.LinkIndex("arm")];
  EXPECT_NEAR((X_arm.translation() - Eigen::Vector3d(0.3, 0, 3)).norm(), 0, kExact);
  EXPECT_NEAR((X_arm.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0,
              kExact);
  // follower: 1 along the arm's x (now world y), turned by 2 * pi/2 + 0.1 more: pi/2 + pi + 0.1.
  const Eigen::Isometry3d& X_follower = X_RL[model.LinkIndex("follower")];
  EXPECT_NEAR((X_follower.translation() - Eigen::Vector3d(0.3, 1, 3)).norm(), 0, kExact);
  const double angle = M_PI / 2 + M_PI + 0.1;
  EXPECT_NEAR((X_follower.linear() * Eigen::Vector3d::UnitX() -
               Eigen::Vector3d(std::cos(angle), std::sin(angle), 0))
                  .norm(),
              0, kExact);
}

TEST(RobotModelTest, DefaultPositionsLieWithinLimits) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const Eigen::VectorXd positions = model.DefaultPositions();
  ASSERT_EQ(positions.size(), 7);  // six arm joints and the finger (its twin mimics it)
  EXPECT_EQ(positions, Eigen::VectorXd::Zero(7));
}

TEST(RobotModelTest, ShippedGripperHasMimicFingersAndTcp) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  for (const char* link :
       {"base_link", "base", "tool0", "gripper_base", "finger_left", "finger_right", "tcp"}) {
    EXPECT_GE(model.FindLink(link), 0) << link;
  }
  const Joint& left = model.joints()[model.JointIndex("finger_left_joint")];
  const Joint& right = model.joints()[model.JointIndex("finger_right_joint")];
  EXPECT_EQ(left.type, JointType::kPrismatic);
  ASSERT_TRUE(right.mimic.has_value());
  EXPECT_EQ(right.mimic->master_joint, model.JointIndex("finger_left_joint"));
  for (const char* finger : {"finger_left", "finger_right"}) {
    const Link& link = model.links()[model.LinkIndex(finger)];
    ASSERT_EQ(link.collision.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<BoxGeometry>(link.collision[0].geometry));
  }

  // Opening width = 2 x finger_left_joint: the pads' inner faces (at each finger frame's y,
  // finger boxes grow outwards from it) are that far apart, and the tcp lies midway.
  const double opening_m = 0.1;
  Eigen::VectorXd positions = model.DefaultPositions();
  positions[model.PositionIndex("finger_left_joint")] = opening_m / 2;
  const auto X_RL = model.LinkPoses(positions);
  const Eigen::Isometry3d X_tcp_left =
      X_RL[model.LinkIndex("tcp")].inverse() * X_RL[model.LinkIndex("finger_left")];
  const Eigen::Isometry3d X_tcp_right =
      X_RL[model.LinkIndex("tcp")].inverse() * X_RL[model.LinkIndex("finger_right")];
  EXPECT_NEAR(X_tcp_left.translation().y() - X_tcp_right.translation().y(), opening_m, kExact);
  EXPECT_NEAR(X_tcp_left.translation().y() + X_tcp_right.translation().y(), 0, kExact);
}

TEST(RobotModelTest, ResolvesRelativeAndPackageMeshPaths) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/robot/meshes/a.stl", "solid a\nendsolid a\n");
  testing::WriteFile(dir + "/packages/my_pkg/meshes/b.stl", "solid b\nendsolid b\n");
  const std::string urdf = R"(<robot name="r">
    <link name="l">
      <collision><geometry><mesh filename="meshes/a.stl" scale="2 2 2"/></geometry></collision>
      <collision><geometry><mesh filename="package://my_pkg/meshes/b.stl"/></geometry></collision>
    </link></robot>)";
  testing::WriteFile(dir + "/robot/r.urdf", urdf);

  RobotLoadOptions options;
  options.package_paths = {dir + "/packages"};
  const RobotModel model = RobotModel::LoadFile(dir + "/robot/r.urdf", options);
  const auto& shapes = model.links()[0].collision;
  ASSERT_EQ(shapes.size(), 2u);
  const auto& relative = std::get<MeshGeometry>(shapes[0].geometry);
  EXPECT_EQ(fs::path(relative.path), fs::path(dir + "/robot/meshes/a.stl").lexically_normal());
  EXPECT_EQ(relative.scale, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(fs::path(std::get<MeshGeometry>(shapes[1].geometry).path),
            fs::path(dir + "/packages/my_pkg/meshes/b.stl").lexically_normal());

  // The same through the environment variable (the first entry does not hold the package),
  // and through a search path that is the package folder itself.
  setenv("ASMV_PACKAGE_PATH", (dir + "/robot:" + dir + "/packages").c_str(), 1);
  EXPECT_NO_THROW(RobotModel::LoadFile(dir + "/robot/r.urdf"));
  unsetenv("ASMV_PACKAGE_PATH");
  options.package_paths = {dir + "/packages/my_pkg"};
  EXPECT_NO_THROW(RobotModel::LoadFile(dir + "/robot/r.urdf", options));

  // Without a search path the package is not found: the message names file, link and URI.
  ExpectError([&] { RobotModel::LoadFile(dir + "/robot/r.urdf"); },
              {"r.urdf", "link 'l'", "package://my_pkg/meshes/b.stl", "ASMV_PACKAGE_PATH"});
}

TEST(RobotModelTest, MissingVisualMeshIsAWarning) {
  const RobotModel model = RobotModel::FromString(
      R"(<robot name="r"><link name="l"><visual><geometry><mesh filename="gone.dae"/></geometry>
         </visual></link></robot>)",
      "r.urdf", "/nonexistent");
  ASSERT_EQ(model.warnings().size(), 1u);
  EXPECT_THAT(model.warnings()[0], HasSubstr("gone.dae"));
}

TEST(RobotModelTest, RejectsTextThatIsNotXml) {
  const std::string path =
      testing::WriteFile(testing::MakeTempDir() + "/broken.urdf", "this is { not xml");
  ExpectError([&] { RobotModel::LoadFile(path); }, {"broken.urdf", "not an XML document"});
  // Plain text without any element (it was reported as "document empty").
  ExpectError([] { RobotModel::FromString("hello world\n", "words.urdf", "."); },
              {"words.urdf", "not an XML document (no XML element in it)"});
}

TEST(RobotModelTest, RejectsXmlThatIsNotARobot) {
  ExpectError([] { RobotModel::FromString("<robot name='r'><joint/></robot>", "bad.urdf", "."); },
              {"bad.urdf", "not a valid URDF"});
  ExpectError([] { RobotModel::FromString("<scene/>", "scene.urdf", "."); },
              {"scene.urdf", "not a valid URDF"});
}

TEST(RobotModelTest, RejectsUnsupportedJointsAndBadMimic) {
  ExpectError(
      [] {
        RobotModel::FromString(R"(<robot name="r"><link name="a"/><link name="b"/>
          <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)",
                               "float.urdf", ".");
      },
      {"float.urdf", "joint 'free'", "unsupported joint type"});
  ExpectError(
      [] {
        RobotModel::FromString(R"(<robot name="r"><link name="a"/><link name="b"/>
          <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
          <mimic joint="nowhere"/></joint></robot>)",
                               "mimic.urdf", ".");
      },
      {"mimic.urdf", "joint 'j'", "unknown joint 'nowhere'"});
}

// Fixed joints from `parent` to `child`, in URDF.
std::string FixedJoint(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name='" + name + "' type='fixed'><parent link='" + parent + "'/><child link='" +
         child + "'/></joint>";
}

TEST(RobotModelTest, RejectsJointsThatDoNotMakeATree) {
  // A link with two parents (urdfdom keeps one and lists the link under both): named.
  ExpectError(
      [] {
        RobotModel::FromString("<robot name='r'><link name='base'/><link name='a'/><link name='b'/>" +
                                   FixedJoint("j1", "base", "a") + FixedJoint("j2", "base", "b") +
                                   FixedJoint("j3", "b", "a") + "</robot>",
                               "two.urdf", ".");
      },
      {"two.urdf", "link 'a' has two parent joints, 'j1' and 'j3'"});
  // A loop beside the root (urdfdom finds the root and leaves the loop out).
  ExpectError(
      [] {
        RobotModel::FromString("<robot name='r'><link name='base'/><link name='a'/><link name='b'/>" +
                                   FixedJoint("ab", "a", "b") + FixedJoint("ba", "b", "a") + "</robot>",
                               "loop.urdf", ".");
      },
      {"loop.urdf", "form a loop", "'ab'", "'ba'"});
}

TEST(RobotModelTest, RejectsAChainDeeperThanTheBound) {
  // kMaxChainJoints + 1 fixed joints in a row: the last link is one joint too far.
  std::string urdf = "<robot name='r'><link name='l0'/>";
  for (int k = 1; k <= kMaxChainJoints + 1; ++k) {
    urdf += "<link name='l" + std::to_string(k) + "'/>" +
            FixedJoint("j" + std::to_string(k), "l" + std::to_string(k - 1), "l" + std::to_string(k));
  }
  urdf += "</robot>";
  ExpectError([&] { RobotModel::FromString(urdf, "deep.urdf", "."); },
              {"deep.urdf", "link 'l101' is 101 joints from the root", "'j101'"});
  // One joint fewer is fine.
  urdf.erase(urdf.rfind("<link name='l101'/>"));
  EXPECT_EQ(RobotModel::FromString(urdf + "</robot>", "deep.urdf", ".").joints().size(),
            static_cast<size_t>(kMaxChainJoints));
}

TEST(RobotModelTest, MissingFileAndUnknownNamesAreErrors) {
  ExpectError([] { RobotModel::LoadFile("/nonexistent/robot.urdf"); },
              {"/nonexistent/robot.urdf", "cannot read"});
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  ExpectError([&] { model.LinkIndex("hand"); }, {"ur5e_gripper.urdf", "no link named 'hand'"});
  ExpectError([&] { model.PositionIndex("finger_right_joint"); },
              {"ur5e_gripper.urdf", "'finger_right_joint' is a mimic joint"});
  ExpectError([&] { model.LinkPoses(Eigen::VectorXd::Zero(3)); },
              {"ur5e_gripper.urdf", "expected 7 joint values, got 3"});
}

// The conformance robots' collision meshes load through the parts importer.
TEST(RobotModelTest, SharedRobotMeshesLoad) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string data = testing::SharedDataDir();
  RobotLoadOptions options;
  options.package_paths = {data + "/universal_robot", data};
  for (const char* urdf : {"/universal_robot/ur_description/urdf/ur5e.urdf",
                           "/universal_robot/ur_description/urdf/ur5.urdf",
                           "/example-robot-data/robots/panda_description/urdf/panda.urdf",
                           "/bullet3/data/kuka_iiwa/model.urdf"}) {
    const RobotModel model = RobotModel::LoadFile(data + urdf, options);
    EXPECT_TRUE(model.warnings().empty()) << urdf << ": " << model.warnings().front();
    int meshes = 0;
    for (const Link& link : model.links()) {
      for (const Shape& shape : link.collision) {
        const auto* mesh = std::get_if<MeshGeometry>(&shape.geometry);
        if (!mesh) continue;
        const parts::TriangleMesh triangles = LoadMesh(*mesh);
        EXPECT_GT(triangles.triangles.size(), 10u) << mesh->path;
        // Robot links are tens of centimetres: a wrong unit would be off by 1000.
        Eigen::Vector3d lo = triangles.vertices[0], hi = triangles.vertices[0];
        for (const auto& v : triangles.vertices) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
        EXPECT_LT((hi - lo).maxCoeff(), 1.0) << mesh->path;
        EXPECT_GT((hi - lo).maxCoeff(), 0.02) << mesh->path;
        ++meshes;
      }
    }
    EXPECT_GE(meshes, 6) << urdf;
  }
}

}  // namespace
}  // namespace asmv::robots
